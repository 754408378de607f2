// The CSG parts: valid surfaces, volumes against their closed forms, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <oneapi/tbb/global_control.h>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/csg_parts.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow {
namespace {

class CsgPart : public ::testing::TestWithParam<std::string> {};

TEST_P(CsgPart, SurfaceBoundsOneSolidWithinAFewPercentOfTheCsgVolume) {
  const auto& name = GetParam();
  const datasets::CsgPartInfo* info = datasets::find_csg_part(name);
  ASSERT_NE(info, nullptr);
  const datasets::CsgSurface s = datasets::make_csg_surface(name, 0);
  const SurfaceCheck c = check_surface(s.surface);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << name << ": " << c.first_problem();
  EXPECT_EQ(c.components, 1u) << name;
  EXPECT_EQ(c.unreferenced_vertices, 0u) << name;
  EXPECT_EQ(find_self_intersections(s.surface).count, 0u) << name;
  EXPECT_GT(c.signed_volume, 0) << name;
  EXPECT_DOUBLE_EQ(s.voxel, info->voxel_for(info->default_size));
  // Volume-to-mesh chamfers sharp edges at the voxel scale (the error falls as voxel^2: bracket
  // 8.9%, 2.3%, 0.5% at voxels 0.1, 0.05, 0.025); at the default sizes it is under 4%.
  const double reference = info->volume_at(s.voxel);
  EXPECT_NEAR(c.signed_volume, reference, 0.04 * reference) << name;
  // The same through the catalog.
  const datasets::ModelSurface m = datasets::make_model(name, 0);
  EXPECT_EQ(m.surface.tris, s.surface.tris) << name;
  EXPECT_DOUBLE_EQ(m.reference_volume, reference);
  EXPECT_TRUE(std::isnan(m.exact_volume));
}

INSTANTIATE_TEST_SUITE_P(All, CsgPart,
                         ::testing::Values("bracket", "flange", "gear", "elbow", "thin_wall", "engine_block"));

TEST(CsgParts, AreInTheCatalogButNotAmongThePrimitives) {
  ASSERT_EQ(datasets::csg_parts().size(), 6u);
  EXPECT_EQ(datasets::all_models().size(), datasets::catalog().size() + 6);
  for (const auto& p : datasets::csg_parts()) {
    for (const auto& m : datasets::catalog()) EXPECT_NE(m.name, p.name);
    EXPECT_GT(p.volume, 0);
    EXPECT_LE(p.default_size, p.max_voxel * 1.0000001) << p.name;
  }
  EXPECT_EQ(datasets::default_model(), "lblock");
  EXPECT_THROW(datasets::make_csg_surface("teapot", 0), UsageError);
}

// The closed forms written next to each construction against a numerical integration of the
// CSG distance itself (and, for the engine block, the stored numerical values).
TEST(CsgParts, ClosedFormVolumesMatchTheIntegratedDistance) {
  for (const auto& p : datasets::csg_parts()) {
    const double v = datasets::integrate_csg_volume(p.name, 0.025);
    // The integration error is about 1e-4 except for the 0.08 walls of thin_wall (3e-3 at this
    // cell); a wrong closed form is off by more than 1%.
    EXPECT_NEAR(v, p.volume, 4e-3 * p.volume) << p.name;
    if (p.coarse_volume == p.coarse_volume) {  // two levels of detail
      const double coarse = datasets::integrate_csg_volume(p.name, 0.025, 2 * p.detail_voxel);
      EXPECT_NEAR(coarse, p.coarse_volume, 1e-3 * p.coarse_volume) << p.name;
      EXPECT_GT(coarse, v);  // the detail removes material
    }
  }
}

TEST(CsgParts, FinerVoxelsConvergeToTheCsgVolume) {
  const auto* info = datasets::find_csg_part("bracket");
  const double coarse = check_surface(datasets::make_csg_surface("bracket", 0.06).surface).signed_volume;
  const double fine = check_surface(datasets::make_csg_surface("bracket", 0.03).surface).signed_volume;
  EXPECT_LT(std::abs(fine - info->volume), 0.5 * std::abs(coarse - info->volume));
}

TEST(CsgParts, EngineBlockDropsItsSmallHolesOnlyAtCoarseVoxels) {
  const auto* info = datasets::find_csg_part("engine_block");
  const auto fine = datasets::make_csg_surface("engine_block", 0.1);
  const auto coarse = datasets::make_csg_surface("engine_block", 0.15);
  // The blind bolt holes keep the genus, the two through channels add a handle each: the Euler
  // characteristic V - E + F = 2 - 2g drops by 4 with the detail.
  auto euler = [](const TriSurface& s) {
    const SurfaceCheck c = check_surface(s);
    return static_cast<long>(s.points.size()) - static_cast<long>(c.num_edges) + static_cast<long>(s.tris.size());
  };
  EXPECT_EQ(euler(coarse.surface) - euler(fine.surface), 4);  // two more handles with the channels
  EXPECT_NEAR(check_surface(coarse.surface).signed_volume, info->coarse_volume, 0.04 * info->coarse_volume);
  EXPECT_EQ(coarse.adaptivity, 0.0);
  const auto coarser = datasets::make_csg_surface("engine_block", 0.36);
  EXPECT_DOUBLE_EQ(coarser.voxel, info->max_voxel);
  EXPECT_GT(coarser.adaptivity, 0.0);
  EXPECT_LT(coarser.surface.tris.size(), datasets::make_csg_surface("engine_block", 0.18).surface.tris.size());
}

TEST(CsgParts, SameSurfaceTwiceAndAtOneOrTwoThreads) {
  for (const char* name : {"gear", "engine_block"}) {
    const double size = std::string(name) == "gear" ? 0.06 : 0.12;
    datasets::CsgSurface one, two;
    {
      oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
      one = datasets::make_csg_surface(name, size);
    }
    {
      oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
      two = datasets::make_csg_surface(name, size);
    }
    const datasets::CsgSurface again = datasets::make_csg_surface(name, size);
    EXPECT_EQ(one.surface.points, two.surface.points) << name;
    EXPECT_EQ(one.surface.tris, two.surface.tris) << name;
    EXPECT_EQ(again.surface.points, two.surface.points) << name;
    EXPECT_EQ(again.surface.tris, two.surface.tris) << name;
  }
}

}  // namespace
}  // namespace hexflow
