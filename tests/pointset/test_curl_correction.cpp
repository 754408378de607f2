// Curl correction: zero on closed fields, the minimum-norm solution of A(g + c) = 0 against
// Eigen's complete orthogonal decomposition (both solvers), CGMN against CGLS, and the gamma clamp.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <set>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/kernels/pointset/param_singularities.h"
#include "pointset_fixture.h"

namespace hexflow::test {
namespace {

struct CurlCase {
  Field f;
  kernels::EdgeTransport t;
  std::vector<std::uint8_t> ff;
};

// A box grid whose g is perturbed by a smooth deterministic non-gradient field. Twisted: the
// frames turn about z along the grid and are relabelled by a cube rotation per vertex, so that
// the closure rows carry non-identity R_ij.
CurlCase noisy_grid(bool twisted = false, int nx = 3, int ny = 2, int nz = 2) {
  CurlCase s{Field(datasets::make_structured_grid(nx, ny, nz, 1.0), Eigen::Matrix3d::Identity(), 1.0), {}, {}};
  if (twisted)
    for (std::size_t v = 0; v < s.f.rotation.size(); ++v) {
      const Vec3& x = s.f.mesh.points[v];
      s.f.rotation[v] = rotation_about(Vec3(0, 0, 1), 0.2 * x.z() + 0.05 * x.x()) *
                        kernels::CubeRotation::from_index(static_cast<int>(v % 24)).matrix();
      s.f.size[v] = 0.8 + 0.1 * x.y();
    }
  s.t = kernels::compute_edge_transport(s.f.mesh.points, s.f.edges, s.f.frames());
  for (EdgeId e = 0; e < s.f.edges.num_edges(); ++e) {
    const double k = static_cast<double>(e);
    s.t.gradient[e] += 0.05 * Vec3(std::sin(1.3 * k), std::cos(0.7 * k), std::sin(2.1 * k + 1));
  }
  s.ff = kernels::ff_singular_triangles(s.f.tris, s.t.rotation);
  return s;
}

// Dense A of algorithms.md §4.1 (closure rows, then one boundary row per boundary triangle edge).
Eigen::MatrixXd dense_constraints(const CurlCase& s) {
  std::vector<Eigen::VectorXd> rows;
  const auto ne = static_cast<Eigen::Index>(3 * s.f.edges.edges.size());
  for (std::size_t k = 0; k < s.f.tris.verts.size(); ++k) {
    if (s.ff[k]) continue;
    const auto& e = s.f.tris.edges[k];
    const Eigen::Matrix3d r = s.t.rotation[e[0]].matrix();
    for (int d = 0; d < 3; ++d) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(ne);
      row[3 * e[0] + d] += 1;
      for (int c = 0; c < 3; ++c) row[3 * e[1] + c] += r(d, c);
      row[3 * e[2] + d] -= 1;
      rows.push_back(row);
    }
  }
  // Boundary rows: (g + c)[d] = 0 for the axis d of the edge's frame along an adjacent face
  // normal, once per (edge, axis).
  const auto& p = s.f.mesh.points;
  std::set<std::pair<EdgeId, int>> axes;
  for (std::size_t k = 0; k < s.f.tris.verts.size(); ++k) {
    if (!s.f.tris.border[k]) continue;
    const auto& v = s.f.tris.verts[k];
    const Vec3 n = (p[v[1]] - p[v[0]]).cross(p[v[2]] - p[v[0]]).normalized();
    for (EdgeId e : s.f.tris.edges[k]) {
      const auto [i, j] = s.f.edges.edges[e];
      const Vec3 w = s.f.rotation[i].transpose() * n / s.f.size[i] +
                     s.t.rotation[e].matrix() * s.f.rotation[j].transpose() * n / s.f.size[j];
      for (int d = 0; d < 3; ++d)
        if (std::abs(w[d]) > std::cos(std::numbers::pi / 8) * w.norm()) axes.insert({e, d});
    }
  }
  for (const auto& [e, d] : axes) {
    Eigen::VectorXd row = Eigen::VectorXd::Zero(ne);
    row[3 * e + d] = 1;
    rows.push_back(row);
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), ne);
  for (std::size_t k = 0; k < rows.size(); ++k) a.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return a;
}

Eigen::VectorXd stacked(const std::vector<Vec3>& v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(3 * v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) x.segment<3>(static_cast<Eigen::Index>(3 * k)) = v[k];
  return x;
}

TEST(CurlCorrection, ClosedFieldNeedsNoCorrection) {
  Field f(datasets::make_structured_grid(3, 3, 2, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  const ChainResult r = run_chain(f);
  EXPECT_NEAR(r.curl.curl_before, 0, 1e-12);
  for (const Vec3& c : r.curl.correction) EXPECT_EQ(c.norm(), 0);
  EXPECT_EQ(r.curl.clamped_edges, 0u);
}

// The tests that hold for either solver.
class CurlSolvers : public ::testing::TestWithParam<kernels::CurlSolver> {};
INSTANTIATE_TEST_SUITE_P(CurlCorrection, CurlSolvers,
                         ::testing::Values(kernels::CurlSolver::Cgmn, kernels::CurlSolver::Cgls),
                         [](const auto& solver) { return solver.param == kernels::CurlSolver::Cgmn ? "cgmn" : "cgls"; });

TEST_P(CurlSolvers, IsTheMinimumNormSolutionOfTheConstraints) {
  for (bool twisted : {false, true}) {
    const CurlCase s = noisy_grid(twisted);
    kernels::CurlCorrectionParams p;
    p.gamma = 1e9;  // no clamp
    p.tolerance = 1e-12;
    p.solver = GetParam();
    const auto r = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
    ASSERT_TRUE(r.converged);
    EXPECT_EQ(r.solver, GetParam());
    EXPECT_GT(r.curl_before, 0.01);
    EXPECT_LT(r.residual_solved, 1e-9);
    EXPECT_EQ(r.clamped_edges, 0u);
    const Eigen::MatrixXd a = dense_constraints(s);
    EXPECT_EQ(static_cast<std::size_t>(a.rows()), r.closure_rows + r.boundary_rows);
    const Eigen::VectorXd g = stacked(s.t.gradient);
    const Eigen::VectorXd ref = -a.completeOrthogonalDecomposition().solve(a * g);  // minimum norm
    const Eigen::VectorXd c = stacked(r.correction);
    EXPECT_LT((c - ref).norm(), 1e-8 * ref.norm()) << twisted;
    EXPECT_LT((a * (g + c)).norm(), 1e-8 * (a * g).norm()) << twisted;
  }
}

TEST_P(CurlSolvers, StopsAtTheRequestedResidual) {
  // --curl-tolerance: a looser solve stops earlier, and its residual (recomputed from the
  // solution, rows of unit norm) is within the tolerance asked for.
  const CurlCase s = noisy_grid();
  kernels::CurlCorrectionParams p;
  p.gamma = 1e9;
  p.solver = GetParam();
  int previous = 0;
  for (double tol : {1e-1, 1e-3, 1e-6}) {
    p.tolerance = tol;
    const auto r = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
    ASSERT_TRUE(r.converged) << tol;
    EXPECT_LE(r.residual_solved, tol * (1 + 1e-6)) << tol;
    EXPECT_GT(r.iterations, previous) << tol;
    previous = r.iterations;
  }
}

TEST(CurlCorrection, GammaClampsEachEdge) {
  const CurlCase s = noisy_grid();
  kernels::CurlCorrectionParams p;
  p.gamma = 0.01;
  const auto r = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  EXPECT_GT(r.clamped_edges, 0u);
  for (EdgeId e = 0; e < s.f.edges.num_edges(); ++e)
    EXPECT_LE(r.correction[e].norm(), 0.01 * s.t.gradient[e].norm() * (1 + 1e-12));
  EXPECT_GT(r.residual_clamped, r.residual_solved);
  p.gamma = 0;  // off
  const auto off = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  for (const Vec3& c : off.correction) EXPECT_EQ(c.norm(), 0);
}

TEST_P(CurlSolvers, SkipsFrameSingularTriangles) {
  CurlCase s = noisy_grid();
  for (std::size_t k = 0; k < s.ff.size(); k += 3) s.ff[k] = 1;  // pretend a third are singular
  kernels::CurlCorrectionParams p;
  p.gamma = 1e9;
  p.tolerance = 1e-12;
  p.solver = GetParam();
  const auto r = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  std::size_t regular = 0;
  for (auto x : s.ff) regular += x ? 0 : 1;
  EXPECT_EQ(r.closure_rows, 3 * regular);
  const Eigen::MatrixXd a = dense_constraints(s);
  const Eigen::VectorXd g = stacked(s.t.gradient);
  const Eigen::VectorXd ref = -a.completeOrthogonalDecomposition().solve(a * g);
  EXPECT_LT((stacked(r.correction) - ref).norm(), 1e-8 * ref.norm());
}

TEST(CurlCorrection, CgmnAgreesWithCglsInFewerIterationsAndIdenticalBitsAtAnyThreadCount) {
  // Big enough for many sweep blocks in several colours.
  const CurlCase s = noisy_grid(true, 12, 10, 9);
  kernels::CurlCorrectionParams p;
  p.gamma = 1e9;
  p.tolerance = 1e-9;
  auto solve = [&](kernels::CurlSolver solver, int threads) {
    const oneapi::tbb::global_control limit(oneapi::tbb::global_control::max_allowed_parallelism, threads);
    p.solver = solver;
    return kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  };
  const auto mn = solve(kernels::CurlSolver::Cgmn, 2), ls = solve(kernels::CurlSolver::Cgls, 2);
  ASSERT_TRUE(mn.converged);
  ASSERT_TRUE(ls.converged);
  EXPECT_GT(mn.sweep_colours, 1u);
  EXPECT_EQ(ls.sweep_colours, 0u);
  EXPECT_LT(mn.iterations, ls.iterations / 2) << mn.iterations << " vs " << ls.iterations;
  const Eigen::VectorXd cm = stacked(mn.correction), cl = stacked(ls.correction);
  EXPECT_LT((cm - cl).norm(), 1e-6 * cl.norm());
  const auto one = solve(kernels::CurlSolver::Cgmn, 1);
  EXPECT_EQ(one.iterations, mn.iterations);
  for (std::size_t e = 0; e < mn.correction.size(); ++e) ASSERT_EQ(one.correction[e], mn.correction[e]) << e;
  // The same at the default tolerance (float sweeps).
  p.tolerance = kernels::CurlCorrectionParams::kDefaultTolerance;
  const auto f2 = solve(kernels::CurlSolver::Cgmn, 2), f1 = solve(kernels::CurlSolver::Cgmn, 1);
  ASSERT_TRUE(f2.converged);
  EXPECT_EQ(f1.iterations, f2.iterations);
  for (std::size_t e = 0; e < f2.correction.size(); ++e) ASSERT_EQ(f1.correction[e], f2.correction[e]) << e;
  EXPECT_LT((stacked(f2.correction) - cl).norm(), 1e-3 * cl.norm());
}

TEST(CurlCorrection, CglsTakesOverWhenTheSweepNeedsTooManyColours) {
  const CurlCase s = noisy_grid(true, 12, 10, 9);
  kernels::CurlCorrectionParams p;
  p.max_sweep_colours = 1;  // the blocks of this grid need more
  const auto fallback = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  EXPECT_EQ(fallback.solver, kernels::CurlSolver::Cgls);
  EXPECT_EQ(fallback.sweep_colours, 0u);
  ASSERT_TRUE(fallback.converged);
  p.max_sweep_colours = 64;
  p.solver = kernels::CurlSolver::Cgls;
  const auto asked = kernels::compute_curl_correction(s.f.mesh.points, s.f.edges, s.f.tris, s.f.frames(), s.t, s.ff, p);
  EXPECT_EQ(fallback.iterations, asked.iterations);
  for (std::size_t e = 0; e < asked.correction.size(); ++e) ASSERT_EQ(fallback.correction[e], asked.correction[e]) << e;
}

}  // namespace
}  // namespace hexflow::test
