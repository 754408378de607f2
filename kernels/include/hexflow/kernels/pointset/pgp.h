/// Volumetric Periodic Global Parameterization (paper §2.2, algorithms.md §3): per vertex and
/// axis a unit complex z_i[d] ~ exp(2 pi i u_i[d]); each edge asks z_i[d] e^{2 pi i g_ij[d]} to
/// equal z_j[r] (or its conjugate when R_ij maps axis d to -r). Least squares over all edges
/// is a connection Laplacian D - W in the (a, b) = (Re z, Im z) unknowns; boundary-aligned axes
/// are locked to z = (L, 0), i.e. u = 0, and eliminated. Assembled with the parallel CSR kernel
/// and solved with the parallel PCG, preconditioned by the aggregation multigrid of the
/// connection Laplacian (sparse/connection_amg.h) or, on request, by its diagonal.
///
/// Derivation of the rows (the corrected paper eq. 5), per edge i < j, axis d, r = perm_d(R_ij),
/// s = sign_d(R_ij), theta = 2 pi g_ij[d]:
///   z_i e^{i theta} = z_j[r]        (s = +1)     or      = conj(z_j[r])   (s = -1)
///   real part:  cos(theta) a_i - sin(theta) b_i - a_j       = 0
///   imag part:  sin(theta) a_i + cos(theta) b_i - s b_j     = 0
/// Normal equations: diagonal block (i,d) = deg(i) I2, off-diagonal block (i,d)-(j,r) = -W with
///   W = [[cos, s sin], [-sin, s cos]]   and the symmetric block W^T.
#pragma once
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "hexflow/kernels/pointset/edge_transport.h"
#include "hexflow/kernels/pointset/mesh_triangles.h"
#include "hexflow/kernels/pointset/param_singularities.h"

namespace hexflow::kernels {

struct PgpParams {
  /// A frame axis within pi/8 of a boundary face normal is locked (u = 0 on the boundary).
  double boundary_cos = std::cos(std::numbers::pi / 8);
  double tolerance = 1e-9;  ///< CG relative residual; |z| decays away from the locks, so tight
  int max_iterations = 20000;
  /// Precondition CG with the aggregation multigrid of the connection Laplacian (else Jacobi).
  bool multigrid = true;
};

struct PgpResult {
  std::vector<Vec3> u;               ///< u_i in (-1/2, 1/2] grid cells, per vertex and axis
  std::vector<IVec3> translation;    ///< t_ij per edge (i < j); t_ji = -R_ji t_ij
  std::size_t locked_unknowns = 0;   ///< (vertex, axis) pairs locked by a boundary normal
  std::size_t component_locks = 0;   ///< extra locks of connected components without any
  std::size_t unreliable_vertices = 0;  ///< an axis with |z| < 1e-3 |z_locked|: u is noise there
  std::vector<std::size_t> multigrid_levels;  ///< block rows per level (empty: Jacobi)
  bool jacobi_fallback = false;  ///< the multigrid-preconditioned CG did not converge: Jacobi finished
  int iterations = 0;
  double residual = 0;  ///< CG relative residual
  bool converged = false;
};

/// `transport` holds R_ij and the (curl-corrected) g_ij.
PgpResult compute_pgp(std::span<const Vec3> points, const MeshEdges& edges, const MeshTriangles& tris,
                      const FrameInput& frames, const EdgeTransport& transport, const PgpParams& params);

/// t_ij = round(u_i + g_ij - R_ij u_j) per edge.
std::vector<IVec3> integer_translations(const MeshEdges& edges, const EdgeTransport& transport,
                                        const std::vector<Vec3>& u);

}  // namespace hexflow::kernels
