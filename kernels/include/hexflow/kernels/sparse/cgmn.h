/// CGMN (Björck & Elfving 1979): conjugate gradients accelerating symmetric Kaczmarz sweeps
/// (SSOR on A A^T), for the minimum-norm solution of a consistent system A x = b.
///
/// A forward Kaczmarz sweep projects x onto each row's hyperplane in turn (relaxed by omega),
/// the backward sweep does the rows in exactly the reverse order; the double sweep is the
/// affine map x -> Q x + R b with Q symmetric, 0 <= Q <= I for 0 < omega < 2. CG solves
/// (I - Q) x = R b. Every step adds multiples of rows of A to x, so from x = 0 the iterates stay
/// in range(A^T) and converge to the minimum-norm solution, as CGLS's do. The sweeps make it CG
/// on A A^T preconditioned by SSOR (CGLS has no preconditioner beyond the rows' scaling): on the
/// curl correction's constraints it takes a third of CGLS's iterations (120 vs 349 on the 1 M-tet
/// engine block, 256 vs 780 at 10 M) at ~1.5x the cost of one (bench/RESULTS.md).
#pragma once
#include <cstddef>
#include <span>

#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

/// The rows of A, as sweeps on vectors of T (double, or float: the swept vector is the
/// direction p, rounded to T; x, the residual and every sum stay double. The image (I - Q) p =
/// p - sweep(p) then carries a rounding of ~1e-7 |p|, large relative to the image for the
/// slowest directions: float suits moderate tolerances, >= 1e-5 as in the curl correction). An operator whose rows fall into groups that share no
/// column (colours) may run each group in parallel: the result must not depend on the thread count.
template <class T>
class KaczmarzOperatorOf {
 public:
  virtual ~KaczmarzOperatorOf() = default;
  virtual std::size_t rows() const = 0;
  virtual std::size_t cols() const = 0;
  /// For every row i in a fixed order (forward) or exactly its reverse (backward):
  /// x += omega (b_i - a_i . x) a_i / |a_i|^2 (in double, stored as T), with b = 0 where b is empty.
  virtual void sweep(std::span<T> x, std::span<const double> b, double omega, bool forward) const = 0;
  /// |b - A x|^2, summed bitwise identically at any thread count.
  virtual double residual_norm2(std::span<const double> x, std::span<const double> b) const = 0;
};

struct CgmnParams {
  double tolerance = 1e-10;  ///< stop when |b - A x| <= tolerance |b|
  int max_iterations = 10000;
  double omega = 1.0;        ///< relaxation of the sweeps, in (0, 2)
  int check_every = 4;       ///< least iterations between two computations of |b - A x|
};

/// Solves A x = b from x = 0 (x's input is ignored). Each iteration is one double sweep (on a T
/// copy w of the direction p, with b = 0: (I - Q) p = p - w) and three fused vector passes.
/// |b - A x| is computed after check_every iterations, then at intervals of check_every to
/// 4 check_every (half what the convergence rate so far predicts is left), and at the end
/// (relative_residual is that true value). Stops on the tolerance, the iteration limit, a
/// breakdown (p . (I - Q) p <= 0: p in the kernel of A up to rounding), or a stall (no lower
/// |b - A x| in 8 checks: a floor of the rounding). Bitwise reproducible at any thread count if
/// the operator is.
template <class T>
PcgResult solve_cgmn(const KaczmarzOperatorOf<T>& a, std::span<const double> b, std::span<double> x,
                     const CgmnParams& params);
extern template PcgResult solve_cgmn(const KaczmarzOperatorOf<double>&, std::span<const double>, std::span<double>,
                                     const CgmnParams&);
extern template PcgResult solve_cgmn(const KaczmarzOperatorOf<float>&, std::span<const double>, std::span<double>,
                                     const CgmnParams&);

}  // namespace hexflow::kernels
