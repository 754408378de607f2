#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <random>

#include "hexflow/kernels/sparse/connection_amg.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {
namespace {

Eigen::Matrix2d rotation(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// A connection Laplacian on an nx x ny x nz grid graph (6 neighbours and one diagonal per cell
// face, as a tet mesh has): per node a random orthogonal frame G_p; per edge W_pq = G_p R(noise)
// G_q^T (noise = 0: flat, every G_p u is a null vector before the locks). Rows at x = 0 are fixed
// (Dirichlet); A_pq = -W_pq in float, A_qp its exact transpose, diag = degree.
struct Problem {
  std::size_t n = 0;
  std::vector<std::size_t> row_ptr;
  std::vector<index_t> col;
  std::vector<Block2f> off;
  std::vector<double> diag;
  std::vector<std::uint8_t> fixed;
  std::vector<double> b;

  ConnectionMatrixView view() const { return {row_ptr, col, off, diag, fixed}; }

  Problem(int nx, int ny, int nz, double noise, unsigned seed, bool reflections = true) {
    n = static_cast<std::size_t>(nx * ny * nz);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    std::normal_distribution<double> jitter(0.0, noise);
    std::vector<Eigen::Matrix2d> g(n);
    for (auto& m : g) {
      m = rotation(angle(rng));
      if (reflections && rng() % 3 == 0) m.col(1) *= -1;
    }
    auto id = [&](int x, int y, int z) { return static_cast<std::size_t>((z * ny + y) * nx + x); };
    std::vector<std::vector<std::pair<index_t, Eigen::Matrix2d>>> rows(n);
    auto link = [&](std::size_t p, std::size_t q) {
      const Eigen::Matrix2d w = g[p] * rotation(noise > 0 ? jitter(rng) : 0.0) * g[q].transpose();
      const Eigen::Matrix2f a = (-w).cast<float>();
      rows[p].emplace_back(static_cast<index_t>(q), a.cast<double>());
      rows[q].emplace_back(static_cast<index_t>(p), a.transpose().cast<double>());
    };
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
          const std::size_t p = id(x, y, z);
          if (x + 1 < nx) link(p, id(x + 1, y, z));
          if (y + 1 < ny) link(p, id(x, y + 1, z));
          if (z + 1 < nz) link(p, id(x, y, z + 1));
          if (x + 1 < nx && y + 1 < ny) link(p, id(x + 1, y + 1, z));
          if (y + 1 < ny && z + 1 < nz) link(p, id(x, y + 1, z + 1));
        }
    fixed.assign(n, 0);
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) fixed[id(0, y, z)] = 1;
    std::uniform_real_distribution<double> unit(-1, 1);
    b.assign(2 * n, 0.0);
    row_ptr.assign(n + 1, 0);
    diag.assign(n, 0.0);
    for (std::size_t p = 0; p < n; ++p) {
      std::sort(rows[p].begin(), rows[p].end(), [](const auto& u, const auto& v) { return u.first < v.first; });
      diag[p] = static_cast<double>(rows[p].size());
      for (const auto& [q, a] : rows[p]) {
        col.push_back(q);
        const bool zero = !fixed[p] && fixed[q];  // eliminated into the right-hand side
        off.push_back(zero ? Block2f{0, 0, 0, 0}
                           : Block2f{float(a(0, 0)), float(a(0, 1)), float(a(1, 0)), float(a(1, 1))});
        if (zero) b[2 * p] -= a(0, 0), b[2 * p + 1] -= a(1, 0);  // the fixed value is (1, 0)
      }
      row_ptr[p + 1] = col.size();
      if (fixed[p]) {
        b[2 * p] = 1, b[2 * p + 1] = 0;
      } else {
        b[2 * p] += unit(rng), b[2 * p + 1] += unit(rng);
      }
    }
  }

  Eigen::SparseMatrix<double> eigen() const {
    std::vector<Eigen::Triplet<double>> t;
    for (std::size_t p = 0; p < n; ++p) {
      const auto i = static_cast<int>(2 * p);
      if (fixed[p]) {
        t.emplace_back(i, i, 1.0), t.emplace_back(i + 1, i + 1, 1.0);
        continue;
      }
      t.emplace_back(i, i, diag[p]), t.emplace_back(i + 1, i + 1, diag[p]);
      for (std::size_t k = row_ptr[p]; k != row_ptr[p + 1]; ++k) {
        const auto j = static_cast<int>(2 * col[k]);
        const Block2f& a = off[k];
        t.emplace_back(i, j, a.a00), t.emplace_back(i, j + 1, a.a01);
        t.emplace_back(i + 1, j, a.a10), t.emplace_back(i + 1, j + 1, a.a11);
      }
    }
    Eigen::SparseMatrix<double> m(static_cast<int>(2 * n), static_cast<int>(2 * n));
    m.setFromTriplets(t.begin(), t.end());
    return m;
  }
};

class ProblemOperator final : public LinearOperator {
 public:
  explicit ProblemOperator(const Problem& p) : p_(p) {}
  std::size_t size() const override { return 2 * p_.n; }
  void apply(std::span<const double> x, std::span<double> y) const override {
    for (std::size_t p = 0; p < p_.n; ++p) {
      if (p_.fixed[p]) {
        y[2 * p] = x[2 * p], y[2 * p + 1] = x[2 * p + 1];
        continue;
      }
      double y0 = p_.diag[p] * x[2 * p], y1 = p_.diag[p] * x[2 * p + 1];
      for (std::size_t k = p_.row_ptr[p]; k != p_.row_ptr[p + 1]; ++k) {
        const Block2f& a = p_.off[k];
        y0 += a.a00 * x[2 * p_.col[k]] + a.a01 * x[2 * p_.col[k] + 1];
        y1 += a.a10 * x[2 * p_.col[k]] + a.a11 * x[2 * p_.col[k] + 1];
      }
      y[2 * p] = y0, y[2 * p + 1] = y1;
    }
  }

 private:
  const Problem& p_;
};

std::vector<double> inverse_diagonal(const Problem& p) {
  std::vector<double> inv(2 * p.n);
  for (std::size_t i = 0; i < p.n; ++i) inv[2 * i] = inv[2 * i + 1] = p.fixed[i] ? 1.0 : 1.0 / p.diag[i];
  return inv;
}

double max_abs_diff(const std::vector<double>& x, const Eigen::VectorXd& ref) {
  double m = 0;
  for (std::size_t i = 0; i < x.size(); ++i) m = std::max(m, std::abs(x[i] - ref[static_cast<Eigen::Index>(i)]));
  return m;
}

TEST(ConnectionAmg, SolvesAsEigenInAFractionOfJacobisIterations) {
  const Problem pb(24, 20, 18, 0.05, 1);
  const ConnectionAmg amg(pb.view());
  const auto rows = amg.level_rows();
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows.front(), pb.n);
  EXPECT_LE(rows.back(), ConnectionAmgParams{}.coarsest_rows);
  for (std::size_t l = 1; l < rows.size(); ++l) EXPECT_LT(5 * rows[l], 4 * rows[l - 1]);

  const ProblemOperator op(pb);
  std::vector<double> x(2 * pb.n, 0.0), xj(2 * pb.n, 0.0);
  const PcgResult r = solve_pcg(op, amg, pb.b, x, {1e-11, 1000});
  const PcgResult rj = solve_pcg(op, inverse_diagonal(pb), pb.b, xj, {1e-11, 5000});
  ASSERT_TRUE(r.converged);
  ASSERT_TRUE(rj.converged);
  // (~2.9x here: 8640 rows; on PGP's 682 k rows of the 1 M-tet engine block 66 vs 372.)
  EXPECT_LT(2 * r.iterations, rj.iterations) << r.iterations << " vs Jacobi " << rj.iterations;

  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(pb.eigen());
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::VectorXd ref = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(pb.b.data(), static_cast<Eigen::Index>(pb.b.size())));
  EXPECT_LT(max_abs_diff(x, ref), 1e-8 * ref.cwiseAbs().maxCoeff());
}

TEST(ConnectionAmg, IsSymmetricPositiveDefinite) {
  // Frustrated: every edge's rotation is random, so nothing is smooth; the cycle must still be
  // a symmetric positive definite operator for CG. M^-1 column by column, on a small problem
  // with four levels.
  const Problem pb(8, 7, 6, 3.0, 2);
  const ConnectionAmg amg(pb.view(), {.coarsest_rows = 10, .sweeps = 2});
  ASSERT_GE(amg.level_rows().size(), 3u);
  const auto m = static_cast<Eigen::Index>(2 * pb.n);
  Eigen::MatrixXd minv(m, m);
  std::vector<double> e(static_cast<std::size_t>(m), 0.0), z(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j) {
    e[static_cast<std::size_t>(j)] = 1;
    amg.apply(e, z);
    e[static_cast<std::size_t>(j)] = 0;
    minv.col(j) = Eigen::Map<const Eigen::VectorXd>(z.data(), m);
  }
  EXPECT_LT((minv - minv.transpose()).norm(), 1e-13 * minv.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (minv + minv.transpose()));
  EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6 * eig.eigenvalues().maxCoeff());
  // And CG converges on it to Eigen's solution.
  std::vector<double> x(2 * pb.n, 0.0);
  const PcgResult r = solve_pcg(ProblemOperator(pb), amg, pb.b, x, {1e-11, 2000});
  ASSERT_TRUE(r.converged);
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(pb.eigen());
  const Eigen::VectorXd ref = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(pb.b.data(), m));
  EXPECT_LT(max_abs_diff(x, ref), 1e-8 * ref.cwiseAbs().maxCoeff());
}

TEST(ConnectionAmg, UncoupledRowsStayOutOfTheHierarchy) {
  // 3000 extra free rows with no couplings (in PGP: an unknown whose neighbours are all locked):
  // solved by their diagonal, never aggregated, so the hierarchy and the iterations are those of
  // the coupled part.
  const Problem base(24, 20, 18, 0.05, 1);
  Problem pb = base;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int k = 0; k < 3000; ++k) {
    pb.row_ptr.push_back(pb.col.size());
    pb.diag.push_back(2.5);
    pb.fixed.push_back(0);
    pb.b.push_back(unit(rng)), pb.b.push_back(unit(rng));
  }
  pb.n += 3000;
  const ConnectionAmg amg(pb.view()), plain(base.view());
  EXPECT_EQ(amg.level_rows().size(), plain.level_rows().size());
  EXPECT_EQ(amg.level_rows().back(), plain.level_rows().back());
  std::vector<double> x(2 * pb.n, 0.0), x0(2 * base.n, 0.0);
  const PcgResult r = solve_pcg(ProblemOperator(pb), amg, pb.b, x, {1e-11, 1000});
  const PcgResult r0 = solve_pcg(ProblemOperator(base), plain, base.b, x0, {1e-11, 1000});
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, r0.iterations + 2);
  for (std::size_t p = base.n; p < pb.n; ++p) EXPECT_NEAR(x[2 * p], pb.b[2 * p] / 2.5, 1e-9);
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(pb.eigen());
  const Eigen::VectorXd ref = ldlt.solve(Eigen::Map<const Eigen::VectorXd>(pb.b.data(), static_cast<Eigen::Index>(pb.b.size())));
  EXPECT_LT(max_abs_diff(x, ref), 1e-8 * ref.cwiseAbs().maxCoeff());
}

TEST(ConnectionAmg, BitwiseIdenticalAtOneAndTwoThreads) {
  const Problem pb(22, 18, 16, 0.2, 3);
  std::vector<double> x1(2 * pb.n, 0.0), x2(2 * pb.n, 0.0);
  PcgResult r1, r2;
  std::vector<std::size_t> b1, b2;
  for (int threads : {1, 2}) {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const ConnectionAmg amg(pb.view());
    (threads == 1 ? b1 : b2) = amg.level_blocks();
    (threads == 1 ? r1 : r2) = solve_pcg(ProblemOperator(pb), amg, pb.b, threads == 1 ? x1 : x2, {1e-10, 1000});
  }
  EXPECT_EQ(b1, b2);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ(x1, x2);
}

TEST(ConnectionAmg, ASystemAtMostTheCoarsestSizeIsSolvedExactly) {
  const Problem pb(6, 5, 4, 0.3, 4);  // 120 block rows: one dense level
  const ConnectionAmg amg(pb.view());
  EXPECT_EQ(amg.level_rows(), std::vector<std::size_t>{pb.n});
  std::vector<double> x(2 * pb.n, 0.0);
  const PcgResult r = solve_pcg(ProblemOperator(pb), amg, pb.b, x, {1e-12, 10});
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 1);
}

TEST(ConnectionAmg, FixedRowsAreTheIdentityAndEmptyIsFine) {
  Problem pb(10, 10, 10, 0.1, 6);
  for (auto& f : pb.fixed) f = 1;  // all fixed: the couplings are ignored
  const ConnectionAmg amg(pb.view());
  std::vector<double> z(2 * pb.n);
  amg.apply(pb.b, z);
  EXPECT_EQ(z, pb.b);

  const ConnectionMatrixView empty{std::span<const std::size_t>(pb.row_ptr.data(), 1), {}, {}, {}, {}};
  const ConnectionAmg none(empty);
  EXPECT_EQ(none.size(), 0u);
  std::vector<double> nothing;
  none.apply(nothing, nothing);
}

// M = -I: CG must stop at once and say it did not converge (PGP then finishes with Jacobi).
class NegativeIdentity final : public GlobalPreconditioner {
 public:
  void apply(std::span<const double> r, std::span<double> z) const override {
    for (std::size_t i = 0; i < r.size(); ++i) z[i] = -r[i];
  }
};

// SPD for the first `good` applications, then -I: a breakdown in the middle of the solve.
class TurnsIndefinite final : public GlobalPreconditioner {
 public:
  explicit TurnsIndefinite(int good) : left_(good) {}
  void apply(std::span<const double> r, std::span<double> z) const override {
    const double s = left_-- > 0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < r.size(); ++i) z[i] = s * r[i];
  }

 private:
  mutable int left_;
};

TEST(ConnectionAmg, AnIndefinitePreconditionerStopsTheSolve) {
  {
    const Problem pb(8, 8, 8, 0.1, 7);
    std::vector<double> x(2 * pb.n, 0.0);
    const PcgResult r = solve_pcg(ProblemOperator(pb), TurnsIndefinite(4), pb.b, x, {1e-10, 100});
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 4);  // good before the loop and in 3 iterations; -I in the 4th
    for (double v : x) EXPECT_TRUE(std::isfinite(v));
  }
  const Problem pb(8, 8, 8, 0.1, 7);
  std::vector<double> x(2 * pb.n, 0.0);
  const PcgResult r = solve_pcg(ProblemOperator(pb), NegativeIdentity(), pb.b, x, {1e-10, 100});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  for (double v : x) EXPECT_EQ(v, 0);
}

}  // namespace
}  // namespace hexflow::kernels
