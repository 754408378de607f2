#include <gtest/gtest.h>

#include <algorithm>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow {
namespace {

class GridBoundary : public ::testing::TestWithParam<datasets::CubeSplit> {};

TEST_P(GridBoundary, HasTheExactTriangleCountAndIsAClosedOrientedManifold) {
  const index_t nx = 4, ny = 5, nz = 3;
  const double h = 0.5;
  const TetMesh m = datasets::make_structured_grid(nx, ny, nz, h, Vec3(-1, 2, 0.5), GetParam());
  const BoundarySurface b = extract_boundary(m, build_tet_adjacency(m));
  // Two triangles per boundary square.
  EXPECT_EQ(b.surface.tris.size(), 4u * (nx * ny + ny * nz + nx * nz));
  // All grid nodes on the box surface, and no others.
  const std::size_t all = std::size_t{nx + 1} * (ny + 1) * (nz + 1), inner = std::size_t{nx - 1} * (ny - 1) * (nz - 1);
  EXPECT_EQ(b.surface.points.size(), all - inner);
  const SurfaceCheck c = check_surface(b.surface);
  EXPECT_TRUE(c.closed());
  EXPECT_TRUE(c.manifold());
  EXPECT_TRUE(c.oriented());
  EXPECT_EQ(c.components, 1u);
  EXPECT_EQ(c.degenerate_triangles, 0u);
  EXPECT_NEAR(c.signed_volume, nx * ny * nz * h * h * h, 1e-12);
  EXPECT_NEAR(c.area, 2 * h * h * (nx * ny + ny * nz + nx * nz), 1e-12);
  for (std::size_t v = 0; v < b.volume_vertex.size(); ++v) EXPECT_EQ(b.surface.points[v], m.points[b.volume_vertex[v]]);
}

INSTANTIATE_TEST_SUITE_P(Splits, GridBoundary,
                         ::testing::Values(datasets::CubeSplit::Kuhn6, datasets::CubeSplit::Alternating5));

TriSurface unit_tet_surface() {
  TriSurface s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.tris = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return s;
}

TEST(SurfaceCheck, ClosedTetSurface) {
  const SurfaceCheck c = check_surface(unit_tet_surface());
  EXPECT_TRUE(c.is_closed_solid_boundary());
  EXPECT_NEAR(c.signed_volume, 1.0 / 6, 1e-15);
  EXPECT_EQ(c.first_problem(), "");
}

TEST(SurfaceCheck, DetectsHoles) {
  TriSurface s = unit_tet_surface();
  s.tris.pop_back();
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.border_edges, 3u);
  EXPECT_FALSE(c.closed());
  EXPECT_NE(c.first_problem().find("open"), std::string::npos);
  // The removed triangle's smallest edge, named in the message.
  const Tri gone = unit_tet_surface().tris.back();
  std::array<index_t, 3> v = gone;
  std::sort(v.begin(), v.end());
  EXPECT_EQ(c.first_border_edge, (std::array<index_t, 2>{v[0], v[1]}));
  EXPECT_NE(c.first_problem().find("between vertices " + std::to_string(v[0]) + " and " + std::to_string(v[1])),
            std::string::npos)
      << c.first_problem();
}

TEST(SurfaceCheck, DetectsMisorientedTriangle) {
  TriSurface s = unit_tet_surface();
  std::swap(s.tris[3][1], s.tris[3][2]);
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.misoriented_edges, 3u);
  EXPECT_NE(c.first_misoriented_edge[0], kInvalid);
  EXPECT_TRUE(c.closed());
  EXPECT_FALSE(c.is_closed_solid_boundary());
}

TEST(SurfaceCheck, DetectsNonManifoldEdgeAndVertex) {
  // Two tets glued along an edge: the edge has 4 triangles, the shared vertices are pinched.
  TriSurface s = unit_tet_surface();
  const index_t o = 4;
  for (const Vec3& p : unit_tet_surface().points) s.points.push_back(Vec3(-p.x(), -p.y(), p.z()));
  // Mirror in x and y is a rotation by pi about z: orientation is kept.
  for (Tri t : unit_tet_surface().tris) s.tris.push_back({t[0] + o, t[1] + o, t[2] + o});
  // Glue: vertex 4 -> 0 and 7 -> 3 (both on the z axis), so the edge 0-3 is shared.
  for (Tri& t : s.tris)
    for (index_t& v : t) v = v == 4 ? 0 : v == 7 ? 3 : v;
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.nonmanifold_edges, 1u);
  EXPECT_EQ(c.first_nonmanifold_edge, (std::array<index_t, 2>{0, 3}));
  EXPECT_FALSE(c.manifold());
  // Two tets sharing one vertex only: a pinched vertex, every edge manifold.
  TriSurface p = unit_tet_surface();
  for (const Vec3& q : unit_tet_surface().points) p.points.push_back(-q);
  for (Tri t : unit_tet_surface().tris) p.tris.push_back({t[0] + o, t[2] + o, t[1] + o});  // point reflection flips
  for (Tri& t : p.tris)
    for (index_t& v : t) v = v == 4 ? 0 : v;
  const SurfaceCheck cp = check_surface(p);
  EXPECT_EQ(cp.nonmanifold_edges, 0u);
  EXPECT_EQ(cp.nonmanifold_vertices, 1u);
  EXPECT_EQ(cp.first_nonmanifold_vertex, 0u);
  EXPECT_NE(cp.first_problem().find("the first vertex 0"), std::string::npos) << cp.first_problem();
  EXPECT_TRUE(cp.closed());
  EXPECT_FALSE(cp.manifold());
}

TEST(SurfaceCheck, DegenerateAndDuplicateTriangles) {
  TriSurface s = unit_tet_surface();
  s.points.push_back({0.5, 0.5, 0});  // on the edge 1-2
  s.tris.push_back({1, 4, 2});
  s.tris.push_back({0, 2, 1});
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(c.degenerate_triangles, 1u);
  EXPECT_EQ(c.duplicate_triangles, 1u);
  EXPECT_EQ(c.first_degenerate_triangle, 4u);
  EXPECT_EQ(c.first_duplicate_triangle, 5u);  // the copy of triangle 0 or of one sharing its vertices
  EXPECT_EQ(check_surface(unit_tet_surface()).first_duplicate_triangle, kInvalid);
}

TEST(SurfaceCheck, FlipNegatesTheVolume) {
  TriSurface s = unit_tet_surface();
  flip_orientation(s);
  EXPECT_NEAR(enclosed_volume(s), -1.0 / 6, 1e-15);
  EXPECT_TRUE(check_surface(s).oriented());
}

// Far from the origin the cones from it are ~1e18 each: their sum lost a volume of 2 in the
// rounding (a box at 1e6 came out inverted); from the box's centre the volume is exact.
TEST(SurfaceCheck, EnclosedVolumeFarFromTheOrigin) {
  TriSurface s = datasets::make_model("box", 0.1).surface;  // [0,2]x[0,1]x[0,1]
  EXPECT_NEAR(enclosed_volume(s), 2.0, 1e-12);
  for (Vec3& p : s.points) p += Vec3(1e6, -1e6, 1e6);
  EXPECT_NEAR(enclosed_volume(s), 2.0, 1e-6);
  EXPECT_NEAR(check_surface(s).signed_volume, 2.0, 1e-6);
}

}  // namespace
}  // namespace hexflow
