// Each violation of the mesh check, on the smallest mesh that shows it.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "hexflow/kernels/check/mesh_check.h"
#include "mixed_grid.h"

namespace hexflow {
namespace {

using kernels::check_hexdom;
using kernels::Violation;
using test::CubeFill;

std::size_t count(const kernels::MeshCheckResult& r, Violation v) { return r.violations[static_cast<std::size_t>(v)].count; }

HexDomMesh unit_cube(CubeFill f = CubeFill::Hex) { return test::make_mixed_grid(1, [f](int, int, int) { return f; }); }

TEST(CheckRules, InvertedHexIsNonPositiveEverywhere) {
  HexDomMesh m = unit_cube();
  Hex& h = m.hexes[0];
  std::swap_ranges(h.begin(), h.begin() + 4, h.begin() + 4);  // top and bottom exchanged
  const auto r = check_hexdom(m);
  EXPECT_EQ(count(r, Violation::NonPositiveCell), 1u);
  EXPECT_EQ(count(r, Violation::InvertedCorner), 1u);
  EXPECT_EQ(r.violation_count(), 2u) << r.summary();
  EXPECT_NE(r.summary().find("hexahedron 0"), std::string::npos) << r.summary();
}

TEST(CheckRules, OneInvertedCornerOfAPositiveHex) {
  HexDomMesh m = unit_cube();
  m.points[m.hexes[0][0]] = Vec3(0.8, 0.8, 0.8);  // corner 0 pushed past the plane of 1, 3, 4
  ASSERT_GT(cell_volume(CellType::Hex, m.points, m.cell(CellType::Hex, 0)), 0.0);
  const auto r = check_hexdom(m);
  EXPECT_EQ(count(r, Violation::InvertedCorner), 1u) << r.summary();
  EXPECT_EQ(count(r, Violation::NonPositiveCell), 0u);
  EXPECT_NE(r.summary().find("corner 0"), std::string::npos) << r.summary();
}

TEST(CheckRules, MalformedCells) {
  HexDomMesh m = unit_cube();
  m.hexes.push_back(m.hexes[0]);
  m.hexes[1][7] = m.hexes[1][6];  // repeated vertex
  m.tets.push_back({0, 1, 2, 99});  // out of range
  const auto r = check_hexdom(m);
  EXPECT_EQ(count(r, Violation::BadCell), 2u) << r.summary();
  EXPECT_EQ(r.violation_count(), 2u) << r.summary();  // the bad cells take part in nothing else
}

TEST(CheckRules, DuplicatedCellOverlaps) {
  HexDomMesh m = test::make_mixed_grid(1, [](int, int, int) { return CubeFill::Hex; });
  m.hexes.push_back(m.hexes[0]);
  const auto r = check_hexdom(m);
  EXPECT_EQ(count(r, Violation::FaceMismatch), 6u) << r.summary();  // every face twice, same side
  // With a neighbour, the shared face is on three cells.
  HexDomMesh two = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  two.hexes.push_back(two.hexes[0]);
  const auto r2 = check_hexdom(two);
  EXPECT_EQ(count(r2, Violation::OverusedFace), 3u) << r2.summary();
  EXPECT_EQ(count(r2, Violation::FaceMismatch), 3u) << r2.summary();
}

TEST(CheckRules, MissingTetOpensTheBoundary) {
  // The corner cube in Kuhn tets against its hex neighbours; drop the tet whose face (1,2,6)
  // is half of a neighbour's quad: the other half stays, the boundary is no longer closed.
  HexDomMesh m = test::make_mixed_grid(2, [](int i, int j, int k) { return i + j + k == 0 ? CubeFill::Tets : CubeFill::Hex; });
  m.tets.erase(m.tets.begin());
  const auto r = check_hexdom(m);
  EXPECT_GT(count(r, Violation::OpenBoundary), 0u) << r.summary();
  EXPECT_EQ(count(r, Violation::OpenBoundary), r.violation_count()) << r.summary();
  // Dropping a whole cube leaves a closed notch: no violation.
  HexDomMesh notch = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  notch.hexes.erase(notch.hexes.begin());
  EXPECT_TRUE(check_hexdom(notch).ok());
}

TEST(CheckRules, QuadsSharingThreeVerticesOrADiagonal) {
  // A unit cube and a second hex whose bottom quad takes three corners of the cube's top.
  HexDomMesh m = unit_cube();
  const Hex& a = m.hexes[0];
  const auto add = [&](double x, double y, double z) {
    m.points.emplace_back(x, y, z);
    return static_cast<index_t>(m.points.size() - 1);
  };
  const index_t p = add(0, 1.2, 1), q0 = add(0, 0, 2), q1 = add(1, 0, 2), q2 = add(1, 1, 2), q3 = add(0, 1, 2);
  m.hexes.push_back({a[4], a[5], a[6], p, q0, q1, q2, q3});
  const auto r = check_hexdom(m);
  EXPECT_GT(count(r, Violation::CrossedQuads), 0u) << r.summary();
  // Two opposite corners shared: the second hex stands on the cube's top diagonal 4-6.
  HexDomMesh d = unit_cube();
  const Hex& b = d.hexes[0];
  const index_t base = static_cast<index_t>(d.points.size());
  for (int k = 0; k < 6; ++k) d.points.emplace_back(1 + k, 3, 2);
  d.hexes.push_back({b[4], base, b[6], base + 1, base + 2, base + 3, base + 4, base + 5});
  EXPECT_GT(count(check_hexdom(d), Violation::CrossedQuads), 0u) << check_hexdom(d).summary();
}

TEST(CheckRules, QuadWithAnotherQuadsDiagonalAsItsEdge) {
  // The second hex's bottom quad runs 4-6-x-y: the cube's top diagonal 4-6 is its edge (only
  // the quads' edges that are some quad's diagonal are kept for this rule: this is one).
  HexDomMesh m = unit_cube();
  const Hex a = m.hexes[0];  // a copy: the push_back below may move the cells
  const index_t base = static_cast<index_t>(m.points.size());
  for (int k = 0; k < 6; ++k) m.points.emplace_back(2 + k, -3, 4);
  m.hexes.push_back({a[4], a[6], base, base + 1, base + 2, base + 3, base + 4, base + 5});
  const auto r = check_hexdom(m);
  EXPECT_GT(count(r, Violation::CrossedQuads), 0u) << r.summary();
  EXPECT_NE(r.violations[static_cast<std::size_t>(Violation::CrossedQuads)].first.find(
                std::to_string(std::min(a[4], a[6])) + "-" + std::to_string(std::max(a[4], a[6]))),
            std::string::npos)
      << r.summary();
}

TEST(CheckRules, EdgeOfACellOnAQuadDiagonal) {
  // A pyramid whose lateral edge is the diagonal 4-6 of the cube's boundary quad on top.
  HexDomMesh m = unit_cube();
  const Hex& a = m.hexes[0];
  const index_t b0 = static_cast<index_t>(m.points.size());
  m.points.emplace_back(-1, 0, 2);
  m.points.emplace_back(-1, 1, 2);
  m.points.emplace_back(-1, 1, 3);
  m.pyramids.push_back({a[4], b0, b0 + 1, b0 + 2, a[6]});
  const auto r = check_hexdom(m);
  EXPECT_EQ(count(r, Violation::EdgeOnDiagonal), 1u) << r.summary();
  EXPECT_NE(r.violations[static_cast<std::size_t>(Violation::EdgeOnDiagonal)].first.find("pyramid 0"),
            std::string::npos);
}

TEST(CheckRules, AQuadAgainstTwoTrianglesHasOnlyTheirSharedEdgeAsDiagonal) {
  // The hex next to the Kuhn corner cube faces it with the quad 1-2-6-5 (cube corners), cut by
  // the triangles along 1-6. A pyramid edge on 1-6 breaks rule 2; one on 2-5, the diagonal that
  // is in no triangle, does not (as in the compatibility test of the recombination).
  auto with_pyramid_on = [](int u, int v) {
    HexDomMesh m = test::make_mixed_grid(2, [](int i, int j, int k) { return i + j + k == 0 ? CubeFill::Tets : CubeFill::Hex; });
    const index_t corner[8] = {test::grid_vertex(2, 0, 0, 0), test::grid_vertex(2, 1, 0, 0), test::grid_vertex(2, 1, 1, 0),
                               test::grid_vertex(2, 0, 1, 0), test::grid_vertex(2, 0, 0, 1), test::grid_vertex(2, 1, 0, 1),
                               test::grid_vertex(2, 1, 1, 1), test::grid_vertex(2, 0, 1, 1)};
    const auto b = static_cast<index_t>(m.points.size());
    for (int k = 0; k < 3; ++k) m.points.emplace_back(5 + k, 5, 5);
    m.pyramids.push_back({corner[u], b, b + 1, b + 2, corner[v]});
    return count(check_hexdom(m), Violation::EdgeOnDiagonal);
  };
  EXPECT_EQ(with_pyramid_on(1, 6), 1u);
  EXPECT_EQ(with_pyramid_on(2, 5), 0u);
}

}  // namespace
}  // namespace hexflow
