/// CGLS: conjugate gradients on the normal equations A^T A x = A^T b, run from x = 0 so that, for
/// a consistent system A x = b (underdetermined, rank-deficient rows allowed), it converges to
/// the minimum-norm solution. It minimises |b - A x| over the Krylov space, so it reaches a
/// residual tolerance in no more iterations than CG on A A^T (CGNE) does, and its vectors are
/// of A's columns, not of its rows (in exact arithmetic: with rounding, see the cycles below).
/// Bitwise reproducible at any thread count.
#pragma once
#include <cstddef>
#include <span>

#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

/// A rows() x cols() matrix, for vectors of T (double, or float for directions stored in single
/// precision as in solve_pcg).
template <class T>
class LeastSquaresOperatorOf {
 public:
  virtual ~LeastSquaresOperatorOf() = default;
  virtual std::size_t rows() const = 0;
  virtual std::size_t cols() const = 0;
  /// Columns come in blocks of this many: apply_transpose's ranges are whole blocks.
  virtual std::size_t block() const { return 1; }
  /// y = A x (summed in double, stored as T); returns y . y summed in double, bitwise
  /// identically at any thread count.
  virtual double apply(std::span<const T> x, std::span<T> y) const = 0;
  /// y = A x in double throughout (for the true residual).
  virtual void apply_double(std::span<const double> x, std::span<double> y) const = 0;
  /// out[k - first] = (A^T y)[k] for first <= k < last, summed in double. Called in parallel
  /// on disjoint column ranges of whole blocks.
  virtual void apply_transpose(std::size_t first, std::size_t last, std::span<const T> y, double* out) const = 0;
};

/// Solves A x = b in the least-squares sense from x = 0 (x's input is ignored) until the
/// residual |b - A x| <= tolerance |b|, or max_iterations. Per iteration one product by A (with
/// |q|^2), one by A^T fused with the updates of x and of s = A^T r (recurred, as in the textbook
/// CGLS), and the update of p; no vector of rows is kept: |r|^2 follows the recurrence
/// |r_k+1|^2 = |r_k|^2 - alpha_k |s_k|^2. It runs in cycles: when the recurrences have fallen
/// 1e10 (they drift: cancellation, float rounding) or the solve would stop, r = b - A x is
/// recomputed in double, and unless it is within the tolerance, out of iterations or no lower
/// than at the cycle's start (the least-squares solution of an inconsistent system), CGLS restarts
/// from it. relative_residual is that true |b - A x| / |b|; iterations counts products by A
/// (the restarts' are not counted). One operator object serves one solve at a time.
/// With T = float, the directions p and their images q = A p are rounded to float; x, s and
/// every sum stay double, and the restarts keep the result honest at any tolerance (below
/// ~1e-6 they come often: use double there).
template <class T>
PcgResult solve_cgls(const LeastSquaresOperatorOf<T>& a, std::span<const double> b, std::span<double> x,
                     const PcgParams& params);
extern template class LeastSquaresOperatorOf<double>;
extern template class LeastSquaresOperatorOf<float>;
extern template PcgResult solve_cgls(const LeastSquaresOperatorOf<double>&, std::span<const double>,
                                     std::span<double>, const PcgParams&);
extern template PcgResult solve_cgls(const LeastSquaresOperatorOf<float>&, std::span<const double>,
                                     std::span<double>, const PcgParams&);

}  // namespace hexflow::kernels
