// CGMN against Eigen's minimum-norm solution and against CGLS, its stopping rule against the
// true residual, and its edge cases.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "hexflow/kernels/sparse/cgls.h"
#include "hexflow/kernels/sparse/cgmn.h"
#include "random_system.h"

namespace hexflow::kernels {
namespace {

using test_systems::random_system;
using test_systems::System;
using test_systems::to_eigen;
using test_systems::to_std;

// The rows of a CSR matrix, swept one by one (rows of zeros skipped: they constrain nothing).
template <class T>
class CsrKaczmarz final : public KaczmarzOperatorOf<T> {
 public:
  explicit CsrKaczmarz(const CsrMatrix& a) : a_(a) {}
  std::size_t rows() const override { return a_.rows; }
  std::size_t cols() const override { return a_.cols; }
  void sweep(std::span<T> x, std::span<const double> b, double omega, bool forward) const override {
    for (std::size_t i = 0; i < a_.rows; ++i) {
      const std::size_t r = forward ? i : a_.rows - 1 - i;
      double ax = 0, aa = 0;
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k)
        ax += a_.val[k] * double{x[a_.col[k]]}, aa += a_.val[k] * a_.val[k];
      if (aa == 0) continue;
      const double delta = omega * ((b.empty() ? 0.0 : b[r]) - ax) / aa;
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k)
        x[a_.col[k]] = static_cast<T>(double{x[a_.col[k]]} + delta * a_.val[k]);
    }
  }
  double residual_norm2(std::span<const double> x, std::span<const double> b) const override {
    double sum = 0;
    for (std::size_t r = 0; r < a_.rows; ++r) {
      double e = b[r];
      for (std::size_t k = a_.row_ptr[r]; k < a_.row_ptr[r + 1]; ++k) e -= a_.val[k] * x[a_.col[k]];
      sum += e * e;
    }
    return sum;
  }

 private:
  const CsrMatrix& a_;
};

TEST(Cgmn, ConsistentUnderdeterminedSystemGivesTheMinimumNormSolution) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::srand(seed);
    const System s = random_system(seed, 120, 300, 5, 20);  // 20 dependent rows
    const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(300);
    const Eigen::VectorXd ref = s.dense.completeOrthogonalDecomposition().solve(b);
    for (double omega : {1.0, 1.5}) {
      std::vector<double> x(300, 7.0);  // ignored: the solve starts from 0
      const PcgResult r = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), x, {1e-12, 5000, omega});
      ASSERT_TRUE(r.converged) << seed << " " << omega;
      EXPECT_LE(r.relative_residual, 1e-12);
      EXPECT_LT((to_eigen(x) - ref).norm(), 1e-9 * ref.norm()) << seed << " " << omega;
      EXPECT_NEAR(r.relative_residual, (s.dense * to_eigen(x) - b).norm() / b.norm(), 1e-14);
    }
  }
}

TEST(Cgmn, TakesFewerIterationsThanCgls) {
  // The sweeps precondition: on random sparse systems too, not only on mesh operators.
  std::srand(6);
  const System s = random_system(6, 400, 1000, 6, 30);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1000);
  std::vector<double> xm(1000), xl(1000);
  const PcgResult m = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), xm, {1e-8, 10000});
  const PcgResult l = solve_cgls(test_systems::CsrLeastSquaresOf<double>(s.a, s.at), to_std(b), xl, {1e-8, 10000});
  ASSERT_TRUE(m.converged);
  ASSERT_TRUE(l.converged);
  EXPECT_LT(m.iterations, l.iterations / 2);
  EXPECT_LT((to_eigen(xm) - to_eigen(xl)).norm(), 1e-5 * to_eigen(xl).norm());
}

TEST(Cgmn, StopsAtTheToleranceOfTheTrueResidual) {
  std::srand(5);
  const System s = random_system(5, 600, 1500, 6, 40);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1500);
  int previous = 0;
  for (double tol : {1e-2, 1e-5, 1e-10}) {
    std::vector<double> x(1500);
    const PcgResult r = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), x, {tol, 10000});
    ASSERT_TRUE(r.converged) << tol;
    const double truth = (s.dense * to_eigen(x) - b).norm() / b.norm();
    EXPECT_LE(truth, tol) << tol;
    EXPECT_NEAR(r.relative_residual, truth, 1e-6 * truth) << tol;
    EXPECT_GT(r.iterations, previous) << tol;
    previous = r.iterations;
  }
}

TEST(Cgmn, SparseResidualChecksOvershootTheToleranceByFewIterations) {
  // The iterates do not depend on the limit: the first iteration count whose true residual
  // meets the tolerance, found by stopping after every count, against the solve's own stop.
  std::srand(5);
  const System s = random_system(5, 600, 1500, 6, 40);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1500);
  const int every = CgmnParams{}.check_every;
  for (double tol : {1e-3, 1e-8}) {
    std::vector<double> x(1500);
    const PcgResult r = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), x, {tol, 10000});
    ASSERT_TRUE(r.converged) << tol;
    int first = 0;
    for (int limit = 1; limit <= r.iterations && first == 0; ++limit) {
      std::vector<double> xl(1500);
      const PcgResult rl = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), xl, {tol, limit});
      if (rl.relative_residual <= tol) first = limit;
    }
    ASSERT_GT(first, 0) << tol;
    EXPECT_GE(r.iterations, first) << tol;
    EXPECT_LT(r.iterations, first + 4 * every) << tol;  // the widest interval between checks
    EXPECT_GE(r.iterations, every) << tol;
  }
}

TEST(Cgmn, IterationLimitReportsTheTrueResidual) {
  std::srand(4);
  const System s = random_system(4, 600, 1500, 6, 40);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1500);
  for (int limit : {1, 5, 22}) {
    std::vector<double> x(1500);
    const PcgResult r = solve_cgmn(CsrKaczmarz<float>(s.a), to_std(b), x, {1e-12, limit});
    EXPECT_FALSE(r.converged) << limit;
    EXPECT_EQ(r.iterations, limit);
    EXPECT_NEAR(r.relative_residual, (s.dense * to_eigen(x) - b).norm() / b.norm(), 1e-9) << limit;
  }
}

TEST(Cgmn, FloatSweepsMeetAModerateToleranceAtTheMinimumNorm) {
  for (unsigned seed = 8; seed <= 10; ++seed) {
    std::srand(seed);
    const System s = random_system(seed, 400, 1000, 6, 30);
    const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1000);
    const Eigen::VectorXd ref = s.dense.completeOrthogonalDecomposition().solve(b);
    std::vector<double> xd(1000), xf(1000);
    const PcgResult rd = solve_cgmn(CsrKaczmarz<double>(s.a), to_std(b), xd, {1e-5, 10000});
    const PcgResult rf = solve_cgmn(CsrKaczmarz<float>(s.a), to_std(b), xf, {1e-5, 10000});
    ASSERT_TRUE(rd.converged) << seed;
    ASSERT_TRUE(rf.converged) << seed;
    EXPECT_LE(rf.iterations, rd.iterations + rd.iterations / 4 + 4) << seed;
    EXPECT_LE((s.dense * to_eigen(xf) - b).norm(), 1e-5 * b.norm()) << seed;
    EXPECT_LT((to_eigen(xf) - ref).norm(), 1e-3 * ref.norm()) << seed;
  }
}

TEST(Cgmn, ZeroAndNonFiniteRightHandSides) {
  const System s = random_system(3, 50, 90, 4, 0);
  std::vector<double> x(90, 1.0);
  PcgResult r = solve_cgmn(CsrKaczmarz<double>(s.a), std::vector<double>(50, 0.0), x, {1e-8, 100});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, std::vector<double>(90, 0.0));
  std::vector<double> b(50, 1.0);
  b[7] = std::numeric_limits<double>::infinity();
  r = solve_cgmn(CsrKaczmarz<double>(s.a), b, x, {1e-8, 100});
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isnan(r.relative_residual));
  EXPECT_EQ(x, std::vector<double>(90, 0.0));
}

TEST(Cgmn, ZeroMatrixStopsAtOnce) {
  // No row constrains anything: the sweeps leave x at 0, (I - Q) = 0, and the residual is |b|.
  const CsrMatrix a = assemble_csr(4, 6, std::vector<Triplet>{});
  std::vector<double> x(6);
  const PcgResult r = solve_cgmn(CsrKaczmarz<double>(a), std::vector<double>(4, 1.0), x, {1e-8, 100});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_DOUBLE_EQ(r.relative_residual, 1.0);
}

}  // namespace
}  // namespace hexflow::kernels
