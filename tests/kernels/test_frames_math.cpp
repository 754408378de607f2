#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "hexflow/kernels/frames/cube_rotations.h"
#include "hexflow/kernels/frames/sh_l4.h"

namespace hexflow::kernels {
namespace {

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

TEST(CubeRotations, TheGroupIsComplete) {
  std::set<std::vector<double>> seen;
  for (int i = 0; i < 24; ++i) {
    const Mat3 m = CubeRotation::from_index(i).matrix();
    EXPECT_NEAR(m.determinant(), 1.0, 0);
    EXPECT_TRUE((m * m.transpose()).isIdentity(0));
    seen.insert(std::vector<double>(m.data(), m.data() + 9));
  }
  EXPECT_EQ(seen.size(), 24u);
  EXPECT_TRUE(CubeRotation::identity().matrix().isIdentity(0));
}

TEST(CubeRotations, ProductAndInverseTablesMatchMatrices) {
  for (int a = 0; a < 24; ++a) {
    const CubeRotation ra = CubeRotation::from_index(a);
    EXPECT_EQ(ra.inverse().matrix(), ra.matrix().transpose());
    EXPECT_EQ(ra * ra.inverse(), CubeRotation::identity());
    for (int b = 0; b < 24; ++b) {
      const CubeRotation rb = CubeRotation::from_index(b);
      EXPECT_EQ((ra * rb).matrix(), ra.matrix() * rb.matrix());
    }
    const Eigen::Vector3i v(1, -2, 3);
    EXPECT_EQ(ra.apply(v), (ra.matrix() * v.cast<double>()).cast<int>());
  }
}

TEST(CubeRotations, ClosestIsTheBruteForceArgmin) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 2000; ++trial) {
    Mat3 m = random_rotation(rng);
    if (trial % 3 == 0) m += 0.3 * Mat3::Random();  // not a rotation: still well defined
    double best = 1e300;
    for (int i = 0; i < 24; ++i) best = std::min(best, (CubeRotation::from_index(i).matrix() - m).norm());
    EXPECT_NEAR((closest_cube_rotation(m).matrix() - m).norm(), best, 1e-12);
  }
  for (int i = 0; i < 24; ++i) {
    const Mat3 r = CubeRotation::from_index(i).matrix();
    EXPECT_EQ(closest_cube_rotation(r).id, i);
    EXPECT_EQ(closest_cube_rotation(r + 1e-3 * Mat3::Ones()).id, i);
  }
}

TEST(ShL4, ReferenceIsTheFrameOfTheIdentityAndHasUnitNorm) {
  EXPECT_NEAR((sh4_of_frame(Mat3::Identity()) - sh4_reference()).norm(), 0, 1e-13);
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(sh4_of_frame(random_rotation(rng)).norm(), 1.0, 1e-12);
}

TEST(ShL4, InvariantUnderTheCubeGroup) {
  std::mt19937 rng(3);
  const Mat3 q = random_rotation(rng);
  for (int i = 0; i < 24; ++i)
    EXPECT_NEAR((sh4_of_frame(q * CubeRotation::from_index(i).matrix()) - sh4_of_frame(q)).norm(), 0, 1e-12);
}

TEST(ShL4, RotationActionIsAHomomorphismAndMatchesFrames) {
  std::mt19937 rng(4);
  const Mat3 a = random_rotation(rng), b = random_rotation(rng);
  EXPECT_NEAR((sh4_rotate(a, sh4_reference()) - sh4_of_frame(a)).norm(), 0, 1e-12);
  EXPECT_NEAR((sh4_rotate(a * b, sh4_reference()) - sh4_rotate(a, sh4_rotate(b, sh4_reference()))).norm(), 0, 1e-12);
  // Closed form about z (algorithms.md §1.1).
  const double th = 0.37;
  SH9 z = SH9::Zero();
  z[4] = std::sqrt(7.0 / 12);
  z[0] = std::sqrt(5.0 / 12) * std::sin(4 * th);
  z[8] = std::sqrt(5.0 / 12) * std::cos(4 * th);
  EXPECT_NEAR((sh4_of_frame(rotation_z(th)) - z).norm(), 0, 1e-12);
}

TEST(ShL4, TangentsAreTheDerivativesOfTheRotationAction) {
  std::mt19937 rng(5);
  const Mat3 r = random_rotation(rng);
  const SH9 q = sh4_of_frame(r);
  const auto l = sh4_tangents(q);
  const double eps = 1e-6;
  for (int a = 0; a < 3; ++a) {
    Vec3 w = Vec3::Zero();
    w[a] = eps;
    const SH9 fd = (sh4_of_frame(rotation_exp(w) * r) - sh4_of_frame(rotation_exp(-w) * r)) / (2 * eps);
    EXPECT_NEAR((fd - l.col(a)).norm(), 0, 1e-8) << "axis " << a;
  }
  // Orthogonal with squared norm 20/3 at any valid frame.
  const Eigen::Matrix3d g = l.transpose() * l;
  EXPECT_NEAR((g - 20.0 / 3 * Eigen::Matrix3d::Identity()).norm(), 0, 1e-10);
}

TEST(ShL4, SmoothnessEnergyIdentity) {
  std::mt19937 rng(6);
  for (int i = 0; i < 20; ++i) {
    const Mat3 si = random_rotation(rng), sj = random_rotation(rng);
    const Mat3 p = sj.transpose() * si;
    double s = 0;
    for (int c = 0; c < 3; ++c)
      s += std::pow(p(0, c) * p(1, c), 2) + std::pow(p(0, c) * p(2, c), 2) + std::pow(p(1, c) * p(2, c), 2);
    EXPECT_NEAR((sh4_of_frame(si) - sh4_of_frame(sj)).squaredNorm(), 10.0 / 3 * s, 1e-12);
  }
}

// The frame's axes up to the cube symmetries: compare by the closest cube rotation.
double frame_distance(const Mat3& a, const Mat3& b) {
  const Mat3 m = a.transpose() * b;
  return (m - closest_cube_rotation(m).matrix()).norm();
}

TEST(ShL4, ProjectionRecoversNoisyFrames) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, 0.05);
  int worst_iterations = 0;
  for (int i = 0; i < 200; ++i) {
    const Mat3 r = random_rotation(rng);
    SH9 t = sh4_of_frame(r);
    const Mat3 exact = sh4_project(t);
    EXPECT_LT(frame_distance(exact, r), 1e-6);
    for (int k = 0; k < 9; ++k) t[k] += noise(rng);
    ProjectionStats st;
    const Mat3 p = sh4_project(t, nullptr, &st);
    EXPECT_NEAR(p.determinant(), 1.0, 1e-12);
    EXPECT_LT(frame_distance(p, r), 0.25);
    worst_iterations = std::max(worst_iterations, st.iterations);
  }
  EXPECT_LT(worst_iterations, 200);
}

TEST(ShL4, NormalConstrainedProjectionKeepsTheNormalExactly) {
  std::mt19937 rng(8);
  for (int i = 0; i < 50; ++i) {
    const Mat3 r = random_rotation(rng);
    const Vec3 n = r.col(2);
    const Mat3 p = sh4_project_with_normal(sh4_of_frame(r), n);
    EXPECT_NEAR((p.col(2) - n).norm(), 0, 1e-12);
    EXPECT_LT(frame_distance(p, r), 1e-8);
  }
}

}  // namespace
}  // namespace hexflow::kernels
