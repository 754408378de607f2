#include <gtest/gtest.h>

#include "hexflow/engine/surface_flips.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow {
namespace {

// The unit corner tet as a closed surface, its edge 0-1 split by collinear points on one side
// only and closed by zero-area triangles (what collinear grid seeds give a restricted Delaunay).
TriSurface corner_tet_with_split_edge(int splits) {
  TriSurface s;
  s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  s.tris = {{0, 2, 1}, {0, 3, 2}, {1, 2, 3}};
  std::vector<index_t> chain = {0};
  for (int k = 1; k <= splits; ++k) {
    chain.push_back(s.num_vertices());
    s.points.emplace_back(double(k) / (splits + 1), 0, 0);
  }
  chain.push_back(1);
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) s.tris.push_back({chain[k], chain[k + 1], 3});  // face 0-1-3
  // Zero-area fan from 0 closing 0-1 against face 0-2-1: (0, 1, m_last), (0, m_last, m_prev)...
  for (std::size_t k = chain.size() - 1; k >= 2; --k) s.tris.push_back({0, chain[k], chain[k - 1]});
  return s;
}

TEST(SurfaceFlips, CollinearSplitsBecomeValidTriangles) {
  for (int splits : {1, 2, 5}) {
    TriSurface s = corner_tet_with_split_edge(splits);
    const SurfaceCheck before = check_surface(s);
    ASSERT_TRUE(before.closed() && before.manifold() && before.oriented()) << before.first_problem();
    ASSERT_EQ(before.degenerate_triangles, std::size_t(splits)) << splits;
    const std::size_t flips = flip_degenerate_triangles(s.points, s.tris);
    EXPECT_EQ(flips, std::size_t(splits)) << splits;
    const SurfaceCheck after = check_surface(s);
    EXPECT_TRUE(after.is_closed_solid_boundary()) << splits << ": " << after.first_problem();
    EXPECT_NEAR(after.signed_volume, 1.0 / 6.0, 1e-15) << splits;  // the same solid
    EXPECT_NEAR(after.area, before.area, 1e-14) << splits;
    EXPECT_EQ(s.tris.size(), std::size_t(4 + 2 * splits));
  }
}

TEST(SurfaceFlips, NothingToDoLeavesTheSurfaceAlone) {
  TriSurface s = corner_tet_with_split_edge(0);
  const auto tris = s.tris;
  EXPECT_EQ(flip_degenerate_triangles(s.points, s.tris), 0u);
  EXPECT_TRUE(s.tris == tris);
}

TEST(SurfaceFlips, AFlipThatWouldDuplicateAnEdgeIsSkipped) {
  // A tet whose face 0-1-2 is flat (2 between 0 and 1): flipping edge 0-1 would create edge
  // 2-3, which the tet already has. The flip is refused and the flat triangle stays, for the
  // caller's surface check to report.
  TriSurface s;
  s.points = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 1)};
  s.tris = {{0, 1, 2}, {1, 0, 3}, {2, 1, 3}, {0, 2, 3}};
  const std::size_t flips = flip_degenerate_triangles(s.points, s.tris);
  EXPECT_EQ(flips, 0u);
  EXPECT_EQ(check_surface(s).degenerate_triangles, 1u);
}

}  // namespace
}  // namespace hexflow
