/// Aggregation multigrid for connection Laplacians on 2-vectors (PGP's D - W, where each
/// off-diagonal 2x2 block is minus a rotation or reflection), used as the preconditioner of CG.
///
/// A connection Laplacian's smooth vectors are not constant but "parallel": z_q ~ W_qp z_p along
/// each edge. So the tentative prolongation of an aggregate carries its root's 2-vector to each
/// member through the couplings along the aggregation tree (z_p = T_p z_root, T_p orthogonal),
/// and the coarse matrix is the Galerkin product P^T A P, again a connection Laplacian (its
/// blocks are sums of rotations; the next level's transports are their nearest orthogonal
/// matrices). Unsmoothed aggregation keeps P^T A P as sparse as A's aggregate graph. Below the
/// finest level a V-cycle (damped block Jacobi, the same sweeps before and after, an exact dense
/// solve on the coarsest level); the finest level is additive (Jacobi plus the coarse
/// correction, no product with the fine matrix). Both are symmetric positive definite, as CG
/// requires.
///
/// Everything is deterministic: aggregation is a serial pass in row order (cheap next to the
/// solve), the Galerkin rows are summed in a fixed order, and the coarse matrices are made exactly
/// symmetric (each lower block is the transpose of the upper one): the same preconditioner, bit
/// for bit, at any thread count.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hexflow/engine/index.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

/// A 2x2 block, row-major: (y0, y1) = (a00 x0 + a01 x1, a10 x0 + a11 x1).
struct Block2f {
  float a00, a01, a10, a11;
};

/// The fine matrix in block rows. Row p: diagonal block diag[p] * I, off-diagonal blocks off[k]
/// at columns col[k] for row_ptr[p] <= k < row_ptr[p + 1] (columns distinct, the pattern and the
/// blocks symmetric: the block (q, p) is the transpose of (p, q)). A fixed row is the identity
/// (its stored blocks are ignored) and the free rows' blocks in fixed columns must be zero: a
/// Dirichlet unknown eliminated into the right-hand side. The arrays are not copied: they must
/// outlive the ConnectionAmg built on them. Free rows need diag[p] > 0.
struct ConnectionMatrixView {
  std::span<const std::size_t> row_ptr;
  std::span<const index_t> col;
  std::span<const Block2f> off;
  std::span<const double> diag;
  std::span<const std::uint8_t> fixed;
};

struct ConnectionAmgParams {
  std::size_t coarsest_rows = 200;  ///< stop coarsening here (solved densely up to 600 free rows)
  int sweeps = 3;                   ///< Jacobi sweeps before and after each coarse correction
  double fine_weight = 2.0 / 3.0;   ///< the finest level's Jacobi weight: S = weight D^-1
};

/// The hierarchy and its V-cycle: apply(r, z) sets z = M^-1 r (vectors interleaved, 2 per row).
/// One object serves one solve at a time (the cycle keeps its vectors between calls).
class ConnectionAmg final : public GlobalPreconditioner {
 public:
  ConnectionAmg(const ConnectionMatrixView& a, const ConnectionAmgParams& params = {});
  ~ConnectionAmg() override;
  ConnectionAmg(const ConnectionAmg&) = delete;
  ConnectionAmg& operator=(const ConnectionAmg&) = delete;

  std::size_t size() const;
  void apply(std::span<const double> r, std::span<double> z) const override;

  /// Block rows per level, finest first (the last is solved densely).
  std::vector<std::size_t> level_rows() const;
  /// Stored off-diagonal blocks per level.
  std::vector<std::size_t> level_blocks() const;

  struct Level;     // defined in the .cpp
  struct Coarsest;

 private:
  void restrict_to(std::size_t l, const double* r) const;
  void cycle(std::size_t l) const;
  std::vector<std::unique_ptr<Level>> levels_;
  std::unique_ptr<Coarsest> coarsest_;
  int sweeps_;
};

}  // namespace hexflow::kernels
