// The default hex size of a surface input: its own edges for a scan-like surface, half the
// volume / area ratio for a CAD export's long triangles, coarsened to a tet budget.
#include <gtest/gtest.h>

#include <cmath>

#include "hexflow/datasets/catalog.h"
#include "hexflow/graph/default_size.h"
#include "support/box_surface.h"
#include "support/cad_cylinder.h"

namespace hexflow {
namespace {

TEST(CoarseSurfaceDefaultSize, BoxOfTwelveTrianglesGetsHalfItsVolumeToArea) {
  // 2 x 1 x 1: volume 2, area 10; thickness 0.2, size 0.1 (20 x 10 x 10 hexes).
  const auto d = graph::coarse_surface_default_size(test::box_surface(Vec3(0, 0, 0), Vec3(2, 1, 1)));
  EXPECT_DOUBLE_EQ(d.thickness, 0.2);
  EXPECT_DOUBLE_EQ(d.size, 0.1);
  EXPECT_FALSE(d.tet_budget_bound);
  EXPECT_GT(d.average_edge, 1.0);
}

TEST(CoarseSurfaceDefaultSize, CadCylinderGetsAQuarterOfItsRadiusOrSo) {
  // Radius 1, length 3: volume 3 pi, area 8 pi (a 24-gon: a little less of both).
  const auto d = graph::coarse_surface_default_size(test::cad_cylinder(24, 1, 3));
  EXPECT_NEAR(d.thickness, 3.0 / 8, 0.01);
  EXPECT_DOUBLE_EQ(d.size, d.thickness / 2);
}

// Every catalog primitive at its default (triangles of about its size) keeps its own default.
TEST(CoarseSurfaceDefaultSize, FineSurfacesKeepTheirOwnEdges) {
  for (const auto& info : datasets::catalog()) {
    const auto m = datasets::make_model(info.name, 0);
    const auto d = graph::coarse_surface_default_size(m.surface);
    EXPECT_EQ(d.size, 0.0) << info.name << ": average edge " << d.average_edge << ", thickness " << d.thickness;
  }
}

TEST(CoarseSurfaceDefaultSize, LargeThinPlateIsCoarsenedToTheTetBudget) {
  // 100 x 100 x 1: thickness ~0.49, so 0.245 would need ~3e7 tets; the budget's size needs 1e6.
  const TriSurface plate = test::box_surface(Vec3(0, 0, 0), Vec3(100, 100, 1));
  const auto d = graph::coarse_surface_default_size(plate, 1e6);
  EXPECT_TRUE(d.tet_budget_bound);
  EXPECT_GT(d.size, d.thickness / 2);
  EXPECT_NEAR(graph::estimate_surface_tets(1e4, 2e4 + 400, d.size), 1e6, 1e-6 * 1e6);
  EXPECT_GT(graph::estimate_surface_tets(1e4, 2e4 + 400, d.thickness / 2), 2e7);
  // Without a budget, the thickness alone.
  EXPECT_DOUBLE_EQ(graph::coarse_surface_default_size(plate, 0).size, d.thickness / 2);
}

// A needle (the fuzzer's: a cube with one corner pulled 1.5e6 away) under the budget would get
// 12 x its thickness: no default resolves it, its own stands.
TEST(CoarseSurfaceDefaultSize, NeedleKeepsItsOwnDefault) {
  TriSurface needle = test::box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
  needle.points[3].y() = 1.5e6;
  const auto d = graph::coarse_surface_default_size(needle, 1e6);
  EXPECT_GT(d.average_edge, 1e5);
  EXPECT_EQ(d.size, 0.0) << "thickness " << d.thickness;
  EXPECT_GT(graph::coarse_surface_default_size(needle, 0).size, 0.0);  // unbudgeted: the thickness
}

TEST(CoarseSurfaceDefaultSize, SurfacesBoundingNoSolidGetNone) {
  TriSurface inward = test::box_surface(Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (Tri& t : inward.tris) std::swap(t[1], t[2]);
  EXPECT_EQ(graph::coarse_surface_default_size(inward).size, 0.0);
  EXPECT_EQ(graph::coarse_surface_default_size(TriSurface{}).size, 0.0);
}

}  // namespace
}  // namespace hexflow
