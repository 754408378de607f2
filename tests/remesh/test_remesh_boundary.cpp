#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/kernels/remesh/remesh.h"
#include "remesh_test_support.h"

namespace hexflow {
namespace {

using kernels::RemeshParams;
using kernels::RemeshResult;
using kernels::remesh_boundary;

void expect_valid_border(const RemeshResult& r, const std::string& what) {
  const SurfaceCheck c = check_surface(r.border);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << what << ": " << c.first_problem();
  EXPECT_EQ(c.components, 1u) << what;
  EXPECT_GT(c.signed_volume, 0) << what;
  EXPECT_EQ(find_self_intersections(r.border).count, 0u) << what;
  EXPECT_EQ(r.border.points.size(), r.num_input_points + r.refinement_points + r.repair_points) << what;
  EXPECT_EQ(r.triangles, r.border.tris.size());
}

// The lattice case (a perfect PGP): the restricted Delaunay triangulation of the boundary grid
// points of a box is the box itself, two triangles per grid square, with nothing to refine.
void check_box_grid(int nx, int ny, int nz, double h) {
  const std::string what = std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz);
  const double lx = nx * h, ly = ny * h, lz = nz * h;
  TriSurface box = datasets::make_model("box", 0.5).surface;  // [0,2]x[0,1]x[0,1]
  for (Vec3& p : box.points) p = p.cwiseProduct(Vec3(lx / 2, ly, lz));
  const test::GridPoints g = test::box_grid(nx, ny, nz, h);
  RemeshParams params;
  params.h = h;
  const RemeshResult r = remesh_boundary({box, g.points, g.on_boundary}, params);
  expect_valid_border(r, what);
  const std::size_t boundary = static_cast<std::size_t>(std::count(g.on_boundary.begin(), g.on_boundary.end(), 1));
  EXPECT_EQ(r.boundary_points, boundary) << what;
  EXPECT_EQ(test::referenced_vertices(r.border), boundary) << what;
  EXPECT_EQ(r.border.tris.size(), std::size_t(4) * (nx * ny + ny * nz + nz * nx)) << what;
  const double volume = lx * ly * lz;
  EXPECT_NEAR(enclosed_volume(r.border), volume, 1e-9 * volume) << what;
  EXPECT_EQ(r.refinement_points, 0u) << what;
  EXPECT_EQ(r.repair_points, 0u) << what;
  EXPECT_EQ(r.unused_seeds, 0u) << what;
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.before.dist1, 1e-12) << what;
  EXPECT_LE(r.before.dist2, 1e-12) << what;
  EXPECT_LE(r.after.dist2, 1e-12) << what;
  EXPECT_EQ(r.rounds, 1u);
}

TEST(RemeshBoundary, BoxGridIsExact) {
  check_box_grid(8, 4, 4, 0.25);
  check_box_grid(5, 3, 1, 1.0);  // one cell thick
  check_box_grid(12, 7, 5, 0.1);
}

TEST(RemeshBoundary, RotatedBoxGrid) {
  const double h = 0.25;
  TriSurface box = datasets::make_model("box", 0.5).surface;
  test::GridPoints g = test::box_grid(8, 4, 4, h);
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.7, Vec3(1, 1, 0).normalized())).toRotationMatrix();
  test::transform(box.points, rot, Vec3(0.1, -0.2, 0.3));
  test::transform(g.points, rot, Vec3(0.1, -0.2, 0.3));
  RemeshParams params;
  params.h = h;
  const RemeshResult r = remesh_boundary({box, g.points, g.on_boundary}, params);
  expect_valid_border(r, "rotated");
  EXPECT_EQ(test::referenced_vertices(r.border), r.boundary_points);
  EXPECT_EQ(r.border.tris.size(), std::size_t(4) * (32 + 16 + 32));
  EXPECT_NEAR(enclosed_volume(r.border), 2.0, 1e-9 * 2.0);
  EXPECT_EQ(r.refinement_points + r.repair_points, 0u);
  EXPECT_LE(r.after.dist1, 1e-9);
  EXPECT_LE(r.after.dist2, 1e-9);
}

TEST(RemeshBoundary, OrthogonalSolidsWithConcaveEdges) {
  for (const char* name : {"lblock", "holed_box"}) {
    const auto model = datasets::make_model(name, 0.25);
    const double h = 0.25;
    // Grid points inside the closed solid: classify by the model's cells (unit squares, 1 high).
    const auto inside = [&](const Vec3& p) {
      const double eps = 1e-12;
      if (p.z() < -eps || p.z() > 1 + eps) return false;
      const double n = std::string(name) == "lblock" ? 2 : 3;
      if (p.x() < -eps || p.x() > n + eps || p.y() < -eps || p.y() > n + eps) return false;
      return !(p.x() > 1 + eps && p.x() < 2 - eps && p.y() > 1 + eps && p.y() < 2 - eps);
    };
    const std::vector<Vec3> pts = test::grid_points_where(bounding_box(model.surface.points), h, inside);
    RemeshParams params;
    params.h = h;
    const RemeshResult r = remesh_boundary({model.surface, pts, {}}, params);  // auto-tagged
    expect_valid_border(r, name);
    EXPECT_NEAR(enclosed_volume(r.border), model.exact_volume, 1e-9 * model.exact_volume) << name;
    EXPECT_EQ(r.refinement_points + r.repair_points, 0u) << name;
    EXPECT_EQ(test::referenced_vertices(r.border), r.boundary_points) << name;
    EXPECT_NEAR(check_surface(r.border).area, model.exact_area, 1e-9 * model.exact_area) << name;
  }
}

struct CylinderCase {
  TriSurface surface;
  std::vector<Vec3> points;
};
// Grid points inside a cylinder: the caps carry grid points, the curved wall carries none.
CylinderCase cylinder_case(double size, double h) {
  CylinderCase c;
  c.surface = datasets::make_model("cylinder", size).surface;
  const double r = 1 - 0.3 * h;  // keeps the grid off the faceted wall
  c.points = test::grid_points_where(bounding_box(c.surface.points), h, [&](const Vec3& p) {
    return p.x() * p.x() + p.y() * p.y() < r * r && p.z() > -1e-12 && p.z() < 2 + 1e-12;
  });
  return c;
}

TEST(RemeshBoundary, CylinderRefinementMeetsEpsilonByBruteForce) {
  const CylinderCase c = cylinder_case(0.4, 0.4);
  RemeshParams params;
  params.h = 0.4;
  const RemeshResult r = remesh_boundary({c.surface, c.points, {}}, params);
  expect_valid_border(r, "cylinder");
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.refinement_points, 0u);
  EXPECT_GT(r.before.dist2, r.epsilon);
  EXPECT_LE(r.after.dist2, r.epsilon);
  EXPECT_DOUBLE_EQ(r.epsilon, 0.2 * 0.4);
  // The reported distances are those of a brute-force evaluation on the same samples.
  const std::vector<Vec3> surface_samples = test::brute_samples(c.surface, r.epsilon);
  EXPECT_NEAR(test::brute_max_distance(surface_samples, r.border.points, r.border.tris), r.after.dist2, 1e-12);
  const std::vector<Vec3> border_samples = test::brute_samples(r.border, r.epsilon);
  EXPECT_NEAR(test::brute_max_distance(border_samples, c.surface.points, c.surface.tris), r.after.dist1, 1e-12);
  EXPECT_LE(r.after.dist1, r.epsilon);
  // Between samples the true distance can only exceed epsilon by a fraction of the spacing.
  const std::vector<Vec3> dense = test::brute_samples(c.surface, 0.25 * r.epsilon);
  EXPECT_LE(test::brute_max_distance(dense, r.border.points, r.border.tris), 1.5 * r.epsilon);
  EXPECT_NEAR(r.after.dist2_rel, r.after.dist2 / r.bbox_diagonal, 1e-15);
  // Added points lie on the surface and are flagged as boundary points.
  for (std::size_t i = r.num_input_points; i < r.border.points.size(); ++i) {
    EXPECT_EQ(r.on_boundary[i], 1);
    EXPECT_LE(test::brute_max_distance({r.border.points[i]}, c.surface.points, c.surface.tris), 1e-12);
  }
}

TEST(RemeshBoundary, JitteredPoints) {
  // Boundary grid points slid within their face (edge points along their edge, corners fixed),
  // interior points moved in 3-D: no co-circular quads, planar faces still exact.
  const double h = 0.25;
  const TriSurface box = datasets::make_model("box", 0.5).surface;
  test::GridPoints g = test::box_grid(8, 4, 4, h);
  const Vec3 hi(2, 1, 1);
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    Vec3& p = g.points[i];
    for (int d = 0; d < 3; ++d) {
      const bool fixed = std::abs(p[d]) < 1e-12 || std::abs(p[d] - hi[d]) < 1e-12;
      if (!fixed) p[d] += 0.15 * h * test::hash_unit(i, static_cast<std::uint64_t>(d));
    }
  }
  RemeshParams params;
  params.h = h;
  const RemeshResult r = remesh_boundary({box, g.points, g.on_boundary}, params);
  expect_valid_border(r, "jittered");
  EXPECT_NEAR(enclosed_volume(r.border), 2.0, 1e-9 * 2.0);
  EXPECT_LE(r.after.dist2, 1e-12);
  EXPECT_EQ(test::referenced_vertices(r.border), r.boundary_points);
}

TEST(RemeshBoundary, DeterministicAtAnyThreadCount) {
  const CylinderCase c = cylinder_case(0.25, 0.25);
  auto run = [&](int threads) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return remesh_boundary({c.surface, c.points, {}}, RemeshParams{.h = 0.25});
  };
  const RemeshResult a = run(1), b = run(2);
  // The same with dT's support built beforehand (as the pipeline does, beside PGP).
  const kernels::RemeshSupport support(c.surface);
  const RemeshResult s = remesh_boundary({c.surface, c.points, {}, &support}, RemeshParams{.h = 0.25});
  EXPECT_TRUE(s.border.tris == a.border.tris);
  EXPECT_EQ(s.after.dist2, a.after.dist2);
  ASSERT_EQ(a.border.points.size(), b.border.points.size());
  ASSERT_EQ(a.border.tris.size(), b.border.tris.size());
  EXPECT_EQ(std::memcmp(a.border.points.data(), b.border.points.data(), a.border.points.size() * sizeof(Vec3)), 0);
  EXPECT_TRUE(a.border.tris == b.border.tris);
  EXPECT_EQ(a.after.dist1, b.after.dist1);
  EXPECT_EQ(a.after.dist2, b.after.dist2);
  EXPECT_GT(a.refinement_points, 0u);
}

TEST(RemeshBoundary, BadInputsGiveClearErrors) {
  const TriSurface box = datasets::make_model("box", 0.5).surface;
  const std::vector<Vec3> none;
  EXPECT_THROW(remesh_boundary({box, none, {}}), GeometryError);
  // Only interior points: nothing lies on the boundary.
  const std::vector<Vec3> inner = {Vec3(0.5, 0.5, 0.5), Vec3(1, 0.5, 0.5), Vec3(1.5, 0.5, 0.5)};
  try {
    remesh_boundary({box, inner, {}});
    ADD_FAILURE() << "expected GeometryError";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
  }
  // Flags of the wrong size.
  const std::vector<std::uint8_t> flags = {1};
  EXPECT_THROW(remesh_boundary({box, inner, flags}), GeometryError);
  // An open boundary.
  TriSurface open = box;
  open.tris.pop_back();
  const test::GridPoints g = test::box_grid(8, 4, 4, 0.25);
  EXPECT_THROW(remesh_boundary({open, g.points, g.on_boundary}), GeometryError);
  EXPECT_THROW(kernels::RemeshSupport{open}, GeometryError);
  const kernels::RemeshSupport of_box(box);
  const TriSurface other = box;
  EXPECT_THROW(remesh_boundary({other, g.points, g.on_boundary, &of_box}), GeometryError);  // not its surface
  // Coplanar boundary points only.
  const std::vector<Vec3> flat = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)};
  EXPECT_THROW(remesh_boundary({box, flat, {}}), GeometryError);
  EXPECT_THROW(remesh_boundary({box, g.points, g.on_boundary}, RemeshParams{.epsilon = 0}), GeometryError);
}

}  // namespace
}  // namespace hexflow

namespace hexflow {
namespace {

// A tube: concave inner wall, two curved walls without boundary points, thin (2 h) wall.
TEST(RemeshBoundary, TubeWithoutWallPoints) {
  const double h = 0.25;
  const TriSurface tube = datasets::make_model("tube", h).surface;
  const std::vector<Vec3> pts = test::grid_points_where(bounding_box(tube.points), h, [&](const Vec3& p) {
    const double r2 = p.x() * p.x() + p.y() * p.y();
    return r2 < 0.95 * 0.95 && r2 > 0.55 * 0.55 && p.z() > -1e-12 && p.z() < 2 + 1e-12;
  });
  const kernels::RemeshResult r = kernels::remesh_boundary({tube, pts, {}}, kernels::RemeshParams{.h = h});
  expect_valid_border(r, "tube");
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.after.dist2, r.epsilon);
  EXPECT_EQ(check_surface(r.border).components, 1u);
  EXPECT_NEAR(enclosed_volume(r.border), enclosed_volume(tube), 0.05 * enclosed_volume(tube));
  // This configuration exercises the manifold repair (35 points when written).
  EXPECT_GT(r.repair_points, 0u);
  EXPECT_GT(r.repaired_defects, 0u);
  EXPECT_GT(r.repair_rounds, 0u);
  EXPECT_LE(r.repair_rounds, r.rounds);
  // Dense repairs from the first round (a point per defect facet): as valid, within epsilon.
  const kernels::RemeshResult dense =
      kernels::remesh_boundary({tube, pts, {}}, kernels::RemeshParams{.h = h, .dense_repairs_after = 0});
  expect_valid_border(dense, "tube, dense repairs");
  EXPECT_TRUE(dense.converged);
  EXPECT_LE(dense.after.dist2, dense.epsilon);
  EXPECT_GT(dense.repair_points, 0u);
  EXPECT_NEAR(enclosed_volume(dense.border), enclosed_volume(tube), 0.05 * enclosed_volume(tube));
  // Without repair rounds the same input cannot be made manifold: a clear error naming a place.
  try {
    kernels::remesh_boundary({tube, pts, {}}, kernels::RemeshParams{.h = h, .max_repair_rounds = 0});
    ADD_FAILURE() << "expected GeometryError";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("not manifold"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the first near ("), std::string::npos) << e.what();
  }
  EXPECT_THROW(kernels::remesh_boundary({tube, pts, {}}, kernels::RemeshParams{.h = h, .dense_repairs_after = -1}),
               GeometryError);
}

}  // namespace
}  // namespace hexflow
