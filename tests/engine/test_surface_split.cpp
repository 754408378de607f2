// split_long_edges: a coarse closed surface refined down to a target edge, the solid unchanged,
// its triangles well shaped where the input's were long and thin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_split.h"
#include "support/box_surface.h"
#include "support/cad_cylinder.h"

namespace hexflow {
namespace {

struct Shape {
  double min_edge = 1e300, max_edge = 0, min_angle_deg = 180;
};
Shape shape_of(const TriSurface& s) {
  Shape r;
  for (const Tri& t : s.tris)
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = s.points[t[k]];
      const Vec3 u = s.points[t[(k + 1) % 3]] - a, v = s.points[t[(k + 2) % 3]] - a;
      r.min_edge = std::min(r.min_edge, u.norm());
      r.max_edge = std::max(r.max_edge, u.norm());
      const double c = std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0);
      r.min_angle_deg = std::min(r.min_angle_deg, std::acos(c) * 180 / std::numbers::pi);
    }
  return r;
}

void expect_same_solid(const TriSurface& in, const TriSurface& out, const std::string& what) {
  const SurfaceCheck c = check_surface(out);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << what << ": " << c.first_problem();
  EXPECT_EQ(find_self_intersections(out).count, 0u) << what;
  EXPECT_NEAR(enclosed_volume(out), enclosed_volume(in), 1e-12 * enclosed_volume(in)) << what;
  EXPECT_NEAR(surface_area(out), surface_area(in), 1e-12 * surface_area(in)) << what;
  // Every input vertex is kept, first and in place.
  ASSERT_GE(out.points.size(), in.points.size()) << what;
  for (std::size_t v = 0; v < in.points.size(); ++v) EXPECT_EQ(out.points[v], in.points[v]) << what;
}

// The surface split at h, checked to bound the same solid with no edge above h; its shape.
struct Checked {
  Shape shape;
  std::size_t triangles = 0;
};
Checked split_checked(const TriSurface& in, double h, const std::string& what) {
  const auto s = split_long_edges(in, h, 1'000'000);
  EXPECT_TRUE(s) << what;
  if (!s) return {};
  expect_same_solid(in, *s, what);
  const Checked c{shape_of(*s), s->tris.size()};
  EXPECT_LE(c.shape.max_edge, h) << what;
  return c;
}

// A 12-triangle box: its faces are planes, so the flips give a planar Delaunay mesh of each.
TEST(SurfaceSplit, BoxFacesComeOutAtTheTargetEdge) {
  const TriSurface box = test::box_surface(Vec3(0, 0, 0), Vec3(2, 1, 1));
  for (double h : {0.5, 0.3, 0.1}) {
    const std::string what = "h = " + std::to_string(h);
    const Checked c = split_checked(box, h, what);
    EXPECT_GE(c.shape.min_angle_deg, 25.0) << what;
    // Area / (equilateral triangles of edge h/2 .. h): the count is of the right order.
    const double eq = std::sqrt(3.0) / 4 * h * h;
    EXPECT_GE(double(c.triangles), surface_area(box) / eq) << what;
    EXPECT_LE(double(c.triangles), 4 * 4 * surface_area(box) / eq) << what;
  }
}

// A CAD cylinder's 3 x 0.26 strips (5-degree angles) and fan caps: bisection alone keeps the 5
// degrees (and put points 0.008 from the strips' sides); with the flips the angles are far larger.
TEST(SurfaceSplit, LongThinStripsBecomeWellShapedTriangles) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  ASSERT_LT(shape_of(cyl).min_angle_deg, 5.0);
  for (double h : {0.4, 0.24, 0.186}) {
    const std::string what = "h = " + std::to_string(h);
    const Checked c = split_checked(cyl, h, what);
    EXPECT_GE(c.shape.min_angle_deg, 9.0) << what;  // twice the input's; 19 at 0.24 x 1.3
    EXPECT_GE(c.shape.min_edge, 0.1 * h) << what;
  }
}

TEST(SurfaceSplit, SameResultEveryRun) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  const auto a = split_long_edges(cyl, 0.2, 1'000'000), b = split_long_edges(cyl, 0.2, 1'000'000);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->points, b->points);
  EXPECT_EQ(a->tris, b->tris);
}

TEST(SurfaceSplit, NoLongEdgeLeavesTheSurfaceAlone) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  const auto s = split_long_edges(cyl, 10, 1'000'000);  // thin triangles, but none too long
  ASSERT_TRUE(s);
  EXPECT_EQ(s->points, cyl.points);
  EXPECT_EQ(s->tris, cyl.tris);
}

TEST(SurfaceSplit, RefusesOpenSurfacesAndTooManyTriangles) {
  TriSurface open = test::box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
  open.tris.pop_back();
  EXPECT_FALSE(split_long_edges(open, 0.3, 1'000'000));
  const TriSurface box = test::box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_FALSE(split_long_edges(box, 0.01, 10'000));  // ~ 6 / (0.43e-4) = 140 k triangles needed
  EXPECT_TRUE(split_long_edges(box, 0.1, 10'000));
}

}  // namespace
}  // namespace hexflow
