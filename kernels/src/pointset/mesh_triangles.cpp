#include "hexflow/kernels/pointset/mesh_triangles.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_scan.h>

#include <algorithm>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

using Range = oneapi::tbb::blocked_range<std::size_t>;

MeshTriangles build_mesh_triangles(const TetMesh& mesh, const TetAdjacency& adjacency, const MeshEdges& edges) {
  const std::size_t nf = 4 * mesh.tets.size();
  HEXFLOW_ASSERT(adjacency.opposite.size() == nf && edges.tet_edge.size() == 6 * mesh.tets.size());
  // A facet owns its triangle if no facet with a smaller id shares it.
  auto owns = [&](std::size_t f) {
    const FacetId o = adjacency.opposite[f];
    return o == kBorder || o == kNonManifold || f < o;
  };
  MeshTriangles out;
  out.of_facet.resize(nf);
  // Exclusive prefix count of owners gives each owner its triangle id in facet order.
  const std::size_t count = oneapi::tbb::parallel_scan(
      Range(0, nf, kGrainCheap), std::size_t{0},
      [&](const Range& r, std::size_t sum, bool final_pass) {
        for (std::size_t f = r.begin(); f != r.end(); ++f)
          if (owns(f)) {
            if (final_pass) out.of_facet[f] = static_cast<TriId>(sum);
            ++sum;
          }
        return sum;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
  checked_index(count, "triangles");
  out.verts.resize(count);
  out.edges.resize(count);
  out.border.resize(count);
  oneapi::tbb::parallel_for(Range(0, nf, kGrainCheap), [&](const Range& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      if (!owns(f)) continue;
      const TriId t = out.of_facet[f];
      const Tet& c = mesh.tets[tet_of(static_cast<FacetId>(f))];
      const auto& lv = kTetFacetVerts[local_of(static_cast<FacetId>(f))];
      // The facet's local vertices ordered by global id; its edges are three of the tet's.
      std::array<std::uint8_t, 3> l = {lv[0], lv[1], lv[2]};
      if (c[l[0]] > c[l[1]]) std::swap(l[0], l[1]);
      if (c[l[1]] > c[l[2]]) std::swap(l[1], l[2]);
      if (c[l[0]] > c[l[1]]) std::swap(l[0], l[1]);
      out.verts[t] = {c[l[0]], c[l[1]], c[l[2]]};
      const EdgeId* te = &edges.tet_edge[6 * tet_of(static_cast<FacetId>(f))];
      out.edges[t] = {te[kTetLocalEdge[l[0]][l[1]]], te[kTetLocalEdge[l[1]][l[2]]], te[kTetLocalEdge[l[0]][l[2]]]};
      out.border[t] = adjacency.opposite[f] == kBorder ? 1 : 0;
    }
  });
  // Second pass: the non-owners take their opposite's id (written by the first pass).
  oneapi::tbb::parallel_for(Range(0, nf, kGrainCheap), [&](const Range& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f)
      if (!owns(f)) out.of_facet[f] = out.of_facet[adjacency.opposite[f]];
  });
  return out;
}

}  // namespace hexflow::kernels
