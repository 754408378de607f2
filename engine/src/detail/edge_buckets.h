/// detail: the unique edges of a tet mesh grouped by their smaller end (engine-internal).
#pragma once
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::detail {

/// Edges (v, hi[e]) for e in lo_ptr[v] .. lo_ptr[v + 1], hi increasing within v: the unique
/// edges in lexicographic order. Built by a counting sort on the smaller end (~7 keys a
/// bucket) and a sort of each bucket in cache, not by a global sort of the 6 #T 64-bit keys:
/// half the bytes moved, and no log n passes over them. The same at any thread count.
struct EdgeBuckets {
  std::vector<index_t> lo_ptr;  ///< #V + 1
  std::vector<VertId> hi;       ///< #E
};

/// With `tet_edge`, also the edge id of every tet edge (6 #T, kTetEdges order) from the same
/// sort, without searching. Throws InternalError on a vertex id out of range (meshes are
/// validated before).
EdgeBuckets unique_edges_by_lo(const TetMesh& mesh, std::vector<EdgeId>* tet_edge = nullptr);

/// Mean length of those edges, each once (deterministic).
double mean_edge_length(const EdgeBuckets& e, const std::vector<Vec3>& points);

}  // namespace hexflow::detail
