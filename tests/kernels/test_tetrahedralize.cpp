#include <gtest/gtest.h>

#include <cmath>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"
#include "hexflow/engine/self_intersection.h"
#include "support/cad_cylinder.h"
#include "support/datasets_dir.h"

namespace hexflow {
namespace {

void expect_valid_solid_mesh(const TriSurface& surface, const kernels::TetrahedralizeResult& r, double rel_tol,
                             const std::string& what) {
  const TetOrientation o = classify_tets(r.mesh);
  EXPECT_EQ(o.positive, r.mesh.tets.size()) << what;
  const TetAdjacency adj = build_tet_adjacency(r.mesh);
  EXPECT_EQ(adj.num_nonmanifold_facets, 0u) << what;
  const SurfaceCheck boundary = check_surface(extract_boundary(r.mesh, adj).surface);
  EXPECT_TRUE(boundary.is_closed_solid_boundary()) << what << ": " << boundary.first_problem();
  const double vs = enclosed_volume(surface), vt = total_volume(r.mesh);
  EXPECT_NEAR(vt, vs, rel_tol * std::abs(vs)) << what;
  EXPECT_NEAR(boundary.signed_volume, vs, rel_tol * std::abs(vs)) << what;
}

TEST(Tetrahedralize, CatalogPrimitivesKeepTheirExactVolume) {
  for (const auto& info : datasets::catalog()) {
    const auto model = datasets::make_model(info.name, 0);
    const auto r = kernels::tetrahedralize_surface(model.surface, {});
    expect_valid_solid_mesh(model.surface, r, 1e-12, info.name);
    EXPECT_NEAR(total_volume(r.mesh), model.exact_volume, 1e-12 * model.exact_volume) << info.name;
    EXPECT_GE(r.mesh.points.size(), model.surface.points.size());
  }
}

// On a CAD cylinder's long thin triangles TetGen's quality refinement left boundaries that the
// pipeline refuses (zero-area triangles from rounded midpoints of long edges; at other sizes,
// boundary triangles touching): at every size the mesh returned has a valid boundary (the
// surface split down to the target first, or the run repeated) and the exact volume.
TEST(Tetrahedralize, LongThinTrianglesGiveAValidBoundary) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  TriSurface huge = cyl;  // the same scaled by 1e4: other midpoints (review)
  for (Vec3& p : huge.points) p *= 1e4;
  struct Case {
    const TriSurface* surface;
    double h, quality;
  };
  std::vector<Case> cases;
  for (double h : {0.35, 0.3, 0.15}) cases.push_back({&cyl, h, 1.414});  // 0.3: a smaller bound; 0.35, 0.15: no q
  cases.push_back({&cyl, 0.2, 0});  // no quality refinement asked for
  cases.push_back({&huge, 2500, 1.414});  // TetGen's own splits gave no valid boundary at any bound
  for (const Case& c : cases) {
    kernels::TetrahedralizeParams p;
    p.target_edge = c.h;
    p.radius_edge_ratio = c.quality;
    const auto r = kernels::tetrahedralize_surface(*c.surface, p);
    const std::string what = "h = " + std::to_string(c.h) + ", " + r.switches;
    expect_valid_solid_mesh(*c.surface, r, 1e-12, what);
    const TriSurface b = extract_boundary(r.mesh, build_tet_adjacency(r.mesh)).surface;
    const SurfaceCheck check = check_surface(b);
    EXPECT_EQ(check.degenerate_triangles, 0u) << what;
    EXPECT_EQ(find_self_intersections(b).count, 0u) << what;
    EXPECT_EQ(r.quality_dropped, c.quality > 0 && r.switches.find('q') == std::string::npos) << what;
    if (r.retry_reason.empty()) {  // the first run kept: quality as asked, the surface split
      EXPECT_EQ(r.switches.find('q') != std::string::npos, c.quality > 0) << what;
      // Kept as it is (Y) only where it was split down to the target first.
      EXPECT_EQ(r.switches.find('Y') != std::string::npos, r.split_surface) << what;
    }
  }
}

// A surface far coarser than the target is split down to it and kept as it is (Y), with the
// quality switch: TetGen's own splits of its long edges gave refused boundaries at every bound
// (h = 0.186: only the input's triangles kept, 92 tets) or ran away (a needle).
TEST(Tetrahedralize, CoarseSurfaceIsSplitDownToTheTarget) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  for (double h : {0.186, 0.25}) {
    kernels::TetrahedralizeParams p;
    p.target_edge = h;
    const auto r = kernels::tetrahedralize_surface(cyl, p);
    const std::string what = "h = " + std::to_string(h) + ", " + r.switches;
    expect_valid_solid_mesh(cyl, r, 1e-12, what);
    EXPECT_TRUE(r.split_surface) << what;
    EXPECT_TRUE(r.retry_reason.empty()) << what;
    EXPECT_NE(r.switches.find('q'), std::string::npos) << what;
    EXPECT_NE(r.switches.find('Y'), std::string::npos) << what;
    // About one tet per regular tet of the target edge and more (the bound is an upper one).
    EXPECT_GT(double(r.mesh.tets.size()), enclosed_volume(cyl) / (std::pow(h, 3) / (6 * std::sqrt(2.0)))) << what;
    // The boundary is the split surface: no edge above 1.3 x the target.
    const TriSurface b = extract_boundary(r.mesh, build_tet_adjacency(r.mesh)).surface;
    double longest = 0;
    for (const Tri& t : b.tris)
      for (int k = 0; k < 3; ++k) longest = std::max(longest, (b.points[t[k]] - b.points[t[(k + 1) % 3]]).norm());
    EXPECT_LE(longest, 1.3 * h) << what;
  }
  // Without the quality switch too: the split kept, at the first run.
  kernels::TetrahedralizeParams p;
  p.target_edge = 0.2;
  p.radius_edge_ratio = 0;
  const auto r = kernels::tetrahedralize_surface(cyl, p);
  expect_valid_solid_mesh(cyl, r, 1e-12, r.switches);
  EXPECT_TRUE(r.split_surface && r.retry_reason.empty()) << r.switches;
  EXPECT_EQ(r.switches.find('q'), std::string::npos) << r.switches;
  EXPECT_NE(r.switches.find('Y'), std::string::npos) << r.switches;
}

// A budget of tets is refused before TetGen runs, as a resource error.
TEST(Tetrahedralize, TetBudgetIsCheckedFirst) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  kernels::TetrahedralizeParams p;
  p.target_edge = 0.25;  // about 9.3 / (0.25^3 / 8.49) = 5.1 k tets
  p.max_tets = 4'000;
  EXPECT_THROW(kernels::tetrahedralize_surface(cyl, p), ResourceError);
  p.max_tets = 6'000;
  EXPECT_GT(kernels::tetrahedralize_surface(cyl, p).mesh.tets.size(), 4'000u);
}

// The default target edge (the surface's average) under a cap: the hex size a pipeline asks for.
TEST(Tetrahedralize, DefaultTargetEdgeIsCapped) {
  const TriSurface cyl = test::cad_cylinder(24, 1, 3);
  const double average = average_edge_length(cyl);
  EXPECT_GT(average, 1.5);  // the CAD triangulation's long triangles
  kernels::TetrahedralizeParams p;
  p.radius_edge_ratio = 0;  // the volume bound alone: the sizes compare directly
  EXPECT_DOUBLE_EQ(kernels::tetrahedralize_surface(cyl, p).target_edge, average);
  p.max_default_edge = 0.3;
  const auto capped = kernels::tetrahedralize_surface(cyl, p);
  EXPECT_DOUBLE_EQ(capped.target_edge, 0.3);
  EXPECT_GT(capped.mesh.tets.size(), 9.3 / (std::pow(0.3, 3) / (6 * std::sqrt(2.0))) / 2);
  p.max_default_edge = 10;  // above the average: no effect
  EXPECT_DOUBLE_EQ(kernels::tetrahedralize_surface(cyl, p).target_edge, average);
  p.target_edge = 0.5;  // an explicit target ignores the cap
  p.max_default_edge = 0.3;
  EXPECT_DOUBLE_EQ(kernels::tetrahedralize_surface(cyl, p).target_edge, 0.5);
}

TEST(Tetrahedralize, FinerTargetGivesMoreTets) {
  const auto model = datasets::make_model("box", 0.5);
  kernels::TetrahedralizeParams coarse, fine;
  coarse.target_edge = 0.5;
  fine.target_edge = 0.125;
  const auto a = kernels::tetrahedralize_surface(model.surface, coarse);
  const auto b = kernels::tetrahedralize_surface(model.surface, fine);
  EXPECT_GT(b.mesh.tets.size(), 8 * a.mesh.tets.size() / 2);
  // Volume bound: TetGen honours it on average and nearly everywhere (it does not split
  // tets whose refinement would violate the boundary), so check the mean and a loose max.
  const double vmax = std::pow(0.125, 3) / (6 * std::sqrt(2.0));
  EXPECT_LE(total_volume(b.mesh) / double(b.mesh.num_tets()), vmax);
  for (TetId t = 0; t < b.mesh.num_tets(); ++t) EXPECT_LE(b.mesh.volume(t), 1.5 * vmax);
  expect_valid_solid_mesh(model.surface, b, 1e-12, "fine box");
}

// The quality refinement runs under a cap on Steiner points (TetGen ran away for minutes on the
// gear's surface at one size); a normal run stays far below it, so the cap changes nothing there.
TEST(Tetrahedralize, QualityRefinementRunsUnderACapThatNormalRunsNeverReach) {
  for (const char* name : {"box", "cylinder", "gear"}) {
    const auto model = datasets::make_model(name, 0.15);
    kernels::TetrahedralizeParams p;
    p.target_edge = 0.15;
    const auto r = kernels::tetrahedralize_surface(model.surface, p);
    ASSERT_GT(r.steiner_cap, 0u) << name;
    EXPECT_NE(r.switches.find("S" + std::to_string(r.steiner_cap)), std::string::npos) << r.switches;
    EXPECT_LT(r.steiner_points, r.steiner_cap / 2) << name;
    p.radius_edge_ratio = 0;  // no quality refinement: no cap
    EXPECT_EQ(kernels::tetrahedralize_surface(model.surface, p).steiner_cap, 0u) << name;
  }
}

TEST(Tetrahedralize, RejectsOpenSurfaces) {
  auto model = datasets::make_model("box", 0.5);
  model.surface.tris.pop_back();
  EXPECT_THROW(
      {
        try {
          kernels::tetrahedralize_surface(model.surface, {});
        } catch (const GeometryError& e) {
          EXPECT_NE(std::string(e.what()).find("open"), std::string::npos) << e.what();
          throw;
        }
      },
      GeometryError);
}

TEST(Tetrahedralize, RejectsInwardOrientedSurfaces) {
  auto model = datasets::make_model("box", 0.5);
  flip_orientation(model.surface);
  EXPECT_THROW(kernels::tetrahedralize_surface(model.surface, {}), GeometryError);
}

TEST(Tetrahedralize, RejectsSelfIntersectingSurfaces) {
  // Two boxes overlapping in space, as one surface: closed, manifold, oriented, but not a solid.
  auto a = datasets::make_model("box", 0.5);
  const auto b = datasets::make_model("box", 0.5);
  const index_t o = a.surface.num_vertices();
  for (const Vec3& p : b.surface.points) a.surface.points.push_back(p + Vec3(0.6, 0.3, 0.2));
  for (Tri t : b.surface.tris) a.surface.tris.push_back({t[0] + o, t[1] + o, t[2] + o});
  EXPECT_THROW(kernels::tetrahedralize_surface(a.surface, {}), GeometryError);
}

TEST(Tetrahedralize, RefusesSizesThatWouldExplode) {
  kernels::TetrahedralizeParams p;
  p.target_edge = 1e-5;
  EXPECT_THROW(kernels::tetrahedralize_surface(datasets::make_model("box", 0.5).surface, p), GeometryError);
}

TEST(Tetrahedralize, RejectsHugeCoordinates) {
  auto model = datasets::make_model("box", 0.5);
  model.surface.points[3].x() = 1e120;
  try {
    kernels::tetrahedralize_surface(model.surface, {});
    ADD_FAILURE() << "no error";
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("1e100"), std::string::npos) << e.what();
  }
}

TEST(Tetrahedralize, RejectsEmptySurfaces) { EXPECT_THROW(kernels::tetrahedralize_surface({}, {}), GeometryError); }

// The paper's "tet input" on the public models: volume equals the enclosed volume.
class SharedModel : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedModel, VolumeEqualsEnclosedVolume) {
  const auto dir = test::shared_datasets_dir();
  if (!dir) GTEST_SKIP() << "../shared/datasets is absent";
  const auto path = *dir / (GetParam() + ".off");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const TriSurface s = io::read_off(path);
  // A target edge of 4x the surface's and no quality refinement keep the suite fast (the
  // defaults give millions of tets on david); the volume identity does not depend on them,
  // the boundary handling is the same.
  kernels::TetrahedralizeParams params;
  params.target_edge = 4 * average_edge_length(s);
  params.radius_edge_ratio = 0;
  const auto r = kernels::tetrahedralize_surface(s, params);
  expect_valid_solid_mesh(s, r, 1e-9, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Datasets, SharedModel,
                         ::testing::Values("fandisk", "rockerarm", "gear", "master_cylinder", "grayloc", "cylinder",
                                           "fertility", "bunny", "bone", "skull", "pig", "david"));

}  // namespace
}  // namespace hexflow
