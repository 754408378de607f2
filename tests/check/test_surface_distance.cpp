// The boundary of a hex-dominant mesh as triangles (a quad against two triangles inside), and
// the sampled two-sided Hausdorff distance between surfaces against values known exactly.
#include <gtest/gtest.h>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/hexdom_boundary.h"
#include "hexflow/kernels/check/surface_distance.h"
#include "mixed_grid.h"
#include "support/box_surface.h"

namespace hexflow {
namespace {

using test::CubeFill;

TEST(HexDomBoundary, HexGridBoundaryIsItsQuadsFanned) {
  const HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  const TriSurface s = hexdom_boundary_surface(m);
  EXPECT_EQ(s.tris.size(), 24u * 4);
  EXPECT_EQ(s.points.size(), m.points.size() + 24);
  const SurfaceCheck c = check_surface(s);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << c.first_problem();
  EXPECT_NEAR(c.signed_volume, 8.0, 1e-12);
}

TEST(HexDomBoundary, AQuadAgainstTwoTrianglesIsInside) {
  // One corner cube in Kuhn tets, the other seven hexes: three inner quads face two triangles.
  const HexDomMesh m = test::make_mixed_grid(
      2, [](int i, int j, int k) { return i + j + k == 0 ? CubeFill::Tets : CubeFill::Hex; });
  const TriSurface s = hexdom_boundary_surface(m);
  EXPECT_EQ(s.tris.size(), 21u * 4 + 6);  // the mesh check's counts: 21 quads, 6 triangles
  const SurfaceCheck c = check_surface(s);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << c.first_problem();
  EXPECT_NEAR(c.signed_volume, 8.0, 1e-12);
}

TEST(SurfaceDistance, ShiftedCubeIsItsShiftAwayBothWays) {
  const TriSurface cube = hexdom_boundary_surface(test::make_mixed_grid(1, [](int, int, int) { return CubeFill::Hex; }));
  TriSurface shifted = cube;
  for (Vec3& p : shifted.points) p.x() += 0.1;
  const kernels::SurfaceDistances d = kernels::surface_distances(shifted, cube, 0.05);
  EXPECT_NEAR(d.to_reference, 0.1, 1e-12);
  EXPECT_NEAR(d.from_reference, 0.1, 1e-12);
  EXPECT_GT(d.samples, 6u * 4 * 10);
  EXPECT_EQ(d.samples, d.reference_samples);
  const kernels::SurfaceDistances self = kernels::surface_distances(cube, cube, 0.05);
  EXPECT_LT(self.to_reference, 1e-12);  // rounding of the barycentric samples
  EXPECT_LT(self.from_reference, 1e-12);
}

// A 1000 x 1 x 1 box of few triangles against a spacing of 0.01: at that spacing its long
// strips alone would take ~5e9 samples (the sampler refuses a triangle of 1e4+ subdivisions).
// The spacing is raised so that both take at most about the budget (here 2e5), and the distance
// of a copy is still exact.
TEST(SurfaceDistance, LongTrianglesRaiseTheSpacing) {
  const TriSurface bar = test::box_surface(Vec3(0, 0, 0), Vec3(1000, 1, 1));  // 12 triangles
  TriSurface up = bar;
  for (Vec3& p : up.points) p.z() += 0.25;
  const kernels::SurfaceDistances d = kernels::surface_distances(up, bar, 0.01, 2e5);
  EXPECT_GT(d.spacing, 0.01);
  EXPECT_LE(d.samples + d.reference_samples, std::size_t{250'000});
  EXPECT_NEAR(d.to_reference, 0.25, 1e-12);
  EXPECT_NEAR(d.from_reference, 0.25, 1e-12);
}

TEST(SurfaceDistance, AScaledCopyIsFartherOneWayThanTheOther) {
  // [0,2] x [0,1]^2 against [0,1]^3: the long box's far end is 1 away from the cube; the cube's
  // face x = 1 lies inside the long box, its centre 0.5 from the long box's sides, and the rest
  // of the cube lies on the long box's surface.
  const TriSurface cube = hexdom_boundary_surface(test::make_mixed_grid(1, [](int, int, int) { return CubeFill::Hex; }));
  TriSurface longer = cube;
  for (Vec3& p : longer.points) p.x() *= 2;
  const kernels::SurfaceDistances d = kernels::surface_distances(longer, cube, 0.05);
  EXPECT_NEAR(d.to_reference, 1.0, 1e-12);
  EXPECT_NEAR(d.from_reference, 0.5, 1e-12);
}

TEST(SurfaceDistance, BadSpacingOrEmptySurfaceIsAnError) {
  const TriSurface cube = hexdom_boundary_surface(test::make_mixed_grid(1, [](int, int, int) { return CubeFill::Hex; }));
  EXPECT_THROW(kernels::surface_distances(cube, cube, 0.0), UsageError);
  EXPECT_THROW(kernels::surface_distances(cube, TriSurface{}, 0.1), GeometryError);
}

}  // namespace
}  // namespace hexflow
