#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <Eigen/Sparse>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <random>

#include "hexflow/kernels/sparse/csr_assembly.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {
namespace {

// Random triplets with many duplicates; values are multiples of 1/8 so that every order of
// summation gives the same bits and the comparison with Eigen can be exact.
std::vector<Triplet> random_triplets(unsigned seed, index_t rows, index_t cols, std::size_t n) {
  std::mt19937 rng(seed);
  std::vector<Triplet> t(n);
  for (auto& x : t) x = {index_t(rng() % rows), index_t(rng() % cols), double(int(rng() % 64) - 32) / 8};
  return t;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> to_eigen(index_t rows, index_t cols, const std::vector<Triplet>& t) {
  std::vector<Eigen::Triplet<double>> et;
  for (const auto& x : t) et.emplace_back(int(x.row), int(x.col), x.value);
  Eigen::SparseMatrix<double, Eigen::RowMajor> m(rows, cols);
  m.setFromTriplets(et.begin(), et.end());
  return m;
}

TEST(CsrAssembly, EqualsEigenExactly) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const index_t rows = 37 * seed, cols = 29 * seed + 3;
    const auto t = random_triplets(seed, rows, cols, 2000 * seed);
    const CsrMatrix m = assemble_csr(rows, cols, t);
    const auto e = to_eigen(rows, cols, t);
    ASSERT_EQ(m.nnz(), std::size_t(e.nonZeros()));
    for (index_t r = 0; r < rows; ++r) {
      ASSERT_EQ(m.row_ptr[r + 1] - m.row_ptr[r], std::size_t(e.outerIndexPtr()[r + 1] - e.outerIndexPtr()[r]));
      for (std::size_t k = m.row_ptr[r]; k < m.row_ptr[r + 1]; ++k) {
        EXPECT_EQ(int(m.col[k]), e.innerIndexPtr()[k]);
        EXPECT_EQ(m.val[k], e.valuePtr()[k]);
      }
    }
  }
}

TEST(CsrAssembly, EmptyRowsAndNoTriplets) {
  const CsrMatrix m = assemble_csr(5, 5, std::vector<Triplet>{{3, 1, 2.0}, {3, 1, 1.0}});
  EXPECT_EQ(m.row_ptr, (std::vector<std::size_t>{0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(m.val[0], 3.0);
  const CsrMatrix z = assemble_csr(4, 4, std::vector<Triplet>{});
  EXPECT_EQ(z.nnz(), 0u);
  EXPECT_EQ(z.row_ptr.size(), 5u);
}

TEST(CsrAssembly, IdenticalBitsAtOneAndTwoThreads) {
  std::mt19937 rng(7);
  std::vector<Triplet> t(50000);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto& x : t) x = {index_t(rng() % 300), index_t(rng() % 300), u(rng)};
  CsrMatrix a, b;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    a = assemble_csr(300, 300, t);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    b = assemble_csr(300, 300, t);
  }
  EXPECT_EQ(a.row_ptr, b.row_ptr);
  EXPECT_EQ(a.col, b.col);
  EXPECT_EQ(a.val, b.val);
}

// SPD test system: a random sparse graph Laplacian plus a positive diagonal.
std::vector<Triplet> spd_triplets(unsigned seed, index_t n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> w(0.1, 2.0);
  std::vector<Triplet> t;
  for (index_t i = 0; i < n; ++i) t.push_back({i, i, 0.01 + w(rng) * 0.1});
  for (index_t e = 0; e < 4 * n; ++e) {
    const auto i = index_t(rng() % n), j = index_t(rng() % n);
    if (i == j) continue;
    const double x = w(rng);
    t.push_back({i, i, x});
    t.push_back({j, j, x});
    t.push_back({i, j, -x});
    t.push_back({j, i, -x});
  }
  return t;
}

TEST(Pcg, MatchesEigenCholesky) {
  const index_t n = 400;
  const auto t = spd_triplets(3, n);
  const CsrMatrix a = assemble_csr(n, n, t);
  std::vector<double> b(n);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& x : b) x = u(rng);

  Eigen::SparseMatrix<double> e = to_eigen(n, n, t);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(e);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd ref = ldlt.solve(Eigen::Map<Eigen::VectorXd>(b.data(), n));

  std::vector<double> inv = diagonal(a), x(n, 0.0);
  for (double& d : inv) d = 1 / d;
  const PcgResult r = solve_pcg(CsrOperator(a), inv, b, x, {1e-14, 5000});
  EXPECT_TRUE(r.converged);
  for (index_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], ref[i], 1e-10 * std::max(1.0, std::abs(ref[i])));
}

// M^-1 from the exact inverses of A's diagonal 3x3 blocks.
class Block3Inverse final : public Preconditioner {
 public:
  explicit Block3Inverse(const Eigen::SparseMatrix<double>& a) {
    for (Eigen::Index k = 0; k < a.rows(); k += 3) {
      Eigen::Matrix3d block;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) block(i, j) = a.coeff(k + i, k + j);
      inv_.push_back(block.inverse());
    }
  }
  std::size_t block() const override { return 3; }
  void apply(std::size_t first, std::size_t last, const double* r, double* z) const override {
    EXPECT_EQ(first % 3, 0u);
    EXPECT_EQ(last % 3, 0u);
    for (std::size_t k = first; k < last; k += 3)
      Eigen::Map<Eigen::Vector3d>(z + (k - first)) = inv_[k / 3] * Eigen::Map<const Eigen::Vector3d>(r + k);
  }

 private:
  std::vector<Eigen::Matrix3d> inv_;
};

TEST(Pcg, BlockPreconditionerMatchesEigenAndSavesIterations) {
  // Strong couplings inside each 3x3 block, weak between blocks: what block Jacobi is for.
  // 3 * 3000 unknowns span several CG chunks, the last one partial.
  const index_t n = 9000;
  std::vector<Triplet> t = spd_triplets(11, n);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> w(5.0, 20.0);
  for (index_t k = 0; k < n; k += 3)
    for (index_t i = k; i < k + 3; ++i)
      for (index_t j = i + 1; j < k + 3; ++j) {
        const double x = w(rng);
        t.insert(t.end(), {{i, i, x}, {j, j, x}, {i, j, -x}, {j, i, -x}});
      }
  const CsrMatrix a = assemble_csr(n, n, t);
  const Eigen::SparseMatrix<double> e = to_eigen(n, n, t);
  std::vector<double> b(n);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double& x : b) x = u(rng);
  // Eigen's own CG as the reference (a Cholesky of this random graph fills in too much).
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg(e);
  cg.setTolerance(1e-15);
  cg.setMaxIterations(20000);
  const Eigen::VectorXd ref = cg.solve(Eigen::Map<Eigen::VectorXd>(b.data(), n));
  ASSERT_EQ(cg.info(), Eigen::Success);

  std::vector<double> x(n, 0.0), xj(n, 0.0), inv = diagonal(a);
  for (double& d : inv) d = 1 / d;
  const PcgResult rb = solve_pcg(CsrOperator(a), Block3Inverse(e), b, x, {1e-13, 5000});
  const PcgResult rj = solve_pcg(CsrOperator(a), inv, b, xj, {1e-13, 5000});
  EXPECT_TRUE(rb.converged);
  EXPECT_TRUE(rj.converged);
  EXPECT_LT(rb.iterations, rj.iterations);
  for (index_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], ref[i], 1e-10 * std::max(1.0, std::abs(ref[i])));
  // The same bits at 1 and 2 threads (three chunks of 4095 unknowns, the last one partial).
  std::vector<double> x1(n, 0.0), x2(n, 0.0);
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    solve_pcg(CsrOperator(a), Block3Inverse(e), b, x1, {1e-13, 5000});
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    solve_pcg(CsrOperator(a), Block3Inverse(e), b, x2, {1e-13, 5000});
  }
  EXPECT_EQ(x1, x2);
}

TEST(Pcg, BlockOperatorSolvesEachColumn) {
  const index_t n = 200;
  const int k = 9;
  const CsrMatrix a = assemble_csr(n, n, spd_triplets(8, n));
  std::vector<double> b(std::size_t{n} * k), x(b.size(), 0.0), inv(b.size());
  const auto d = diagonal(a);
  for (std::size_t i = 0; i < b.size(); ++i) {
    b[i] = std::sin(double(i));
    inv[i] = 1 / d[i / k];
  }
  const PcgResult r = solve_pcg(CsrOperator(a, k), inv, b, x, {1e-13, 5000});
  EXPECT_TRUE(r.converged);
  for (int c = 0; c < k; ++c) {
    std::vector<double> xc(n), yc(n);
    for (index_t i = 0; i < n; ++i) xc[i] = x[i * k + c];
    multiply(a, xc, yc);
    for (index_t i = 0; i < n; ++i) EXPECT_NEAR(yc[i], b[i * k + c], 1e-10);
  }
}

TEST(Pcg, BitwiseIdenticalAtOneAndTwoThreads) {
  const index_t n = 20000;
  const CsrMatrix a = assemble_csr(n, n, spd_triplets(9, n));
  std::vector<double> b(n, 1.0), inv = diagonal(a);
  for (double& d : inv) d = 1 / d;
  std::vector<double> x1(n, 0.0), x2(n, 0.0);
  PcgResult r1, r2;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    r1 = solve_pcg(CsrOperator(a), inv, b, x1, {1e-10, 2000});
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    r2 = solve_pcg(CsrOperator(a), inv, b, x2, {1e-10, 2000});
  }
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(x1, x2);
}

// A CSR matrix on single-precision directions, the products summed in double.
class FloatCsrOperator final : public LinearOperatorOf<float> {
 public:
  explicit FloatCsrOperator(const CsrMatrix& a) : a_(a) {}
  std::size_t size() const override { return a_.rows; }
  void apply(std::span<const float> x, std::span<float> y) const override {
    for (std::size_t r = 0; r < a_.rows; ++r) {
      double acc = 0;
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k) acc += a_.val[k] * double{x[a_.col[k]]};
      y[r] = static_cast<float>(acc);
    }
  }

 private:
  const CsrMatrix& a_;
};

TEST(Pcg, FloatDirectionsReachAModerateToleranceAgainstTheTrueResidual) {
  const index_t n = 20000;
  const CsrMatrix a = assemble_csr(n, n, spd_triplets(9, n));
  std::vector<double> b(n), inv = diagonal(a);
  for (index_t i = 0; i < n; ++i) b[i] = std::cos(0.01 * i);
  for (double& d : inv) d = 1 / d;
  std::vector<double> xd(n, 0.0), xf(n, 0.0);
  const PcgResult rd = solve_pcg(CsrOperator(a), inv, b, xd, {1e-4, 5000});
  const PcgResult rf = solve_pcg(FloatCsrOperator(a), JacobiPreconditioner(inv), b, xf, {1e-4, 5000});
  ASSERT_TRUE(rd.converged);
  ASSERT_TRUE(rf.converged);
  EXPECT_LE(rf.iterations, rd.iterations + rd.iterations / 10 + 2);
  // The true residual, in double, meets the tolerance too: the recurrence did not drift.
  std::vector<double> ax(n);
  multiply(a, xf, ax);
  double rr = 0, bb = 0;
  for (index_t i = 0; i < n; ++i) rr += (b[i] - ax[i]) * (b[i] - ax[i]), bb += b[i] * b[i];
  EXPECT_LT(std::sqrt(rr / bb), 1.05e-4);
  // A nonzero initial guess is rounded to float first, and the solve is deterministic.
  std::vector<double> x1(n, 1.0 / 3.0), x2(n, 1.0 / 3.0);
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    EXPECT_TRUE(solve_pcg(FloatCsrOperator(a), JacobiPreconditioner(inv), b, x1, {1e-4, 5000}).converged);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    EXPECT_TRUE(solve_pcg(FloatCsrOperator(a), JacobiPreconditioner(inv), b, x2, {1e-4, 5000}).converged);
  }
  EXPECT_EQ(x1, x2);
}

TEST(Pcg, ZeroRightHandSideGivesZero) {
  const CsrMatrix a = assemble_csr(3, 3, std::vector<Triplet>{{0, 0, 1}, {1, 1, 1}, {2, 2, 1}});
  std::vector<double> b(3, 0.0), x = {1, 2, 3}, inv(3, 1.0);
  EXPECT_TRUE(solve_pcg(CsrOperator(a), inv, b, x, {}).converged);
  EXPECT_EQ(x, (std::vector<double>{0, 0, 0}));
}

}  // namespace
}  // namespace hexflow::kernels
