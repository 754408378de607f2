#include <oneapi/tbb/parallel_for.h>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/frames/frame_field.h"

namespace hexflow::kernels {

using Range = oneapi::tbb::blocked_range<std::size_t>;

double frame_energy(const MeshEdges& edges, const std::vector<Mat3>& rotation) {
  std::vector<SH9> q(rotation.size());
  oneapi::tbb::parallel_for(Range(0, rotation.size(), 256), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) q[v] = sh4_of_frame(rotation[v]);
  });
  return deterministic_sum(edges.edges.size(), 0.0, [&](std::size_t e) {
    return (q[edges.edges[e][0]] - q[edges.edges[e][1]]).squaredNorm();
  });
}

std::vector<CubeRotation> edge_rotations(const MeshEdges& edges, const std::vector<Mat3>& rotation) {
  std::vector<CubeRotation> r(edges.edges.size());
  oneapi::tbb::parallel_for(Range(0, edges.edges.size(), kGrainCheap), [&](const Range& range) {
    for (std::size_t e = range.begin(); e != range.end(); ++e) {
      const auto [i, j] = edges.edges[e];
      r[e] = closest_cube_rotation(rotation[i].transpose() * rotation[j]);
    }
  });
  return r;
}

std::vector<TetId> ff_singular_tets(const TetMesh& mesh, const MeshEdges& edges,
                                    const std::vector<CubeRotation>& edge_rotation) {
  std::vector<std::uint8_t> singular(mesh.tets.size(), 0);
  HEXFLOW_ASSERT(edges.tet_edge.size() == 6 * mesh.tets.size());
  const auto& tet_edges = edges.tet_edge;
  oneapi::tbb::parallel_for(Range(0, mesh.tets.size(), kGrainCheap / 4), [&](const Range& range) {
    for (std::size_t t = range.begin(); t != range.end(); ++t) {
      const Tet& c = mesh.tets[t];
      // R_ab for a directed pair of local vertices, from the i < j table.
      auto r = [&](int a, int b) {
        const CubeRotation rab = edge_rotation[tet_edges[6 * t + kTetLocalEdge[a][b]]];
        return c[a] < c[b] ? rab : rab.inverse();
      };
      singular[t] = tet_is_ff_singular(r) ? 1 : 0;
    }
  });
  std::vector<TetId> out;
  for (std::size_t t = 0; t < singular.size(); ++t)
    if (singular[t]) out.push_back(static_cast<TetId>(t));
  return out;
}

}  // namespace hexflow::kernels
