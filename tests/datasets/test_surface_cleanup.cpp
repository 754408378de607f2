// Sliver removal of the CSG generator: needles collapsed, caps flipped, surfaces kept valid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "csg/surface_cleanup.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/csg_parts.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow {
namespace {

double min_angle_degrees(const TriSurface& s) {
  double m = 180;
  for (const Tri& f : s.tris)
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = s.points[f[(k + 1) % 3]] - s.points[f[k]], w = s.points[f[(k + 2) % 3]] - s.points[f[k]];
      m = std::min(m, std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
  return m;
}

double min_edge(const TriSurface& s) {
  double m = INFINITY;
  for (const Tri& f : s.tris)
    for (int k = 0; k < 3; ++k) m = std::min(m, (s.points[f[k]] - s.points[f[(k + 1) % 3]]).norm());
  return m;
}

// A triangle (a, b, c) of the box's surface and its neighbour across a b, in the same face
// (the edits below then keep the volume exactly).
struct EdgePair {
  std::size_t t = 0, other = 0;
  index_t a = 0, b = 0, c = 0;
};
EdgePair coplanar_edge_pair(const TriSurface& s) {
  auto normal = [&](const Tri& f) {
    return triangle_area_vector(s.points[f[0]], s.points[f[1]], s.points[f[2]]).normalized();
  };
  for (std::size_t t = 0; t < s.tris.size(); ++t)
    for (std::size_t o = 0; o < s.tris.size(); ++o)
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) {
          const Tri &f = s.tris[t], &g = s.tris[o];
          if (f[k] == g[(j + 1) % 3] && f[(k + 1) % 3] == g[j] && normal(f).dot(normal(g)) > 1 - 1e-12)
            return {t, o, f[k], f[(k + 1) % 3], f[(k + 2) % 3]};
        }
  ADD_FAILURE() << "no coplanar pair";
  return {};
}

void expect_valid(const TriSurface& s, double volume) {
  const SurfaceCheck c = check_surface(s);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << c.first_problem();
  EXPECT_EQ(find_self_intersections(s).count, 0u);
  EXPECT_NEAR(c.signed_volume, volume, 1e-9 * volume);
}

TEST(SliverCleanup, CollapsesANeedleBackToTheSurfaceItCameFrom) {
  TriSurface s = datasets::make_model("box", 0.5).surface;
  const double volume = check_surface(s).signed_volume;
  const std::size_t tris = s.tris.size();
  // Split edge a b at a point 1e-7 from a, within the flat face: two needles at a.
  const EdgePair e = coplanar_edge_pair(s);
  const index_t d = [&] {
    for (index_t v : s.tris[e.other])
      if (v != e.a && v != e.b) return v;
    return kInvalid;
  }();
  const index_t m = s.num_vertices();
  s.points.push_back(s.points[e.a] + 1e-7 * (s.points[e.b] - s.points[e.a]).normalized());
  s.tris[e.t] = {e.a, m, e.c};
  s.tris.push_back({m, e.b, e.c});
  s.tris[e.other] = {m, e.a, d};
  s.tris.push_back({e.b, m, d});
  ASSERT_TRUE(check_surface(s).is_closed_solid_boundary());
  ASSERT_LT(min_edge(s), 1e-6);

  const auto r = datasets::csg::remove_slivers(s, 0.01, 160);
  EXPECT_EQ(r.collapsed_edges, 1u);
  EXPECT_EQ(r.flipped_edges, 0u);
  EXPECT_EQ(s.tris.size(), tris);
  EXPECT_GT(min_edge(s), 0.4);
  expect_valid(s, volume);
}

TEST(SliverCleanup, FlipsACapAway) {
  TriSurface s = datasets::make_model("box", 0.5).surface;
  const double volume = check_surface(s).signed_volume;
  // A vertex a millionth of the edge off the middle of a b, inside triangle (a, b, c): the
  // triangle (a, b, m) is a cap, its angle at m all but 180 degrees.
  const EdgePair e = coplanar_edge_pair(s);
  const Vec3 mid = 0.5 * (s.points[e.a] + s.points[e.b]);
  const index_t m = s.num_vertices();
  s.points.push_back(mid + 1e-6 * (s.points[e.c] - mid));
  s.tris[e.t] = {e.a, m, e.c};
  s.tris.push_back({m, e.b, e.c});
  s.tris.push_back({e.a, e.b, m});
  ASSERT_TRUE(check_surface(s).is_closed_solid_boundary());
  ASSERT_LT(min_angle_degrees(s), 1e-3);

  const auto r = datasets::csg::remove_slivers(s, 0.01, 160);
  EXPECT_EQ(r.collapsed_edges, 0u);
  EXPECT_EQ(r.flipped_edges, 1u);
  EXPECT_GT(min_angle_degrees(s), 20);
  expect_valid(s, volume);
}

TEST(SliverCleanup, RefusesACollapseThatWouldPinchTheSurface) {
  // A tetrahedron with one short edge: collapsing it would leave two triangles on the same
  // three vertices (the link condition's edge test).
  TriSurface s;
  s.points = {Vec3(0, 0, 0), Vec3(1e-6, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  s.tris = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_TRUE(check_surface(s).is_closed_solid_boundary());
  const TriSurface before = s;
  const auto r = datasets::csg::remove_slivers(s, 0.01, 179);
  EXPECT_EQ(r.collapsed_edges, 0u);
  EXPECT_EQ(s.tris, before.tris);
  EXPECT_EQ(s.points, before.points);
}

// The gear at sizes above its largest voxel (adaptive meshing): before the cleanup it had edges
// of 4e-8 and angles of 2e-5 degrees at 0.0503, and TetGen made 3.2 M tets of it against 1.1 M
// at 0.05. The fine sizes (adaptivity 0) are left as they were.
TEST(SliverCleanup, LeavesTheGearsAdaptiveSurfacesWithoutSlivers) {
  const datasets::CsgPartInfo* info = datasets::find_csg_part("gear");
  ASSERT_NE(info, nullptr);
  const datasets::CsgSurface fine = datasets::make_csg_surface("gear", info->max_voxel);
  EXPECT_EQ(fine.adaptivity, 0.0);
  EXPECT_EQ(fine.collapsed_edges + fine.flipped_edges, 0u);
  for (double size : {0.0503, 0.0624, 0.07}) {
    const datasets::CsgSurface s = datasets::make_csg_surface("gear", size);
    EXPECT_GT(s.adaptivity, 0.0);
    EXPECT_GT(s.collapsed_edges, 0u) << size;
    EXPECT_GE(min_edge(s.surface), 0.05 * s.voxel * 0.999) << size;
    EXPECT_GT(min_angle_degrees(s.surface), 1.0) << size;
    const SurfaceCheck c = check_surface(s.surface);
    EXPECT_TRUE(c.is_closed_solid_boundary()) << size;
    EXPECT_EQ(c.unreferenced_vertices, 0u) << size;
    // Adaptive meshing chamfers more as the size grows (3.7% below the CSG volume at 0.07);
    // the cleanup itself moves it by about 1e-6.
    EXPECT_NEAR(c.signed_volume, info->volume, 0.04 * info->volume) << size;
  }
}

}  // namespace
}  // namespace hexflow
