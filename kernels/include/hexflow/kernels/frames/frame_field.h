/// Stage 1: a smooth, boundary-aligned frame B_i = h_i Q_i per vertex (Ray, Sokolov, Levy 2016,
/// as in ../shared/docs/algorithms.md §1): one relaxed linear solve in the L4 spherical-harmonic
/// coefficients with the boundary normals as constraints, projection onto valid frames, then
/// diffusion + projection rounds (MBO) while the smoothness energy decreases.
#pragma once
#include <vector>

#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/kernels/frames/cube_rotations.h"
#include "hexflow/kernels/frames/sh_l4.h"

namespace hexflow::kernels {

struct FrameFieldParams {
  double size = 0;                  ///< uniform hex edge h; <= 0: the average edge length
  std::vector<double> vertex_size;  ///< per-vertex h (overrides `size` when not empty)
  double boundary_weight = 10;      ///< scale of the boundary rows (their penalty is its square);
                                    ///< the projection enforces the normals exactly anyway, and a
                                    ///< softer penalty keeps the system well conditioned
  double feature_cos = 0.7;         ///< |cos| making a frame axis follow a face normal (§1.2)
  int max_rounds = 10;              ///< diffusion + projection rounds after initialization
  double round_shift = 0.25;        ///< 1 / (diffusion time) of a round, in units of the mean
                                    ///< vertex degree: smaller diffuses further per round
  double min_relative_gain = 1e-4;  ///< stop when a round lowers the energy by less than this
  double cg_tolerance = 1e-5;       ///< relative residual of the initial solve (its solution is
                                    ///< only projected: 1e-8 gave the same frames within 0.1 deg)
  double round_cg_tolerance = 1e-4; ///< relative residual of the solves of the rounds
};

enum class FrameVertexKind : std::uint8_t {
  Interior,  ///< free
  Normal,    ///< one axis is the boundary normal (smooth boundary point)
  Locked,    ///< sharp edge or corner: frame fixed, aligned with the incident faces
};

struct FrameFieldResult {
  std::vector<Mat3> rotation;            ///< Q_i, columns = frame axes, det +1
  std::vector<double> size;              ///< h_i
  std::vector<FrameVertexKind> kind;     ///< per vertex
  std::vector<TetId> singular_tets;      ///< FF-singular tets (Definition 2), increasing

  std::size_t num_normal_vertices = 0, num_locked_vertices = 0;
  double energy_initial = 0;  ///< sum over edges of |q_i - q_j|^2 after the first projection
  double energy_final = 0;
  int rounds = 0;             ///< accepted diffusion + projection rounds
  int cg_iterations = 0;      ///< over all solves
  double cg_residual = 0;     ///< relative residual of the last solve

  Mat3 frame(VertId v) const { return size[v] * rotation[v]; }  ///< B_i
};

FrameFieldResult compute_frame_field(const TetMesh& mesh, const TetAdjacency& adjacency, const FrameFieldParams& params);

/// Smoothness energy sum_edges |q(Q_i) - q(Q_j)|^2 of a rotation field.
double frame_energy(const MeshEdges& edges, const std::vector<Mat3>& rotation);

/// R_ij = closest cube rotation to Q_i^T Q_j for each edge (i < j); R_ji is its inverse.
std::vector<CubeRotation> edge_rotations(const MeshEdges& edges, const std::vector<Mat3>& rotation);

/// Tets with a face ijk where R_ij R_jk R_ki != I (paper Definition 2), increasing ids.
std::vector<TetId> ff_singular_tets(const TetMesh& mesh, const MeshEdges& edges,
                                    const std::vector<CubeRotation>& edge_rotation);

}  // namespace hexflow::kernels
