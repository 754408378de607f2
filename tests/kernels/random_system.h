// Random sparse test systems, and A as a CSR least-squares operator, shared by the CGLS and
// CGMN tests.
#pragma once
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "hexflow/engine/sparse.h"
#include "hexflow/kernels/sparse/cgls.h"
#include "hexflow/kernels/sparse/csr_assembly.h"

namespace hexflow::kernels::test_systems {

// A as a CSR matrix and its transpose, for vectors of T; columns in blocks of `block`.
template <class T>
class CsrLeastSquaresOf final : public LeastSquaresOperatorOf<T> {
 public:
  CsrLeastSquaresOf(const CsrMatrix& a, const CsrMatrix& at, std::size_t block = 1) : a_(a), at_(at), block_(block) {}
  std::size_t rows() const override { return a_.rows; }
  std::size_t cols() const override { return a_.cols; }
  std::size_t block() const override { return block_; }
  double apply(std::span<const T> x, std::span<T> y) const override {
    double yy = 0;
    for (std::size_t r = 0; r < a_.rows; ++r) {
      double acc = 0;
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k) acc += a_.val[k] * double{x[a_.col[k]]};
      y[r] = static_cast<T>(acc);
      yy += acc * acc;
    }
    return yy;
  }
  void apply_double(std::span<const double> x, std::span<double> y) const override {
    for (std::size_t r = 0; r < a_.rows; ++r) {
      double acc = 0;
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k) acc += a_.val[k] * x[a_.col[k]];
      y[r] = acc;
    }
  }
  void apply_transpose(std::size_t first, std::size_t last, std::span<const T> y, double* out) const override {
    EXPECT_EQ(first % block_, 0u);
    EXPECT_TRUE(last % block_ == 0 || last == at_.rows);
    for (std::size_t c = first; c < last; ++c) {
      double acc = 0;
      for (std::size_t k = at_.row_ptr[c]; k < at_.row_ptr[c + 1]; ++k) acc += at_.val[k] * double{y[at_.col[k]]};
      out[c - first] = acc;
    }
  }

 private:
  const CsrMatrix &a_, &at_;
  std::size_t block_;
};

struct System {
  Eigen::MatrixXd dense;
  CsrMatrix a, at;
};

// rows x cols with `nnz_per_row` random entries per row; the last `dependent` rows are sums of
// two earlier ones (a rank-deficient A, as the curl constraints of a tet are).
inline System random_system(unsigned seed, index_t rows, index_t cols, int nnz_per_row, index_t dependent) {
  std::mt19937 rng(seed);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(rows, cols);
  for (index_t r = 0; r + dependent < rows; ++r)
    for (int k = 0; k < nnz_per_row; ++k) d(r, rng() % cols) += double(int(rng() % 17) - 8) / 4;
  for (index_t r = rows - dependent; r < rows; ++r) d.row(r) = d.row(rng() % (rows - dependent)) + d.row(rng() % (rows - dependent));
  std::vector<Triplet> t, tt;
  for (index_t r = 0; r < rows; ++r)
    for (index_t c = 0; c < cols; ++c)
      if (d(r, c) != 0) t.push_back({r, c, d(r, c)}), tt.push_back({c, r, d(r, c)});
  return {d, assemble_csr(rows, cols, t), assemble_csr(cols, rows, tt)};
}

inline std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
inline Eigen::VectorXd to_eigen(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())); }

}  // namespace hexflow::kernels::test_systems
