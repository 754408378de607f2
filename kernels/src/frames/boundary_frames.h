/// detail: boundary constraints of the frame field (algorithms.md §1.2).
#pragma once
#include <vector>

#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/frames/frame_field.h"

namespace hexflow::kernels::detail {

struct BoundaryFrames {
  std::vector<FrameVertexKind> kind;  ///< per vertex
  std::vector<Vec3> normal;           ///< area-weighted unit normal (Normal vertices)
  std::vector<Mat3> locked;           ///< the fixed frame (Locked vertices), identity elsewhere
};

/// Classifies every vertex from the outward normals of its border facets: smooth boundary
/// points get their normal, sharp edges and corners (two or more frame axes each within
/// `feature_cos` of a face normal) a locked frame built from those normals. Vertices in no tet
/// are locked to the identity.
BoundaryFrames classify_boundary(const TetMesh& mesh, const TetAdjacency& adjacency, double feature_cos);

}  // namespace hexflow::kernels::detail
