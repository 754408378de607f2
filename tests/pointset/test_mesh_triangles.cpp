// The unique triangles of a tet mesh against a brute-force set of its facets, with their edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/kernels/pointset/mesh_triangles.h"
#include "support/shuffled_mesh.h"

namespace hexflow::test {
namespace {

TEST(MeshTriangles, MatchBruteForceFacetsWithTheirEdges) {
  // Renumbered at random: the facets' local orders differ from their global orders.
  const TetMesh m = shuffled_mesh(datasets::make_structured_grid(4, 3, 3, 1.0, Vec3::Zero(), datasets::CubeSplit::Alternating5), 5);
  const TetAdjacency adj = build_tet_adjacency(m);
  const MeshEdges edges = build_mesh_edges(m);
  const kernels::MeshTriangles tris = kernels::build_mesh_triangles(m, adj, edges);
  std::map<std::array<VertId, 3>, int> uses;  // sorted facet -> how many tets
  for (const Tet& t : m.tets)
    for (const auto& lv : kTetFacetVerts) {
      std::array<VertId, 3> v = {t[lv[0]], t[lv[1]], t[lv[2]]};
      std::sort(v.begin(), v.end());
      ++uses[v];
    }
  ASSERT_EQ(tris.num_triangles(), uses.size());
  std::map<std::array<VertId, 3>, int> seen;
  for (kernels::TriId k = 0; k < tris.num_triangles(); ++k) {
    const auto& v = tris.verts[k];
    ASSERT_TRUE(uses.count(v)) << "triangle " << k;
    EXPECT_EQ(++seen[v], 1) << "triangle " << k << " twice";
    EXPECT_EQ(tris.border[k], uses[v] == 1 ? 1 : 0);
    // Edges ij, jk, ik, each stored low -> high.
    const std::array<std::array<VertId, 2>, 3> expect = {{{v[0], v[1]}, {v[1], v[2]}, {v[0], v[2]}}};
    for (int e = 0; e < 3; ++e) EXPECT_EQ(edges.edges[tris.edges[k][e]], expect[e]) << "triangle " << k;
  }
  // Every facet maps to the triangle of its vertices.
  for (FacetId f = 0; f < 4 * m.tets.size(); ++f) {
    const Tet& t = m.tets[tet_of(f)];
    const auto& lv = kTetFacetVerts[local_of(f)];
    std::array<VertId, 3> v = {t[lv[0]], t[lv[1]], t[lv[2]]};
    std::sort(v.begin(), v.end());
    EXPECT_EQ(tris.verts[tris.of_facet[f]], v);
  }
}

}  // namespace
}  // namespace hexflow::test
