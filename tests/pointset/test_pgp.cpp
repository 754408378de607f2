// PGP: exact integer parameters on structured grids, invariance under the cube symmetry of the
// frames, and the solution against a dense Eigen least-squares reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/errors.h"
#include "hexflow/kernels/pointset/param_singularities.h"
#include "pointset_fixture.h"

namespace hexflow::test {
namespace {

using kernels::CubeRotation;

double wrap(double x) { return x - std::round(x); }  // distance to the nearest integer, signed

TEST(EdgeTransport, GradientIsTheFrameCoordinateOfTheEdge) {
  const Eigen::Matrix3d q = rotation_about(Vec3(1, 2, 3), 0.4);
  Field f(datasets::make_structured_grid(2, 2, 2, 1.0), q, 0.5);
  // Vertex 0 turned by a cube rotation: R_0j picks it up, g stays B^-1 (x_j - x_i).
  const CubeRotation c = CubeRotation::from_index(7);
  f.rotation[0] = q * c.matrix();
  const auto t = kernels::compute_edge_transport(f.mesh.points, f.edges, f.frames());
  for (EdgeId e = 0; e < f.edges.num_edges(); ++e) {
    const auto [i, j] = f.edges.edges[e];
    const Eigen::Matrix3d expect_r = f.rotation[i].transpose() * f.rotation[j];
    EXPECT_NEAR((t.rotation[e].matrix() - expect_r).norm(), 0, 1e-12);
    const Vec3 g = f.rotation[i].transpose() * (f.mesh.points[j] - f.mesh.points[i]) / 0.5;
    EXPECT_NEAR((t.gradient[e] - g).norm(), 0, 1e-12);
  }
}

TEST(Pgp, GridWithAlignedFramesHasIntegerParameters) {
  Field f(datasets::make_structured_grid(4, 3, 2, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  const ChainResult r = run_chain(f);
  EXPECT_TRUE(r.pgp.converged);
  EXPECT_EQ(r.pgp.component_locks, 0u);
  EXPECT_EQ(r.pgp.unreliable_vertices, 0u);
  for (const Vec3& u : r.pgp.u) EXPECT_NEAR(u.norm(), 0, 1e-7);
  for (EdgeId e = 0; e < f.edges.num_edges(); ++e) {
    const auto [i, j] = f.edges.edges[e];
    const Vec3 d = f.mesh.points[j] - f.mesh.points[i];
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.pgp.translation[e][k], std::lround(d[k]));
  }
  // Every boundary vertex has its face-normal axes locked: 2 x (4x3 + 4x2 + 3x2) face squares
  // -> counted per (vertex, axis); just check some were locked and the singularity census.
  EXPECT_GT(r.pgp.locked_unknowns, 0u);
  for (auto s : r.ff) EXPECT_EQ(s, 0);
  for (auto s : r.pgp_singular) EXPECT_EQ(s, 0);
}

TEST(Pgp, CubeSymmetryOfTheFramesDoesNotChangeTheParameterization) {
  // Q_i = Q C_i with arbitrary cube rotations C_i is the same frame field; the transitions
  // R_ij = C_i^T C_j absorb it and the maps agree up to them.
  const Eigen::Matrix3d q = rotation_about(Vec3(0, 0, 1), 0.0);
  Field f(datasets::make_structured_grid(3, 3, 3, 1.0), q, 1.0);
  for (std::size_t v = 0; v < f.rotation.size(); ++v)
    f.rotation[v] = q * CubeRotation::from_index(static_cast<int>((v * 7 + 3) % 24)).matrix();
  const ChainResult r = run_chain(f);
  EXPECT_TRUE(r.pgp.converged);
  std::size_t non_identity = 0;
  for (const auto& rot : r.transport.rotation) non_identity += rot == CubeRotation::identity() ? 0 : 1;
  EXPECT_GT(non_identity, 0u);
  for (auto s : r.ff) EXPECT_EQ(s, 0);
  for (auto s : r.pgp_singular) EXPECT_EQ(s, 0);
  // Each u_i is an integer point of its own frame: all zero modulo 1.
  for (const Vec3& u : r.pgp.u)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(wrap(u[d]), 0, 1e-7);
  EXPECT_EQ(r.points.points.size(), 4u * 4u * 4u);
}

// Dense reference: the rows of eq. (5) written out, the locked unknowns eliminated, the normal
// equations solved by Eigen's LDLT; u from atan2.
std::vector<Vec3> reference_u(const Field& f, const kernels::EdgeTransport& t, const std::vector<std::uint8_t>& locked,
                              bool single_precision_coefficients) {
  const std::size_t n = 3 * f.mesh.points.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * f.edges.edges.size()), static_cast<Eigen::Index>(2 * n));
  Eigen::Index row = 0;
  for (std::size_t e = 0; e < f.edges.edges.size(); ++e) {
    const auto [i, j] = f.edges.edges[e];
    for (int d = 0; d < 3; ++d) {
      const int r = t.rotation[e].perm()[static_cast<std::size_t>(d)];
      const double s = t.rotation[e].sign()[static_cast<std::size_t>(d)];
      // The kernel stores cos and sin in single precision (pgp.cpp, Coupling): the reference can
      // round them too (the same system), or not (what the rounding costs).
      const double th = 2 * std::numbers::pi * t.gradient[e][d];
      double c = std::cos(th), sn = std::sin(th);
      if (single_precision_coefficients) c = static_cast<float>(c), sn = static_cast<float>(sn);
      const Eigen::Index ai = 2 * (3 * i + d), bi = ai + 1, aj = 2 * (3 * j + r), bj = aj + 1;
      a(row, ai) = c;
      a(row, bi) = -sn;
      a(row, aj) = -1;
      ++row;
      a(row, ai) = sn;
      a(row, bi) = c;
      a(row, bj) = -s;
      ++row;
    }
  }
  std::vector<Eigen::Index> free;
  Eigen::VectorXd zfix = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * n));
  for (std::size_t p = 0; p < n; ++p) {
    if (locked[p]) {
      zfix[static_cast<Eigen::Index>(2 * p)] = 1;
    } else {
      free.push_back(static_cast<Eigen::Index>(2 * p));
      free.push_back(static_cast<Eigen::Index>(2 * p + 1));
    }
  }
  Eigen::MatrixXd af(a.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) af.col(static_cast<Eigen::Index>(k)) = a.col(free[k]);
  const Eigen::VectorXd rhs = -af.transpose() * (a * zfix);
  const Eigen::VectorXd zf = (af.transpose() * af).ldlt().solve(rhs);
  Eigen::VectorXd z = zfix;
  for (std::size_t k = 0; k < free.size(); ++k) z[free[k]] = zf[static_cast<Eigen::Index>(k)];
  std::vector<Vec3> u(f.mesh.points.size());
  for (std::size_t v = 0; v < u.size(); ++v)
    for (int d = 0; d < 3; ++d) {
      const Eigen::Index p = static_cast<Eigen::Index>(3 * v + static_cast<std::size_t>(d));
      u[v][d] = locked[static_cast<std::size_t>(p)] ? 0.0 : std::atan2(z[2 * p + 1], z[2 * p]) / (2 * std::numbers::pi);
    }
  return u;
}

TEST(Pgp, MatchesDenseEigenLeastSquares) {
  // A twisted, non-integer-size field on a small grid: nothing is exactly periodic.
  Field f(datasets::make_structured_grid(3, 2, 2, 1.0), Eigen::Matrix3d::Identity(), 0.7);
  for (std::size_t v = 0; v < f.rotation.size(); ++v) {
    const Vec3& x = f.mesh.points[v];
    f.rotation[v] = rotation_about(Vec3(0, 0, 1), 0.15 * x.z() + 0.05 * x.x()) *
                    CubeRotation::from_index(static_cast<int>(v % 24)).matrix();
    f.size[v] = 0.6 + 0.1 * x.y();
  }
  const auto t = kernels::compute_edge_transport(f.mesh.points, f.edges, f.frames());
  kernels::PgpParams params;
  params.tolerance = 1e-12;
  const kernels::PgpResult r = kernels::compute_pgp(f.mesh.points, f.edges, f.tris, f.frames(), t, params);
  ASSERT_TRUE(r.converged);
  // The same locks as the kernel: an axis within pi/8 of a boundary face normal.
  std::vector<std::uint8_t> locked(3 * f.mesh.points.size(), 0);
  for (std::size_t k = 0; k < f.tris.verts.size(); ++k) {
    if (!f.tris.border[k]) continue;
    const auto& v = f.tris.verts[k];
    const Vec3 nrm = (f.mesh.points[v[1]] - f.mesh.points[v[0]]).cross(f.mesh.points[v[2]] - f.mesh.points[v[0]]).normalized();
    for (VertId i : v)
      for (int d = 0; d < 3; ++d)
        if (std::abs(f.rotation[i].col(d).dot(nrm)) > params.boundary_cos) locked[3 * i + static_cast<std::size_t>(d)] = 1;
  }
  std::size_t nlocked = 0;
  for (auto l : locked) nlocked += l;
  ASSERT_EQ(r.locked_unknowns, nlocked);
  ASSERT_EQ(r.component_locks, 0u);
  const std::vector<Vec3> ref = reference_u(f, t, locked, true);
  for (std::size_t v = 0; v < ref.size(); ++v)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(wrap(r.u[v][d] - ref[v][d]), 0, 1e-8) << "vertex " << v << " axis " << d;
  // Against the double-precision system: the rounding moves u by far less than 1e-5 periods.
  const std::vector<Vec3> exact = reference_u(f, t, locked, false);
  for (std::size_t v = 0; v < exact.size(); ++v)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(wrap(r.u[v][d] - exact[v][d]), 0, 1e-5) << "vertex " << v << " axis " << d;
  // t_ij is the rounding of the edge relation.
  for (EdgeId e = 0; e < f.edges.num_edges(); ++e) {
    const auto [i, j] = f.edges.edges[e];
    const Vec3 rel = r.u[i] + t.gradient[e] - t.rotation[e].apply(r.u[j]);
    for (int d = 0; d < 3; ++d) EXPECT_LE(std::abs(rel[d] - r.translation[e][d]), 0.5);
  }
}

TEST(Pgp, MultigridAndJacobiGiveTheSameParameterization) {
  // Big enough for a three-level hierarchy; a twisted, non-integer field as above.
  Field f(datasets::make_structured_grid(24, 20, 16, 1.0), Eigen::Matrix3d::Identity(), 0.8);
  for (std::size_t v = 0; v < f.rotation.size(); ++v) {
    const Vec3& x = f.mesh.points[v];
    f.rotation[v] = rotation_about(Vec3(0, 0, 1), 0.05 * x.z() + 0.02 * x.x()) *
                    CubeRotation::from_index(static_cast<int>(v % 24)).matrix();
  }
  const auto t = kernels::compute_edge_transport(f.mesh.points, f.edges, f.frames());
  kernels::PgpParams params;
  params.tolerance = 1e-11;
  const kernels::PgpResult mg = kernels::compute_pgp(f.mesh.points, f.edges, f.tris, f.frames(), t, params);
  params.multigrid = false;
  const kernels::PgpResult jac = kernels::compute_pgp(f.mesh.points, f.edges, f.tris, f.frames(), t, params);
  ASSERT_TRUE(mg.converged);
  ASSERT_TRUE(jac.converged);
  EXPECT_GE(mg.multigrid_levels.size(), 3u);
  EXPECT_FALSE(mg.jacobi_fallback);
  EXPECT_TRUE(jac.multigrid_levels.empty());
  EXPECT_LT(mg.iterations, jac.iterations) << mg.iterations << " vs " << jac.iterations;  // 66 vs 372 at 1 M tets
  // Both stop at a relative residual of 1e-11; where the twist makes |z| small (away from the
  // locks) the angle is less determined: 1e-4 periods there, 1e-6 for 99% of the unknowns.
  std::size_t loose = 0;
  for (std::size_t v = 0; v < mg.u.size(); ++v)
    for (int d = 0; d < 3; ++d) {
      const double diff = std::abs(wrap(mg.u[v][d] - jac.u[v][d]));
      EXPECT_LT(diff, 1e-4) << "vertex " << v << " axis " << d;
      loose += diff > 1e-6;
    }
  EXPECT_LT(100 * loose, 3 * mg.u.size());
  EXPECT_EQ(mg.translation, jac.translation);
}

TEST(Pgp, ComponentWithoutBoundaryLocksGetsOne) {
  // Frames turned 45 degrees about z on a box: x and y axes meet no normal within pi/8, so
  // those dimensions must be locked once to make the system definite.
  Field f(datasets::make_structured_grid(2, 2, 2, 1.0), rotation_about(Vec3(0, 0, 1), std::numbers::pi / 4), 1.0);
  const auto t = kernels::compute_edge_transport(f.mesh.points, f.edges, f.frames());
  const kernels::PgpResult r = kernels::compute_pgp(f.mesh.points, f.edges, f.tris, f.frames(), t, {});
  EXPECT_EQ(r.component_locks, 2u);  // the x and the y axis graphs
  EXPECT_TRUE(r.converged);
  for (const Vec3& u : r.u) EXPECT_TRUE(u.allFinite());
}

TEST(Pgp, PgpSingularTriangleFollowsDefinitionThree) {
  Field f(datasets::make_structured_grid(1, 1, 1, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  const auto t = kernels::compute_edge_transport(f.mesh.points, f.edges, f.frames());
  std::vector<kernels::IVec3> tr(f.edges.edges.size());
  for (EdgeId e = 0; e < f.edges.num_edges(); ++e) {
    const Vec3 d = f.mesh.points[f.edges.edges[e][1]] - f.mesh.points[f.edges.edges[e][0]];
    tr[e] = {static_cast<int>(std::lround(d.x())), static_cast<int>(std::lround(d.y())), static_cast<int>(std::lround(d.z()))};
  }
  const auto ff = kernels::ff_singular_triangles(f.tris, t.rotation);
  auto sing = kernels::pgp_singular_triangles(f.tris, t.rotation, tr, ff);
  for (auto s : sing) EXPECT_EQ(s, 0);
  tr[0][1] += 1;  // break one edge: exactly its triangles become singular
  sing = kernels::pgp_singular_triangles(f.tris, t.rotation, tr, ff);
  for (std::size_t k = 0; k < sing.size(); ++k) {
    const auto& e = f.tris.edges[k];
    const bool touches = e[0] == 0 || e[1] == 0 || e[2] == 0;
    EXPECT_EQ(sing[k], touches ? 1 : 0) << "triangle " << k;
  }
}

TEST(Pgp, RejectsNonFiniteFrames) {
  Field f(datasets::make_structured_grid(1, 1, 1, 1.0), Eigen::Matrix3d::Identity(), 1.0);
  f.size[3] = std::nan("");
  EXPECT_THROW(kernels::check_frames(f.frames(), f.mesh.points), GeometryError);
  f.size[3] = 0;
  try {
    kernels::check_frames(f.frames(), f.mesh.points);
    ADD_FAILURE() << "a zero size passed";
  } catch (const GeometryError& e) {  // named by id and position (the pipeline renumbers)
    const Vec3& p = f.mesh.points[3];
    char at[96];
    std::snprintf(at, sizeof at, "vertex 3 at (%g, %g, %g)", p.x(), p.y(), p.z());
    EXPECT_NE(std::string(e.what()).find(at), std::string::npos) << e.what();
  }
  f.size[3] = 1;
  EXPECT_NO_THROW(kernels::check_frames(f.frames(), f.mesh.points));
  EXPECT_THROW(kernels::check_frames(f.frames(), std::span<const Vec3>(f.mesh.points).first(3)), GeometryError);
}

}  // namespace
}  // namespace hexflow::test
