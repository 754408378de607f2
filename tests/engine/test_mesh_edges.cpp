#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <map>
#include <set>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_mesh.h"
#include "support/shuffled_mesh.h"

namespace hexflow {
namespace {

// Renumbered at random, some tets dropped, three isolated vertices: buckets of every size,
// empty ones included.
TetMesh shuffled_grid(unsigned seed) {
  return test::shuffled_mesh(datasets::make_structured_grid(5, 4, 3, 1.0), seed, 0.8, 3);
}

TEST(MeshEdges, MatchesABruteForceSetOfEdges) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const TetMesh m = shuffled_grid(seed);
    std::set<std::array<VertId, 2>> ref;
    for (const Tet& t : m.tets)
      for (const auto& e : kTetEdges) ref.insert({std::min(t[e[0]], t[e[1]]), std::max(t[e[0]], t[e[1]])});
    const MeshEdges e = build_mesh_edges(m);
    const std::vector<std::array<VertId, 2>> expected(ref.begin(), ref.end());
    ASSERT_TRUE(std::ranges::equal(e.edges, expected)) << "seed " << seed;
    EXPECT_EQ(count_unique_edges(m), ref.size());
    // lo_ptr: edges whose smaller end is v.
    ASSERT_EQ(e.lo_ptr.size(), m.points.size() + 1);
    for (VertId v = 0; v < m.points.size(); ++v)
      for (EdgeId k = e.lo_ptr[v]; k != e.lo_ptr[v + 1]; ++k) EXPECT_EQ(e.edges[k][0], v);
    // vertex_edge: every edge at v, increasing ids.
    std::map<VertId, std::vector<EdgeId>> around;
    for (EdgeId k = 0; k < e.edges.size(); ++k) around[e.edges[k][0]].push_back(k), around[e.edges[k][1]].push_back(k);
    for (VertId v = 0; v < m.points.size(); ++v) {
      std::vector<EdgeId> got(e.vertex_edge.begin() + static_cast<std::ptrdiff_t>(e.vertex_ptr[v]),
                              e.vertex_edge.begin() + static_cast<std::ptrdiff_t>(e.vertex_ptr[v + 1]));
      std::sort(around[v].begin(), around[v].end());
      EXPECT_EQ(got, around[v]) << "vertex " << v;
    }
    // The per-tet ids agree with the list.
    const auto& ids = e.tet_edge;
    ASSERT_EQ(ids.size(), 6 * m.tets.size());
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (unsigned k = 0; k < 6; ++k) {
        const auto& ed = e.edges[ids[6 * t + k]];
        const VertId a = m.tets[t][kTetEdges[k][0]], b = m.tets[t][kTetEdges[k][1]];
        EXPECT_EQ(ed, (std::array<VertId, 2>{std::min(a, b), std::max(a, b)}));
      }
    // The mean from the structure is bitwise the mesh's average edge length, and close to the
    // plain sum over the reference set.
    double sum = 0;
    for (const auto& ed : ref) sum += (m.points[ed[0]] - m.points[ed[1]]).norm();
    EXPECT_EQ(mean_edge_length(e, m.points), average_edge_length(m));
    EXPECT_NEAR(average_edge_length(m), sum / double(ref.size()), 1e-13);
  }
}

TEST(MeshEdges, IdenticalAtOneAndTwoThreads) {
  const TetMesh m = shuffled_grid(7);
  MeshEdges one, two;
  double mean_one = 0, mean_two = 0;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    one = build_mesh_edges(m);
    mean_one = average_edge_length(m);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    two = build_mesh_edges(m);
    mean_two = average_edge_length(m);
  }
  EXPECT_EQ(one.edges, two.edges);
  EXPECT_EQ(one.vertex_edge, two.vertex_edge);
  EXPECT_EQ(mean_one, mean_two);
}

TEST(MeshEdges, EmptyMeshAndOutOfRangeVertex) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}};
  const MeshEdges e = build_mesh_edges(m);
  EXPECT_TRUE(e.edges.empty());
  EXPECT_TRUE(e.tet_edge.empty());
  EXPECT_EQ(average_edge_length(m), 0.0);
  // The buckets are per vertex: an index past the points must not be written through.
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  EXPECT_THROW(build_mesh_edges(m), InternalError);
  EXPECT_THROW(average_edge_length(m), InternalError);
}

}  // namespace
}  // namespace hexflow
