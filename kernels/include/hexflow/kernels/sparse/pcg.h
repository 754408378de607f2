/// Preconditioned conjugate gradients on oneTBB (Jacobi or any block-diagonal preconditioner),
/// bitwise reproducible at any thread count (sums over fixed chunks added in a fixed order;
/// updates are element-wise). The frame field, the curl correction and PGP all solve with it.
#pragma once
#include <cstddef>
#include <span>
#include <vector>

#include "hexflow/engine/sparse.h"

namespace hexflow::kernels {

/// y = A x for a symmetric positive definite A of size() rows, on vectors of T: double, or float
/// for a CG whose search directions and their products are stored in single precision (half
/// the memory traffic of a gather-bound product; the iterate and the residual stay double). An
/// operator may keep scratch space, so one object serves one solve at a time (the products
/// themselves run in parallel).
template <class T>
class LinearOperatorOf {
 public:
  virtual ~LinearOperatorOf() = default;
  virtual std::size_t size() const = 0;
  virtual void apply(std::span<const T> x, std::span<T> y) const = 0;
  /// y = A x, returning x . y (summed in double) bitwise identically at any thread count. The
  /// default is apply() then dot(); an operator that sums while it writes y saves CG a pass
  /// over two vectors.
  virtual double apply_dot(std::span<const T> x, std::span<T> y) const;
};
using LinearOperator = LinearOperatorOf<double>;

/// z = M^-1 r for a block-diagonal M with blocks of block() unknowns.
class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  virtual std::size_t block() const { return 1; }
  /// z[i - first] = (M^-1 r)[i] for first <= i < last; first and last are multiples of block().
  virtual void apply(std::size_t first, std::size_t last, const double* r, double* z) const = 0;
};

/// z = M^-1 r on the whole vector at once, for a preconditioner that is not block-diagonal (a
/// multigrid cycle). Must be symmetric positive definite and deterministic.
class GlobalPreconditioner {
 public:
  virtual ~GlobalPreconditioner() = default;
  virtual void apply(std::span<const double> r, std::span<double> z) const = 0;
};

/// M = diag(A), given as its inverse.
class JacobiPreconditioner final : public Preconditioner {
 public:
  explicit JacobiPreconditioner(std::span<const double> inv_diag) : inv_diag_(inv_diag) {}
  void apply(std::size_t first, std::size_t last, const double* r, double* z) const override {
    for (std::size_t i = first; i < last; ++i) z[i - first] = inv_diag_[i] * r[i];
  }

 private:
  std::span<const double> inv_diag_;
};

/// A CSR matrix acting on `block` interleaved right-hand sides: x[block * j + c] is entry j of
/// column c. block = 1 is the plain product.
class CsrOperator final : public LinearOperator {
 public:
  explicit CsrOperator(const CsrMatrix& a, int block = 1) : a_(a), block_(block) {}
  std::size_t size() const override { return std::size_t{a_.rows} * block_; }
  void apply(std::span<const double> x, std::span<double> y) const override;

 private:
  const CsrMatrix& a_;
  int block_;
};

/// y = A x (parallel over rows).
void multiply(const CsrMatrix& a, std::span<const double> x, std::span<double> y, int block = 1);
/// Diagonal of A (0 where absent).
std::vector<double> diagonal(const CsrMatrix& a);
/// Deterministic dot product (summed in double).
double dot(std::span<const double> a, std::span<const double> b);
double dot(std::span<const float> a, std::span<const float> b);

struct PcgParams {
  double tolerance = 1e-10;   ///< stop when |r| <= tolerance * |b|
  int max_iterations = 10000;
};

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;  ///< |b - A x| / |b| (recurrence estimate at exit)
  bool converged = false;
};

/// Scratch vectors of a solve, kept between solves of the same size to avoid reallocating; the
/// search direction p and q = A p are of the operator's scalar T.
template <class T>
struct PcgWorkspaceOf {
  std::vector<double> r, partial;
  std::vector<T> p, q;
};
using PcgWorkspace = PcgWorkspaceOf<double>;

/// Solves A x = b from the initial x to |b - A x| <= tolerance |b| (recurrence residual). Three
/// passes per iteration: q = A p with p . q (two where the operator has no fused apply_dot);
/// x, r updated with r . r and r . z; p = z + beta p.
/// z = M^-1 r is recomputed per fixed chunk in the last two passes instead of being stored (for
/// a block preconditioner that reads less than a stored z would), and the chunks' partial sums
/// are added in chunk order: bitwise identical at any thread count.
/// With T = float, p is rounded to float each iteration and the initial x to float precision
/// (so that the first residual is that of the x the iteration updates, up to the float
/// rounding of A x0; exact for x0 = 0); x, r, the
/// scalars and every sum stay double, so the recurrence residual drifts from the true one only
/// by about float epsilon times |b|: fine for tolerances well above 1e-6, not for tighter ones.
template <class T>
PcgResult solve_pcg(const LinearOperatorOf<T>& a, const Preconditioner& m, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspaceOf<T>* workspace = nullptr);
// Instantiated in pcg.cpp for these two only.
extern template class LinearOperatorOf<double>;
extern template class LinearOperatorOf<float>;
extern template PcgResult solve_pcg(const LinearOperatorOf<double>&, const Preconditioner&, std::span<const double>,
                                    std::span<double>, const PcgParams&, PcgWorkspaceOf<double>*);
extern template PcgResult solve_pcg(const LinearOperatorOf<float>&, const Preconditioner&, std::span<const double>,
                                    std::span<double>, const PcgParams&, PcgWorkspaceOf<float>*);

/// The same with a GlobalPreconditioner: z = M^-1 r is stored (one more vector, one more pass
/// per iteration than the block-diagonal solver), the sums as there.
PcgResult solve_pcg(const LinearOperator& a, const GlobalPreconditioner& m, std::span<const double> b,
                    std::span<double> x, const PcgParams& params);

/// The same with the Jacobi preconditioner x -> inv_diag .* x.
PcgResult solve_pcg(const LinearOperator& a, std::span<const double> inv_diag, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspace* workspace = nullptr);

}  // namespace hexflow::kernels
