/// MeshEdges: the unique edges of a tet mesh (sorted, i < j) and the edges around each vertex.
#pragma once
#include <array>
#include <span>
#include <vector>

#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {

using EdgeId = index_t;

/// The three big arrays are filled in parallel as they are built (NoInitVector: not zeroed
/// first, one thread after the other).
struct MeshEdges {
  NoInitVector<std::array<VertId, 2>> edges;  ///< #E, (i, j) with i < j, sorted lexicographically
  std::vector<std::size_t> vertex_ptr;        ///< #V + 1: edges around v are vertex_edge[vertex_ptr[v] ..)
  NoInitVector<EdgeId> vertex_edge;           ///< 2 #E, increasing edge ids per vertex
  std::vector<EdgeId> lo_ptr;                 ///< #V + 1: edges whose smaller end is v are lo_ptr[v] ..
  NoInitVector<EdgeId> tet_edge;              ///< 6 #T: the edge ids of each tet, in kTetEdges order

  index_t num_edges() const { return static_cast<index_t>(edges.size()); }
  /// The other end of edge e seen from v.
  VertId other(EdgeId e, VertId v) const { return edges[e][0] == v ? edges[e][1] : edges[e][0]; }
};

/// Built by a counting sort of the 6 #T tet edges on their smaller end, whose per-vertex sorts
/// also give every tet its edge ids (no searches); deterministic.
MeshEdges build_mesh_edges(const TetMesh& mesh);

/// Mean length of the edges (each unique edge once): the same value as
/// average_edge_length(mesh), without sorting the tet edges again.
double mean_edge_length(const MeshEdges& edges, std::span<const Vec3> points);

}  // namespace hexflow
