/// Jacobi-preconditioned conjugate gradients on oneTBB, bitwise reproducible at any thread
/// count (dot products are fixed-block deterministic reductions; updates are element-wise).
#pragma once
#include <cstddef>
#include <span>

#include "hexflow/engine/sparse.h"

namespace hexflow::kernels {

/// y = A x for a symmetric positive definite A of size() rows.
class LinearOperator {
 public:
  virtual ~LinearOperator() = default;
  virtual std::size_t size() const = 0;
  virtual void apply(std::span<const double> x, std::span<double> y) const = 0;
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
/// Deterministic dot product.
double dot(std::span<const double> a, std::span<const double> b);

struct PcgParams {
  double tolerance = 1e-10;   ///< stop when |r| <= tolerance * |b|
  int max_iterations = 10000;
};

struct PcgResult {
  int iterations = 0;
  double relative_residual = 0;  ///< |b - A x| / |b| (recurrence estimate at exit)
  bool converged = false;
};

/// Scratch vectors of a solve, kept between solves of the same size to avoid reallocating.
struct PcgWorkspace {
  std::vector<double> r, z, p, q;
};

/// Solves A x = b from the initial x, with the preconditioner x -> inv_diag .* x.
PcgResult solve_pcg(const LinearOperator& a, std::span<const double> inv_diag, std::span<const double> b,
                    std::span<double> x, const PcgParams& params, PcgWorkspace* workspace = nullptr);

}  // namespace hexflow::kernels
