// The refinement's incremental Hausdorff trackers against brute force (kernels' detail).
#include <gtest/gtest.h>

#include "remesh/refinement_distances.h"
#include "remesh_test_support.h"

namespace hexflow {
namespace {

using kernels::detail::SampleToBorder;

// Two triangles covering the unit square at height z, split at x = x0..x1.
void add_strip(std::vector<Vec3>& pts, std::vector<Tri>& tris, double x0, double x1, double z) {
  const auto b = static_cast<index_t>(pts.size());
  pts.insert(pts.end(), {Vec3(x0, 0, z), Vec3(x1, 0, z), Vec3(x1, 1, z), Vec3(x0, 1, z)});
  tris.push_back({b, index_t(b + 1), index_t(b + 2)});
  tris.push_back({b, index_t(b + 2), index_t(b + 3)});
}

std::vector<Vec3> grid_samples() {
  std::vector<Vec3> s;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) s.emplace_back(0.05 * i, 0.05 * j, 0.0);
  return s;
}

TEST(SampleToBorder, ExactMaxMeasuresOnlyTheBoundsThatCouldWin) {
  const std::vector<Vec3> samples = grid_samples();
  const double eps = 0.1;
  std::vector<Vec3> pts;
  std::vector<Tri> tris;
  add_strip(pts, tris, 0.0, 0.5, 0.05);   // left half, kept by the second round
  add_strip(pts, tris, 0.5, 1.0, 0.06);   // right half, replaced
  SampleToBorder t(samples);
  t.update(tris, TriangleBvh(pts, tris), eps);
  EXPECT_DOUBLE_EQ(t.max(), 0.06);

  // Round 2: the right half moves down to 0.02 and a closer strip (0.01) covers the left half;
  // the left samples keep their bound 0.05 (their triangle survives), the right ones are
  // measured (0.02). The kept bounds exceed the measured max, so they are measured again.
  std::vector<Tri> next = {tris[0], tris[1]};
  add_strip(pts, next, 0.5, 1.0, 0.02);
  add_strip(pts, next, 0.0, 0.5, 0.01);
  const TriangleBvh tree(pts, next);
  t.update(next, tree, eps);
  EXPECT_DOUBLE_EQ(t.max(), 0.05);  // upper bounds only
  const double exact = t.exact_max(next, tree);
  EXPECT_NEAR(exact, test::brute_max_distance(samples, pts, next), 1e-15);
  EXPECT_NEAR(exact, 0.02, 1e-15);
  for (std::size_t i = 0; i < samples.size(); ++i)
    EXPECT_NEAR(t.bound()[i], test::brute_max_distance({samples[i]}, pts, next), 1e-15) << i;
  // The bounds stay valid for a later round: dropping the close left strip re-measures them.
  std::vector<Tri> third(next.begin(), next.begin() + 4);
  const TriangleBvh tree3(pts, third);
  t.update(third, tree3, eps);
  EXPECT_NEAR(t.exact_max(third, tree3), test::brute_max_distance(samples, pts, third), 1e-15);
}

TEST(SampleToBorder, ExactMaxOfAFreshUpdateIsItsMax) {
  const std::vector<Vec3> samples = grid_samples();
  std::vector<Vec3> pts;
  std::vector<Tri> tris;
  add_strip(pts, tris, 0.0, 1.0, 0.3);
  SampleToBorder t(samples);
  const TriangleBvh tree(pts, tris);
  t.update(tris, tree, 0.1);
  EXPECT_DOUBLE_EQ(t.exact_max(tris, tree), t.max());
  EXPECT_NEAR(t.max(), 0.3, 1e-15);
}

}  // namespace
}  // namespace hexflow
