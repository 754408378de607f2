#include <gtest/gtest.h>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow {
namespace {

class CatalogModel : public ::testing::TestWithParam<std::string> {};

TEST_P(CatalogModel, IsAClosedSolidWithItsExactVolumeAndAreaAtTwoSizes) {
  const auto& name = GetParam();
  for (double factor : {1.0, 0.5}) {
    double size = 0;
    for (const auto& m : datasets::catalog())
      if (m.name == name) size = m.default_size * factor;
    const auto model = datasets::make_model(name, size);
    const SurfaceCheck c = check_surface(model.surface);
    EXPECT_TRUE(c.is_closed_solid_boundary()) << name << ": " << c.first_problem();
    EXPECT_EQ(c.components, 1u) << name;
    EXPECT_EQ(c.unreferenced_vertices, 0u) << name;
    EXPECT_EQ(find_self_intersections(model.surface).count, 0u) << name;
    EXPECT_NEAR(c.signed_volume, model.exact_volume, 1e-9 * model.exact_volume) << name;
    EXPECT_NEAR(c.area, model.exact_area, 1e-9 * model.exact_area) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(All, CatalogModel, ::testing::Values("box", "lblock", "holed_box", "cylinder", "tube"));

TEST(Catalog, UnknownModelIsAUsageError) { EXPECT_THROW(datasets::make_model("teapot", 0), Error); }

TEST(Catalog, GenerationIsDeterministic) {
  const auto a = datasets::make_model("tube", 0.15), b = datasets::make_model("tube", 0.15);
  EXPECT_EQ(a.surface.tris, b.surface.tris);
  EXPECT_EQ(a.surface.points, b.surface.points);
}

}  // namespace
}  // namespace hexflow
