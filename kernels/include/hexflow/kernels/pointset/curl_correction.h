/// Curl correction (paper §2.4, algorithms.md §4): the minimum-norm per-edge corrections c_ij
/// that make g + c closed around every FF-regular triangle and tangent to the boundary, then
/// clamped to at most gamma |g_ij| per edge.
///
/// Solved from c = 0 by CGMN (CG on symmetric Kaczmarz sweeps) or CGLS (CG on A^T A c =
/// -A^T A g): both keep c in the range of A^T and so converge to the minimum-norm solution. A is
/// matrix-free (its closure rows are signed permutations: only the triangle list is stored, plus
/// the sweep's colour blocks for CGMN or the per-edge incidences for CGLS), rows of unit norm. A has dependent rows (the four closure rows
/// of a tet sum to zero) but A g lies in its range, so the system is consistent.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hexflow/kernels/pointset/edge_transport.h"
#include "hexflow/kernels/pointset/mesh_triangles.h"

namespace hexflow::kernels {

/// CGMN: CG on symmetric Kaczmarz sweeps of the constraints (kernels/sparse/cgmn.h); CGLS: CG
/// on the normal equations (kernels/sparse/cgls.h). Both give the minimum-norm solution; CGMN
/// in about a third of the iterations at ~1.5x the cost of one.
enum class CurlSolver { Cgmn, Cgls };

struct CurlCorrectionParams {
  double gamma = 0.35;       ///< max |c_ij| / |g_ij|; 0 turns the correction off
  /// Relative residual at which the solve stops (CurlCorrectionResult::residual_solved).
  /// CGLS minimises the residual, not the error, so at one residual its error is larger than
  /// the CGNE solve's of earlier versions: on the 1 M engine block 5e-4 gives the hex ratio
  /// CGNE had at 1e-3 (Hnbr 89.2 vs 89.3%; 1e-3: 88.8%) in 349 iterations instead of 534.
  /// The clamp rounds the solution off anyway (CGNE at 1e-3 and 1e-4 gave PGP-singular counts
  /// within 0.3% of each other on fandisk and the bracket). CGMN on the 1 M engine block: 1e-3
  /// takes 96 iterations for Hnbr 89.33%, 5e-4 120 for 89.52%.
  double tolerance = kDefaultTolerance;
  static constexpr double kDefaultTolerance = 5e-4;
  CurlSolver solver = CurlSolver::Cgmn;
  /// CGMN's sweep relaxation, in (0, 2): 0.7 / 1.15 / 1.3 took 124 / 124 / 132 iterations on the
  /// 1 M engine block, 1.0 took 120.
  double omega = 1.0;
  /// Colours CGMN's sweep may take (1..64) before CGLS runs instead; lower only to test that.
  int max_sweep_colours = 64;
  int max_iterations = 1000;  ///< the clamp makes a longer solve moot; `converged` says if it stopped early
  /// A boundary face constrains the frame axis within acos(aligned_cos) of its normal.
  double aligned_cos = 0.9238795325112867;  // cos(pi/8), as the PGP locks
};

struct CurlCorrectionResult {
  std::vector<Vec3> correction;   ///< c_ij per edge (i < j), after the clamp
  std::size_t closure_rows = 0;   ///< 3 per FF-regular triangle
  std::size_t boundary_rows = 0;  ///< one per (boundary edge, frame axis along a face normal)
  std::size_t clamped_edges = 0;  ///< edges whose correction the gamma clamp shortened
  double curl_before = 0;         ///< |A g| (root of the summed squared closure/boundary defects)
  /// |W^1/2 A (g + c)| / |W^1/2 A g| of the unclamped solution, W scaling A's rows to unit
  /// norm (closure rows by 1/sqrt 3): the norm the solve stops in, so <= tolerance if converged.
  double residual_solved = 0;
  double residual_clamped = 0;    ///< the same after the clamp
  int iterations = 0;
  bool converged = false;
  CurlSolver solver = CurlSolver::Cgmn;  ///< the one asked for, or CGLS if CGMN's colouring failed
  std::size_t sweep_colours = 0;          ///< colours of CGMN's sweep blocks (0 where CGMN did not run)
};

/// `ff_singular` flags the triangles excluded from the closure rows (ff_singular_triangles).
CurlCorrectionResult compute_curl_correction(std::span<const Vec3> points, const MeshEdges& edges,
                                             const MeshTriangles& tris, const FrameInput& frames,
                                             const EdgeTransport& transport,
                                             const std::vector<std::uint8_t>& ff_singular,
                                             const CurlCorrectionParams& params);

/// g_ij += c_ij for every edge.
void apply_curl_correction(EdgeTransport& transport, const CurlCorrectionResult& correction);

}  // namespace hexflow::kernels
