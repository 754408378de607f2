/// detail: the unique edges of a tet mesh grouped by their smaller end (engine-internal).
#pragma once
#include <span>
#include <vector>

#include "hexflow/engine/parallel.h"

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::detail {

/// Edges (v, hi[e]) for e in lo_ptr[v] .. lo_ptr[v + 1], hi increasing within v: the unique
/// edges in lexicographic order. Built by a counting sort on the smaller end (~28 keys a
/// bucket) and a sort of each bucket in cache, not by a global sort of the 6 #T 64-bit keys:
/// half the bytes moved, and no log n passes over them. The same at any thread count.
struct EdgeBuckets {
  std::vector<index_t> lo_ptr;  ///< #V + 1
  NoInitVector<VertId> hi;      ///< #E
};

/// With `tet_edge`, also the edge id of every tet edge (6 #T, kTetEdges order) from the same
/// sort, without searching. Throws InternalError on a vertex id out of range (meshes are
/// validated before).
EdgeBuckets unique_edges_by_lo(const TetMesh& mesh, NoInitVector<EdgeId>* tet_edge = nullptr);

/// Mean length of the edges (v, hi(k)) for k in lo_ptr[v] .. lo_ptr[v + 1]: summed per vertex,
/// then over the vertices in order, so the value depends on the mesh alone.
template <class Hi>
double mean_length_by_lo(const std::vector<index_t>& lo_ptr, std::span<const Vec3> points, Hi&& hi) {
  if (lo_ptr.empty() || lo_ptr.back() == 0) return 0.0;
  const std::size_t nv = lo_ptr.size() - 1;
  const double sum = deterministic_sum(nv, 0.0, [&](std::size_t v) {
    double s = 0;
    for (index_t k = lo_ptr[v]; k != lo_ptr[v + 1]; ++k) s += (points[v] - points[hi(k)]).norm();
    return s;
  });
  return sum / static_cast<double>(lo_ptr[nv]);
}

/// Mean length of those edges, each once (deterministic).
double mean_edge_length(const EdgeBuckets& e, const std::vector<Vec3>& points);

}  // namespace hexflow::detail
