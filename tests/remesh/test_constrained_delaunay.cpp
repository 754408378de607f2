#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/remesh/constrained_delaunay.h"
#include "hexflow/kernels/remesh/remesh.h"
#include "remesh_test_support.h"

namespace hexflow {
namespace {

using kernels::constrained_delaunay;
using kernels::RemeshParams;

std::set<std::array<index_t, 3>> tet_faces(const TetMesh& m) {
  std::set<std::array<index_t, 3>> faces;
  for (const Tet& t : m.tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<index_t, 3> f{};
      int k = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[k++] = t[i];
      std::sort(f.begin(), f.end());
      faces.insert(f);
    }
  return faces;
}

// Every border triangle (over input ids) is a face of T' (over mesh ids, mapped back).
void expect_border_in_mesh(const kernels::TPrimeResult& t, const TriSurface& border) {
  std::vector<index_t> mesh_of(border.points.size(), kInvalid);
  for (std::size_t v = 0; v < t.source_point.size(); ++v)
    if (t.source_point[v] != kInvalid) mesh_of[t.source_point[v]] = static_cast<index_t>(v);
  const auto faces = tet_faces(t.mesh);
  std::size_t missing = 0;
  for (const Tri& f : border.tris) {
    std::array<index_t, 3> g{mesh_of[f[0]], mesh_of[f[1]], mesh_of[f[2]]};
    std::sort(g.begin(), g.end());
    missing += faces.count(g) == 0;
  }
  EXPECT_EQ(missing, 0u);
}

TEST(ConstrainedDelaunay, BoxGridKeepsEveryPoint) {
  const double h = 0.25;
  const TriSurface box = datasets::make_model("box", 0.5).surface;
  const test::GridPoints g = test::box_grid(8, 4, 4, h);
  const auto r = kernels::remesh_boundary({box, g.points, g.on_boundary}, RemeshParams{.h = h});
  const auto t = constrained_delaunay(r.border.points, r.border.tris, {.h = h});
  EXPECT_EQ(t.mesh.points.size(), g.points.size());
  EXPECT_EQ(t.steiner_points, 0u);
  EXPECT_EQ(t.removed_interior + t.removed_outside, 0u);
  EXPECT_EQ(t.unused_points, 0u);
  EXPECT_EQ(t.border_vertices, r.boundary_points);
  EXPECT_EQ(t.border_vertices + t.interior_points, g.points.size());
  for (std::size_t v = 0; v < t.mesh.points.size(); ++v) {
    ASSERT_EQ(t.source_point[v], v);
    EXPECT_EQ(t.mesh.points[v], g.points[v]);
  }
  const TetOrientation o = classify_tets(t.mesh);
  EXPECT_EQ(o.inverted, 0u);
  EXPECT_EQ(o.degenerate, t.flat_tets);
  EXPECT_NEAR(total_volume(t.mesh), 2.0, 1e-12);
  expect_border_in_mesh(t, r.border);
  // Conforming: no facet shared by three tets, and the mesh boundary is the border.
  const TetAdjacency adj = build_tet_adjacency(t.mesh);
  EXPECT_EQ(adj.num_nonmanifold_facets, 0u);
  EXPECT_EQ(adj.num_border_facets, r.border.tris.size());
}

TEST(ConstrainedDelaunay, CylinderRemovesPointsNearTheBorder) {
  const double h = 0.25;
  const TriSurface cyl = datasets::make_model("cylinder", h).surface;
  const double rr = 1 - 0.1 * h;
  std::vector<Vec3> pts = test::grid_points_where(bounding_box(cyl.points), h, [&](const Vec3& p) {
    return p.x() * p.x() + p.y() * p.y() < rr * rr && p.z() > -1e-12 && p.z() < 2 + 1e-12;
  });
  pts.emplace_back(5, 5, 5);  // outside: dropped
  auto r = kernels::remesh_boundary({cyl, pts, {}}, RemeshParams{.h = h});
  ASSERT_GT(r.refinement_points, 0u);
  // A point 0.1 h inside the wall, next to a refinement point: too close to the border.
  Vec3 w = r.border.points.back();
  for (std::size_t i = r.num_input_points; i < r.border.points.size(); ++i)
    if (std::abs(r.border.points[i].z() - 1) < 0.5) w = r.border.points[i];
  ASSERT_LT(std::abs(w.z() - 1), 0.5);
  r.border.points.emplace_back(w.x() * (1 - 0.1 * h), w.y() * (1 - 0.1 * h), w.z());
  r.on_boundary.push_back(0);
  const auto t = constrained_delaunay(r.border.points, r.border.tris, {.h = h});
  // That point, and any grid point the border's chords pass within 0.25 h of (the border's
  // vertices decide how many: 0 to 2 on this grid).
  EXPECT_GE(t.removed_interior, 1u);
  EXPECT_LE(t.removed_interior, 3u);
  EXPECT_EQ(std::count(t.source_point.begin(), t.source_point.end(), index_t(r.border.points.size() - 1)), 0);
  EXPECT_EQ(t.removed_outside, 1u);
  EXPECT_EQ(t.border_vertices + t.interior_points + t.removed_interior + t.removed_outside, r.border.points.size());
  EXPECT_EQ(t.mesh.points.size(), t.border_vertices + t.interior_points + t.steiner_points);
  EXPECT_EQ(classify_tets(t.mesh).inverted, 0u);
  EXPECT_NEAR(total_volume(t.mesh), enclosed_volume(r.border), 1e-9 * enclosed_volume(r.border));
  expect_border_in_mesh(t, r.border);
  // Kept points are at least 0.25 h from the border (checked against every border triangle).
  for (std::size_t v = 0; v < t.mesh.points.size(); ++v) {
    const index_t s = t.source_point[v];
    if (s == kInvalid || r.on_boundary[s]) continue;
    bool on_border = false;
    for (const Tri& f : r.border.tris) on_border |= f[0] == s || f[1] == s || f[2] == s;
    if (!on_border) {
      EXPECT_GE(test::brute_max_distance({t.mesh.points[v]}, r.border.points, r.border.tris), 0.25 * h);
    }
  }
}

TEST(ConstrainedDelaunay, AcceptsARepairedTubeBorder) {
  const double h = 0.25;
  const TriSurface tube = datasets::make_model("tube", h).surface;
  const std::vector<Vec3> pts = test::grid_points_where(bounding_box(tube.points), h, [&](const Vec3& p) {
    const double r2 = p.x() * p.x() + p.y() * p.y();
    return r2 < 0.95 * 0.95 && r2 > 0.55 * 0.55 && p.z() > -1e-12 && p.z() < 2 + 1e-12;
  });
  const auto r = kernels::remesh_boundary({tube, pts, {}}, RemeshParams{.h = h});
  ASSERT_GT(r.repair_points, 0u);
  const auto t = constrained_delaunay(r.border.points, r.border.tris, {.h = h});
  EXPECT_EQ(classify_tets(t.mesh).inverted, 0u);
  EXPECT_NEAR(total_volume(t.mesh), enclosed_volume(r.border), 1e-9 * enclosed_volume(r.border));
  expect_border_in_mesh(t, r.border);
  EXPECT_EQ(t.border_vertices + t.interior_points + t.removed_interior + t.removed_outside, r.border.points.size());
}

TEST(ConstrainedDelaunay, BadBordersAreRejected) {
  const TriSurface box = datasets::make_model("box", 0.5).surface;
  EXPECT_THROW(constrained_delaunay(box.points, {}, {}), GeometryError);
  std::vector<Tri> open = box.tris;
  open.pop_back();
  EXPECT_THROW(constrained_delaunay(box.points, open, {}), GeometryError);
  std::vector<Tri> bad = box.tris;
  bad[0][0] = static_cast<index_t>(box.points.size());
  EXPECT_THROW(constrained_delaunay(box.points, bad, {}), GeometryError);
  TriSurface inward = box;
  flip_orientation(inward);
  EXPECT_THROW(constrained_delaunay(inward.points, inward.tris, {}), GeometryError);
}

}  // namespace
}  // namespace hexflow
