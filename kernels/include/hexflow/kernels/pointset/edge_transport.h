/// Per-edge data of the parameterization (paper eq. 3-4, algorithms.md §0): the cube rotation
/// R_ij between the frames of the two ends and the expected parameter change g_ij.
#pragma once
#include <Eigen/Core>
#include <span>
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/kernels/frames/cube_rotations.h"

namespace hexflow::kernels {

/// The frame field as the point-set stage reads it: B_i = size[i] * rotation[i].
struct FrameInput {
  std::span<const Eigen::Matrix3d> rotation;  ///< Q_i, det +1, columns = frame axes
  std::span<const double> size;               ///< h_i > 0
};

/// For every edge e = (i < j): M_i = R_ij M_j + t_ij, and u_i + g_ij = R_ij u_j + t_ij.
struct EdgeTransport {
  std::vector<CubeRotation> rotation;  ///< R_ij, closest cube rotation to Q_i^T Q_j
  std::vector<Vec3> gradient;          ///< g_ij = (B_i^-1 + R_ij B_j^-1)(x_j - x_i) / 2, grid cells
};

EdgeTransport compute_edge_transport(std::span<const Vec3> points, const MeshEdges& edges, const FrameInput& frames);

/// R from `from`'s map to the other end's: R_ij if from is the smaller end, else R_ji = R_ij^T.
inline CubeRotation rotation_from(const MeshEdges& edges, const std::vector<CubeRotation>& r, EdgeId e, VertId from) {
  return edges.edges[e][0] == from ? r[e] : r[e].inverse();
}

/// Rejects frames that are not usable (size count mismatch, non-finite or non-positive sizes,
/// non-finite rotations; one of each per point): throws GeometryError naming the first bad
/// vertex, by id and position.
void check_frames(const FrameInput& frames, std::span<const Vec3> points);

}  // namespace hexflow::kernels
