#include <gtest/gtest.h>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/aabb_queries.h"
#include "remesh_test_support.h"

namespace hexflow {
namespace {

TEST(TriangleBvh, ClosestPointMatchesBruteForce) {
  const TriSurface s = datasets::make_model("tube", 0.3).surface;
  const TriangleBvh tree(s.points, s.tris);
  ASSERT_EQ(tree.size(), s.tris.size());
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const Vec3 p(1.5 * test::hash_unit(i, 1), 1.5 * test::hash_unit(i, 2), 1 + 1.5 * test::hash_unit(i, 3));
    double best = std::numeric_limits<double>::infinity();
    for (const Tri& f : s.tris)
      best = std::min(best, (p - closest_point_on_triangle(p, s.points[f[0]], s.points[f[1]], s.points[f[2]]).point).squaredNorm());
    const ClosestPoint c = tree.closest_point(p);
    ASSERT_NE(c.tri, kInvalid);
    EXPECT_DOUBLE_EQ(c.sq_dist, best) << i;
    EXPECT_NEAR((c.point - p).squaredNorm(), c.sq_dist, 1e-12);
  }
}

TEST(TriangleBvh, FeaturesOfTheClosestPoint) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(0.2, 0.2, 1), a, b, c).feature, TriFeature::Face);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 0), a, b, c).feature, TriFeature::Vertex0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(2, -0.5, 0), a, b, c).feature, TriFeature::Vertex1);
  EXPECT_EQ(closest_point_on_triangle(Vec3(0.5, -1, 0), a, b, c).feature, TriFeature::Edge01);
  EXPECT_EQ(closest_point_on_triangle(Vec3(1, 1, 0), a, b, c).feature, TriFeature::Edge12);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, 0.5, 0), a, b, c).feature, TriFeature::Edge20);
  // Degenerate triangle: falls back to its edges.
  const TrianglePoint q = closest_point_on_triangle(Vec3(0.5, 1, 0), a, b, Vec3(2, 0, 0));
  EXPECT_NEAR(q.point.y(), 0, 1e-15);
  EXPECT_NEAR(q.point.x(), 0.5, 1e-15);
}

TEST(TriangleBvh, EmptyTreeAnswersNothing) {
  const TriangleBvh tree;
  EXPECT_TRUE(tree.empty());
  EXPECT_EQ(tree.closest_point(Vec3::Zero()).tri, kInvalid);
}

}  // namespace
}  // namespace hexflow
