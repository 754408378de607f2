#include <gtest/gtest.h>

#include <random>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow {
namespace {

using T3 = std::array<Vec3, 3>;

TEST(SelfIntersection, PairCases) {
  const T3 base = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  // Piercing, separate, parallel planes.
  EXPECT_TRUE(triangles_intersect(base, {Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
  EXPECT_FALSE(triangles_intersect(base, {Vec3(2, 2, -1), Vec3(3, 2, 1), Vec3(2, 3, 1)}));
  EXPECT_FALSE(triangles_intersect(base, {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)}));
  // Coplanar overlap and coplanar disjoint.
  EXPECT_TRUE(triangles_intersect(base, {Vec3(0.2, 0.2, 0), Vec3(2, 0.2, 0), Vec3(0.2, 2, 0)}));
  EXPECT_FALSE(triangles_intersect(base, {Vec3(1, 1, 0), Vec3(2, 1, 0), Vec3(1, 2, 0)}));
  // Shared edge: a proper neighbour, a bent neighbour, and a fold-over.
  EXPECT_FALSE(triangles_intersect(base, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}));
  EXPECT_FALSE(triangles_intersect(base, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.5)}));
  EXPECT_TRUE(triangles_intersect(base, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.1, 0.1, 0)}));
  // Shared vertex: a fan neighbour, a crossing wing, a coplanar overlapping wedge.
  EXPECT_FALSE(triangles_intersect(base, {Vec3(0, 0, 0), Vec3(0, 1, 0.2), Vec3(-1, 0, 0)}));
  EXPECT_TRUE(triangles_intersect(base, {Vec3(0, 0, 0), Vec3(0.5, 0.2, -1), Vec3(0.2, 0.5, 1)}));
  EXPECT_TRUE(triangles_intersect(base, {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(-1, 2, 0)}));
  EXPECT_FALSE(triangles_intersect(base, {Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0)}));
}

// Random triangles on a 4^3 integer grid (exact coordinates: shared corners, shared edges and
// coplanar pairs are frequent, a third of the pairs lie in one plane): the answer does not
// depend on the order of the two triangles or of their corners, nor on a translation.
TEST(SelfIntersection, RandomGridPairsAreSymmetricAndOrderFree) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> c(0, 3);
  auto degenerate = [](const T3& t) { return (t[1] - t[0]).cross(t[2] - t[0]).squaredNorm() == 0; };
  int pairs = 0, meet = 0;
  for (int k = 0; k < 20000; ++k) {
    T3 a, b;
    const bool flat = k % 3 == 0;
    for (auto& p : a) p = Vec3(c(rng), c(rng), flat ? 0 : c(rng));
    for (auto& p : b) p = Vec3(c(rng), c(rng), flat ? 0 : c(rng));
    if (degenerate(a) || degenerate(b)) continue;
    ++pairs;
    const bool r = triangles_intersect(a, b);
    meet += r;
    const T3 a_rot = {a[1], a[2], a[0]}, b_flip = {b[0], b[2], b[1]};
    const Vec3 d(7, -3, 5);
    const T3 a_moved = {a[0] + d, a[1] + d, a[2] + d}, b_moved = {b[0] + d, b[1] + d, b[2] + d};
    ASSERT_EQ(triangles_intersect(b, a), r) << k;
    ASSERT_EQ(triangles_intersect(a_rot, b_flip), r) << k;
    ASSERT_EQ(triangles_intersect(b_flip, a_rot), r) << k;
    ASSERT_EQ(triangles_intersect(a_moved, b_moved), r) << k;
  }
  // Both answers are well represented (the grid is small enough for many pairs to meet).
  EXPECT_GT(pairs, 15000);
  EXPECT_GT(meet, pairs / 5);
  EXPECT_LT(meet, 4 * pairs / 5);
}

// The projection shortcuts only ever prove pairs apart: on random pairs sharing no corner, one
// corner or an edge, with exact grid coordinates (coplanar, collinear and touching cases
// abound) and on nearly coplanar ones (a plane's points rounded, as CAD faces are), the answer
// is the full test's.
TEST(SelfIntersection, ShortcutsAgreeWithTheFullTest) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> c(0, 3);
  std::uniform_real_distribution<double> u(-1, 1);
  auto degenerate = [](const T3& t) { return (t[1] - t[0]).cross(t[2] - t[0]).squaredNorm() == 0; };
  const Vec3 n = Vec3(0.3, -0.2, 1).normalized(), e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  int pairs = 0, meet = 0;
  for (int k = 0; k < 60000; ++k) {
    T3 a, b;
    if (k % 2 == 0) {
      const bool flat = k % 3 == 0;
      for (auto& p : a) p = Vec3(c(rng), c(rng), flat ? 0 : c(rng));
      for (auto& p : b) p = Vec3(c(rng), c(rng), flat ? 0 : c(rng));
    } else {  // points of a tilted plane (rounded off it), some a hair above or below it
      auto on_plane = [&] { return Vec3(1.7 * u(rng) * e1 + 1.7 * u(rng) * e2 + (k % 5 == 1 ? 1e-9 * u(rng) : 0) * n); };
      for (auto& p : a) p = on_plane();
      for (auto& p : b) p = on_plane();
    }
    // Share corners: none, one or two (b's corners in a rotated order).
    const int share = k % 3;
    for (int s = 0; s < share; ++s) b[static_cast<std::size_t>((s + k) % 3)] = a[static_cast<std::size_t>(s)];
    if (degenerate(a) || degenerate(b)) continue;
    ++pairs;
    const bool r = detail::triangles_intersect_without_shortcuts(a, b);
    meet += r;
    ASSERT_EQ(triangles_intersect(a, b), r) << k;
    ASSERT_EQ(triangles_intersect(b, a), detail::triangles_intersect_without_shortcuts(b, a)) << k;
  }
  EXPECT_GT(pairs, 50000);
  EXPECT_GT(meet, pairs / 10);
  EXPECT_LT(meet, 9 * pairs / 10);
}

// Two disjoint triangles of a cylinder's cap whose corners include nearly collinear Steiner
// points along a radius: a floating-point 2D orientation called them meeting, and the tet
// input refused the mesh TetGen had made.
TEST(SelfIntersection, NearlyCollinearCornersOfDisjointCoplanarTrianglesDoNotMeet) {
  const T3 a = {Vec3(-0.21676024944069114, -0.057223070949163797, 0), Vec3(-0.24659258262890682, -0.025881904510252064, 0),
                Vec3(-0.19999999999999996, 2.4492935982947059e-17, 0)};
  const T3 b = {Vec3(-0.29318516525781368, -0.051763809020504148, 0), Vec3(-0.23352049888138232, -0.11444614189832762, 0),
                Vec3(-0.33977774788672055, -0.077645713530756236, 0)};
  EXPECT_FALSE(triangles_intersect(a, b));
  EXPECT_FALSE(triangles_intersect(b, a));
}

TEST(SelfIntersection, DegenerateTrianglesAreSkippedNotCrashedOn) {
  TriSurface s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}};
  s.tris = {{0, 1, 2}, {0, 0, 3}, {0, 4, 1}, {1, 2, 3}};  // repeated id, repeated position
  EXPECT_EQ(find_self_intersections(s).count, 0u);
  // Each corner is matched once even when positions repeat.
  EXPECT_TRUE(triangles_intersect({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                  {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}));
}

TEST(SelfIntersection, CatalogModelsAreClean) {
  for (const auto& m : datasets::catalog()) {
    const auto s = datasets::make_model(m.name, 0);
    EXPECT_EQ(find_self_intersections(s.surface).count, 0u) << m.name;
  }
}

TEST(SelfIntersection, OverlappingCopiesAreFound) {
  TriSurface s = datasets::make_model("box", 0.5).surface;
  const TriSurface b = s;
  const index_t o = s.num_vertices();
  for (const Vec3& p : b.points) s.points.push_back(p + Vec3(0.6, 0.3, 0.2));
  for (Tri t : b.tris) s.tris.push_back({t[0] + o, t[1] + o, t[2] + o});
  const SelfIntersections si = find_self_intersections(s);
  EXPECT_GT(si.count, 0u);
  ASSERT_FALSE(si.examples.empty());
  EXPECT_LT(si.examples[0].first, o);
  EXPECT_GE(si.examples[0].second, o);
  // Far apart copies do not intersect.
  for (index_t v = o; v < s.num_vertices(); ++v) s.points[v] += Vec3(10, 0, 0);
  EXPECT_EQ(find_self_intersections(s).count, 0u);
}

TEST(SelfIntersection, PushedInVertexIsFound) {
  // Move one vertex of the box's top face far down through the bottom face.
  TriSurface s = datasets::make_model("box", 0.5).surface;
  index_t top = kInvalid;
  for (index_t v = 0; v < s.num_vertices(); ++v)
    if (s.points[v].z() == 1 && s.points[v].x() == 1 && s.points[v].y() == 0.5) top = v;
  ASSERT_NE(top, kInvalid);
  s.points[top].z() = -0.5;
  EXPECT_GT(find_self_intersections(s).count, 0u);
}

}  // namespace
}  // namespace hexflow
