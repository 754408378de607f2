// detail: a copy of a tet mesh numbered along a Morton curve, for the template matching.
#pragma once
#include <vector>

#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels::detail {

/// The matcher's reads (a tet's neighbours, their corner masks, the points of their corners)
/// stay in cache when nearby tets and points have nearby numbers; a mesh read from a file or
/// made by TetGen need not be numbered so. Each tet keeps its vertex order (and orientation).
struct MortonCopy {
  TetMesh mesh;
  TetAdjacency adj;                // the input's adjacency in the copy's numbering
  std::vector<index_t> input_vertex;  // copy vertex -> input vertex
  std::vector<TetId> input_tet;       // copy tet -> input tet
};

/// Deterministic: the numbering depends on the coordinates and the input numbering only.
MortonCopy morton_copy(const TetMesh& mesh, const TetAdjacency& adj);

}  // namespace hexflow::kernels::detail
