// CGLS against Eigen's minimum-norm and least-squares solutions, its stopping rule against the
// true residual, and its bits at several thread counts.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "hexflow/kernels/sparse/cgls.h"
#include "hexflow/kernels/sparse/csr_assembly.h"
#include "random_system.h"

namespace hexflow::kernels {
namespace {

template <class T>
using CsrLeastSquares = test_systems::CsrLeastSquaresOf<T>;
using test_systems::random_system;
using test_systems::System;
using test_systems::to_eigen;
using test_systems::to_std;

TEST(Cgls, ConsistentUnderdeterminedSystemGivesTheMinimumNormSolution) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::srand(seed);
    const System s = random_system(seed, 120, 300, 5, 20);
    const Eigen::VectorXd xtrue = Eigen::VectorXd::Random(300);
    const Eigen::VectorXd b = s.dense * xtrue;  // in the range: consistent
    const Eigen::VectorXd ref = s.dense.completeOrthogonalDecomposition().solve(b);
    std::vector<double> x(300, 7.0);  // ignored: the solve starts from 0
    const PcgResult r = solve_cgls(CsrLeastSquares<double>(s.a, s.at, 3), to_std(b), x, {1e-12, 5000});
    ASSERT_TRUE(r.converged) << seed;
    EXPECT_LE(r.relative_residual, 1e-12);
    EXPECT_LT((to_eigen(x) - ref).norm(), 1e-9 * ref.norm()) << seed;
    EXPECT_LT((s.dense * to_eigen(x) - b).norm(), 1.01e-12 * b.norm()) << seed;
  }
}

TEST(Cgls, InconsistentSystemApproachesTheLeastSquaresSolution) {
  const System s = random_system(11, 200, 80, 4, 0);  // overdetermined, full column rank
  const Eigen::VectorXd b = Eigen::VectorXd::Random(200);
  const Eigen::VectorXd ref = s.dense.colPivHouseholderQr().solve(b);
  std::vector<double> x(80);
  const PcgResult r = solve_cgls(CsrLeastSquares<double>(s.a, s.at), to_std(b), x, {1e-12, 400});
  EXPECT_FALSE(r.converged);  // the residual cannot reach 1e-12 |b|
  EXPECT_LT(r.iterations, 400);  // it stops once a cycle no longer lowers the residual
  EXPECT_LT((to_eigen(x) - ref).norm(), 1e-8 * ref.norm());
  EXPECT_NEAR(r.relative_residual, (s.dense * ref - b).norm() / b.norm(), 1e-9);
}

TEST(Cgls, RightHandSideOrthogonalToTheRangeGivesZeroAtOnce) {
  // A = [I; I] (two copies of each unknown), b = (e, -e): A^T b = 0, the least-squares x is 0.
  std::vector<Triplet> t, tt;
  for (index_t i = 0; i < 6; ++i) t.push_back({i, i, 1.0}), t.push_back({i + 6, i, 1.0});
  for (const Triplet& e : t) tt.push_back({e.col, e.row, e.value});
  const CsrMatrix a = assemble_csr(12, 6, t), at = assemble_csr(6, 12, tt);
  std::vector<double> b(12), x(6, 5.0);
  for (std::size_t i = 0; i < 6; ++i) b[i] = double(i + 1), b[i + 6] = -double(i + 1);
  const PcgResult r = solve_cgls(CsrLeastSquares<double>(a, at), b, x, {1e-8, 100});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_DOUBLE_EQ(r.relative_residual, 1.0);
  EXPECT_EQ(x, std::vector<double>(6, 0.0));
}

TEST(Cgls, IterationLimitReportsTheTrueResidual) {
  std::srand(4);
  const System s = random_system(4, 600, 1500, 6, 40);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1500);
  for (int limit : {1, 5, 20}) {
    std::vector<double> x(1500);
    const PcgResult r = solve_cgls(CsrLeastSquares<float>(s.a, s.at), to_std(b), x, {1e-10, limit});
    EXPECT_FALSE(r.converged) << limit;
    EXPECT_EQ(r.iterations, limit);
    EXPECT_NEAR(r.relative_residual, (s.dense * to_eigen(x) - b).norm() / b.norm(), 1e-9) << limit;
  }
}

TEST(Cgls, NonFiniteRightHandSideIsNotConverged) {
  const System s = random_system(3, 20, 30, 4, 0);
  std::vector<double> b(20, 1.0), x(30);
  b[7] = std::numeric_limits<double>::quiet_NaN();
  const PcgResult r = solve_cgls(CsrLeastSquares<double>(s.a, s.at), b, x, {1e-8, 100});
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(std::isnan(r.relative_residual));
}

TEST(Cgls, StopsAtTheToleranceOfTheTrueResidual) {
  const System s = random_system(5, 600, 1500, 6, 40);
  const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1500);
  int previous = 0;
  for (double tol : {1e-2, 1e-5, 1e-10}) {
    std::vector<double> x(1500);
    const PcgResult r = solve_cgls(CsrLeastSquares<double>(s.a, s.at), to_std(b), x, {tol, 10000});
    ASSERT_TRUE(r.converged) << tol;
    const double truth = (s.dense * to_eigen(x) - b).norm() / b.norm();
    EXPECT_LE(truth, 1.01 * tol) << tol;
    EXPECT_NEAR(r.relative_residual, truth, 1e-3 * truth) << tol;
    EXPECT_GT(r.iterations, previous) << tol;
    previous = r.iterations;
  }
}

TEST(Cgls, FloatDirectionsMeetAModerateTolerance) {
  // Random sparse A are ill-conditioned enough that the float recurrences stall above 1e-5
  // without the restarts.
  for (unsigned seed = 8; seed <= 10; ++seed) {
    std::srand(seed);
    const System s = random_system(seed, 400, 1000, 6, 30);
    const Eigen::VectorXd b = s.dense * Eigen::VectorXd::Random(1000);
    const Eigen::VectorXd ref = s.dense.completeOrthogonalDecomposition().solve(b);
    std::vector<double> xd(1000), xf(1000);
    const PcgResult rd = solve_cgls(CsrLeastSquares<double>(s.a, s.at), to_std(b), xd, {1e-5, 10000});
    const PcgResult rf = solve_cgls(CsrLeastSquares<float>(s.a, s.at), to_std(b), xf, {1e-5, 10000});
    ASSERT_TRUE(rd.converged) << seed;
    ASSERT_TRUE(rf.converged) << seed;
    EXPECT_LE(rf.iterations, rd.iterations + rd.iterations / 4 + 2) << seed;
    EXPECT_LT((s.dense * to_eigen(xf) - b).norm(), 1.01e-5 * b.norm()) << seed;
    EXPECT_LT((to_eigen(xf) - ref).norm(), 1e-3 * ref.norm()) << seed;  // still the minimum-norm one
  }
}

TEST(Cgls, ZeroRightHandSideGivesZero) {
  const System s = random_system(3, 50, 90, 4, 0);
  std::vector<double> x(90, 1.0);
  const PcgResult r = solve_cgls(CsrLeastSquares<double>(s.a, s.at), std::vector<double>(50, 0.0), x, {1e-8, 100});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, std::vector<double>(90, 0.0));
}

TEST(Cgls, IdenticalBitsAtAnyThreadCount) {
  // Large enough for several column chunks and parallel sums (no dense copy).
  std::mt19937 rng(21);
  std::vector<Triplet> t, tt;
  for (index_t r = 0; r < 3000; ++r)
    for (int k = 0; k < 8; ++k) {
      const auto c = static_cast<index_t>(rng() % 19998);
      const double v = double(int(rng() % 17) - 8) / 4;
      t.push_back({r, c, v}), tt.push_back({c, r, v});
    }
  const System s{{}, assemble_csr(3000, 19998, t), assemble_csr(19998, 3000, tt)};
  std::vector<double> b(3000);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * double(i));
  std::vector<std::vector<double>> xs;
  for (int threads : {1, 2, 4}) {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, threads);
    std::vector<double> x(19998);
    EXPECT_TRUE(solve_cgls(CsrLeastSquares<float>(s.a, s.at, 3), b, x, {1e-4, 5000}).converged);
    xs.push_back(x);
  }
  EXPECT_EQ(xs[0], xs[1]);
  EXPECT_EQ(xs[0], xs[2]);
}

}  // namespace
}  // namespace hexflow::kernels
