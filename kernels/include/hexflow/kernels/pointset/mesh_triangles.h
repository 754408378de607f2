/// The unique triangles of a tet mesh with their edges: the support of the curl-correction
/// closure rows and of the FF/PGP singularity tests (paper Definitions 2 and 3).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels {

using TriId = index_t;

struct MeshTriangles {
  std::vector<std::array<VertId, 3>> verts;  ///< #F, sorted i < j < k
  std::vector<std::array<EdgeId, 3>> edges;  ///< #F, the edges ij, jk, ik (all stored low -> high)
  std::vector<std::uint8_t> border;          ///< #F, 1 on the boundary of the mesh
  std::vector<TriId> of_facet;               ///< 4 #T: the triangle of each tet facet

  index_t num_triangles() const { return static_cast<index_t>(verts.size()); }
};

/// Triangles numbered in the order of their first facet (4 t + lf, the facet of the smaller
/// tet for an interior one): deterministic, parallel. Non-manifold facets count as interior.
MeshTriangles build_mesh_triangles(const TetMesh& mesh, const TetAdjacency& adjacency, const MeshEdges& edges);

}  // namespace hexflow::kernels
