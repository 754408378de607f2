#include <gtest/gtest.h>

#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/surface_shells.h"
#include "support/surface_join.h"

namespace hexflow {
namespace {

// The catalog box ([0,2]x[0,1]x[0,1], outward), scaled and moved; `inward` flips it.
TriSurface box(double scale, const Vec3& offset, bool inward = false) {
  TriSurface s = datasets::make_model("box", 0.5).surface;
  for (Vec3& p : s.points) p = scale * p + offset;
  if (inward)
    for (Tri& t : s.tris) std::swap(t[1], t[2]);
  return s;
}

TriSurface join(const TriSurface& a, const TriSurface& b) { return test::join_surfaces(a, b); }

TEST(SurfaceShells, OneOutwardShellIsASolidWithoutCavities) {
  const TriSurface s = box(1, Vec3::Zero());
  const SurfaceShells r = analyze_shells(s);
  EXPECT_EQ(r.count, 1u);
  EXPECT_TRUE(r.problem.empty()) << r.problem;
  EXPECT_TRUE(r.cavity_points.empty());
  EXPECT_NEAR(winding_number(s, Vec3(1, 0.5, 0.5)), 1, 1e-9);
  EXPECT_NEAR(winding_number(s, Vec3(3, 0.5, 0.5)), 0, 1e-9);
}

TEST(SurfaceShells, AnInwardInnerShellIsACavityWithAPointInItsVoid) {
  const TriSurface s = join(box(3, Vec3::Zero()), box(1, Vec3(2, 1, 1), /*inward=*/true));
  const SurfaceShells r = analyze_shells(s);
  EXPECT_EQ(r.count, 2u);
  EXPECT_TRUE(r.problem.empty()) << r.problem;
  ASSERT_EQ(r.cavity_points.size(), 1u);
  const Vec3 p = r.cavity_points[0];
  EXPECT_TRUE(p.x() > 2 && p.x() < 4 && p.y() > 1 && p.y() < 2 && p.z() > 1 && p.z() < 2) << p.transpose();
  EXPECT_NEAR(winding_number(s, p), 0, 1e-9);
}

TEST(SurfaceShells, DisjointPartsAreTwoSolids) {
  const SurfaceShells r = analyze_shells(join(box(1, Vec3::Zero()), box(1, Vec3(5, 0, 0))));
  EXPECT_EQ(r.count, 2u);
  EXPECT_TRUE(r.problem.empty()) << r.problem;
  EXPECT_TRUE(r.cavity_points.empty());
}

TEST(SurfaceShells, ShellsThatNestIntoNoSolidAreNamed) {
  // Both outward: inside the inner shell the surface winds twice.
  EXPECT_NE(analyze_shells(join(box(3, Vec3::Zero()), box(1, Vec3(2, 1, 1)))).problem.find("winds 2 times"),
            std::string::npos);
  // An inward shell on its own, or beside a solid: it winds -1 around all space outside it.
  EXPECT_FALSE(analyze_shells(box(1, Vec3::Zero(), true)).problem.empty());
  EXPECT_FALSE(analyze_shells(join(box(1, Vec3::Zero()), box(1, Vec3(5, 0, 0), true))).problem.empty());
}

}  // namespace
}  // namespace hexflow
