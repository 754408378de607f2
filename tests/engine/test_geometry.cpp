#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/geometry.h"
#include "hexflow/engine/mesh_edges.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {
namespace {

TEST(Geometry, TetVolumeAndOrientationOfTheUnitTet) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
  EXPECT_DOUBLE_EQ(tet_volume(a, b, c, d), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(tet_volume(a, c, b, d), -1.0 / 6.0);
  EXPECT_EQ(orient3d(a, b, c, d), 1);
  EXPECT_EQ(orient3d(a, c, b, d), -1);
}

TEST(Geometry, Orient3dIsZeroOnExactlyCoplanarPointsFarFromTheOrigin) {
  const Vec3 o(1e6, -3e6, 2e6);
  const Vec3 a = o, b = o + Vec3(1, 0, 0), c = o + Vec3(0, 1, 0), d = o + Vec3(0.25, 0.75, 0);
  EXPECT_EQ(orient3d(a, b, c, d), 0);
  EXPECT_EQ(orient3d(a, b, c, d + Vec3(0, 0, 1e-3)), 1);
}

TEST(Geometry, Orient3dIsExactBeyondTheFilter) {
  // d sits on the plane z = x + y up to the rounding of 0.1 + 0.2, which is above the exact sum.
  const Vec3 a(0, 0, 0), b(1, 0, 1), c(0, 1, 1), d(0.1, 0.2, 0.1 + 0.2);
  EXPECT_EQ(orient3d(a, b, c, d), 1);
  EXPECT_EQ(orient3d(a, b, c, Vec3(0.5, 0.25, 0.75)), 0);  // exactly on it
  EXPECT_EQ(orient3d(b, a, c, d), -1);
  // Random inputs: the filtered predicate always equals the exact one.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng)), r(u(rng), u(rng), u(rng));
    const Vec3 s = i % 2 ? Vec3(u(rng), u(rng), u(rng)) : Vec3(p + 0.5 * (q - p) + 0.25 * (r - p));
    EXPECT_EQ(orient3d(p, q, r, s), orient3d_exact(p, q, r, s));
  }
}

// Coordinates k 2^-20 with |k| < 2^39: every difference is exact in double and the determinant
// of the differences, in units of 2^-60, fits an __int128: the exact sign to compare with.
__extension__ typedef __int128 Int128;  // GCC's, exact here
int reference_orientation(const std::array<std::array<std::int64_t, 3>, 4>& k) {
  Int128 u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i) u[i] = k[1][i] - k[0][i], v[i] = k[2][i] - k[0][i], w[i] = k[3][i] - k[0][i];
  const Int128 det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                       u[2] * (v[0] * w[1] - v[1] * w[0]);
  return det > 0 ? 1 : det < 0 ? -1 : 0;
}

TEST(Geometry, Orient3dEqualsAnIntegerReferenceOnNearlyCoplanarPoints) {
  std::mt19937_64 rng(11);
  const std::int64_t range = std::int64_t{1} << 39;
  std::uniform_int_distribution<std::int64_t> big(-range + 2, range - 2), small(-1000, 1000);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    std::array<std::array<std::int64_t, 3>, 4> k{};
    for (int j = 0; j < 3; ++j)
      for (int d = 0; d < 3; ++d) k[j][d] = i % 3 == 0 ? big(rng) / 4 : (i % 3 == 1 ? k[0][d] + small(rng) : big(rng) / 4);
    if (i % 3 == 1)  // a tiny triangle far from the origin
      for (int d = 0; d < 3; ++d) k[0][d] = big(rng) / 2, k[1][d] = k[0][d] + small(rng), k[2][d] = k[0][d] + small(rng);
    // d = b + c - a (coplanar), then nudged by -1, 0 or 1 unit in one coordinate.
    for (int d = 0; d < 3; ++d) k[3][d] = k[1][d] + k[2][d] - k[0][d];
    k[3][static_cast<std::size_t>(i % 3)] += (i / 3) % 3 - 1;
    std::array<Vec3, 4> p;
    for (int j = 0; j < 4; ++j)
      for (int d = 0; d < 3; ++d) p[j][d] = std::ldexp(static_cast<double>(k[j][d]), -20);
    const int ref = reference_orientation(k);
    ++counts[ref + 1];
    ASSERT_EQ(orient3d_exact(p[0], p[1], p[2], p[3]), ref) << i;
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), ref) << i;
    ASSERT_EQ(orient3d(p[1], p[0], p[2], p[3]), -ref) << i;
  }
  EXPECT_GT(counts[0], 1000);  // each sign occurs often
  EXPECT_GT(counts[1], 1000);
  EXPECT_GT(counts[2], 1000);
}

TEST(Geometry, BoundingBoxOfPoints) {
  std::vector<Vec3> p = {{1, 2, 3}, {-1, 5, 0}, {0, 0, 7}};
  const BoundingBox b = bounding_box(p);
  EXPECT_EQ(b.min, Vec3(-1, 0, 0));
  EXPECT_EQ(b.max, Vec3(1, 5, 7));
  EXPECT_TRUE(bounding_box(std::vector<Vec3>{}).empty());
}

// A part far from the origin moves next to it and back without changing a bit; a part around
// the origin (or at a distance below twice its extent) does not move.
TEST(Geometry, LocalOriginMovesFarPartsExactly) {
  std::vector<Vec3> near = {{0, 0, 0}, {2, 1, 1}, {0.3, 0.7, 0.1}, {1.9, 0.2, 0.99}};
  EXPECT_EQ(local_origin(near), Vec3::Zero());
  std::vector<Vec3> far = near;
  for (Vec3& p : far) p = p * 0.1234567 + Vec3(1e6 + 0.1, -1e6 / 3, 12.0);
  const Vec3 o = local_origin(far);
  EXPECT_NEAR(o.x(), 1e6 + 0.1 + 0.1234567, 1e-9);
  EXPECT_NEAR(o.y(), -1e6 / 3 + 0.0617, 1e-3);
  EXPECT_NEAR(o.z(), 12.0 + 0.0617, 1e-3);  // 12.06 from 0, more than twice the extent 0.12
  std::vector<Vec3> moved = far;
  translate(moved, -o);
  for (const Vec3& p : moved) EXPECT_LT(p.cwiseAbs().maxCoeff(), 0.2);
  translate(moved, o);
  EXPECT_EQ(moved, far);  // bit for bit: both differences were exact
  EXPECT_EQ(local_origin(std::vector<Vec3>{}), Vec3::Zero());
  std::vector<Vec3> straddling = {{-1, 5, 0}, {1, 6, 1}};  // y: centre 5.5, extent 1: moved
  EXPECT_EQ(local_origin(straddling), Vec3(0, 5.5, 0));
}

TEST(Geometry, UniqueEdgesAndAverageEdgeLengthOfOneKuhnCube) {
  const TetMesh m = datasets::make_structured_grid(1, 1, 1, 2.0);
  // 12 cube edges, 6 face diagonals, 1 body diagonal, each counted once.
  EXPECT_EQ(count_unique_edges(m), 19u);
  EXPECT_NEAR(average_edge_length(m), 2.0 * (12 + 6 * std::sqrt(2.0) + std::sqrt(3.0)) / 19, 1e-14);
  EXPECT_DOUBLE_EQ(total_volume(m), 8.0);
  // The same mean from the edge structure.
  const TetMesh g = datasets::make_structured_grid(3, 2, 4, 0.7);
  EXPECT_NEAR(mean_edge_length(build_mesh_edges(g), g.points), average_edge_length(g), 1e-14);
  EXPECT_EQ(build_mesh_edges(g).edges.size(), count_unique_edges(g));
}

TEST(Geometry, ClassifyAndReorientTets) {
  TetMesh m = datasets::make_structured_grid(2, 2, 2);
  std::swap(m.tets[3][0], m.tets[3][1]);
  std::swap(m.tets[7][2], m.tets[7][3]);
  m.tets[9][1] = m.tets[9][0];
  TetOrientation o = classify_tets(m);
  EXPECT_EQ(o.inverted, 2u);
  EXPECT_EQ(o.first_inverted, 3u);
  EXPECT_EQ(o.degenerate, 1u);
  EXPECT_EQ(o.first_degenerate, 9u);
  EXPECT_EQ(o.positive, m.tets.size() - 3);
  EXPECT_EQ(orient_tets_positive(m), 2u);
  EXPECT_EQ(classify_tets(m).inverted, 0u);
}

TEST(Geometry, StructuredGridCounts) {
  for (auto split : {datasets::CubeSplit::Kuhn6, datasets::CubeSplit::Alternating5}) {
    const TetMesh m = datasets::make_structured_grid(3, 4, 5, 0.5, Vec3(1, 2, 3), split);
    EXPECT_EQ(m.points.size(), 4u * 5 * 6);
    EXPECT_EQ(m.tets.size(), (split == datasets::CubeSplit::Kuhn6 ? 6u : 5u) * 60);
    EXPECT_EQ(classify_tets(m).positive, m.tets.size());
    EXPECT_NEAR(total_volume(m), 60 * 0.125, 1e-12);
    EXPECT_EQ(count_unreferenced_vertices(m), 0u);
  }
}

}  // namespace
}  // namespace hexflow
