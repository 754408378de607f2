// The partition check: mixed grids against a tet decomposition of their own cells (renumbered,
// so that vertices are matched by coordinates), a flat tet between two hexes' different
// triangulations of their shared quad, and every way of breaking the partition.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "hexflow/kernels/check/mesh_check.h"
#include "mixed_grid.h"

namespace hexflow {
namespace {

using kernels::check_hexdom;
using kernels::MeshCheckParams;
using kernels::MeshCheckResult;
using kernels::Violation;
using test::CubeFill;

// Each cell's tets on its local corners (VTK orders): the hex fanned around its 0-6 diagonal.
constexpr std::array<std::array<int, 4>, 6> kHexTets = {{{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                                         {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}}};
constexpr std::array<std::array<int, 4>, 3> kPrismTets = {{{0, 1, 2, 5}, {0, 1, 5, 4}, {0, 4, 5, 3}}};
constexpr std::array<std::array<int, 4>, 2> kPyramidTets = {{{0, 1, 2, 4}, {0, 2, 3, 4}}};

void add_tet(TetMesh& t, Tet v) {
  if (orient3d(t.points[v[0]], t.points[v[1]], t.points[v[2]], t.points[v[3]]) < 0) std::swap(v[2], v[3]);
  t.tets.push_back(v);
}

template <std::size_t N>
void add_tets(TetMesh& t, std::span<const index_t> cell, const std::array<std::array<int, 4>, N>& local) {
  for (const auto& l : local) add_tet(t, {cell[l[0]], cell[l[1]], cell[l[2]], cell[l[3]]});
}

// The tets of every cell, with the vertices renumbered by a fixed shuffle.
TetMesh decompose(const HexDomMesh& m, std::uint32_t seed = 7) {
  TetMesh t;
  t.points = m.points;
  for (std::size_t i = 0; i < m.hexes.size(); ++i) add_tets(t, m.cell(CellType::Hex, i), kHexTets);
  for (std::size_t i = 0; i < m.prisms.size(); ++i) add_tets(t, m.cell(CellType::Prism, i), kPrismTets);
  for (std::size_t i = 0; i < m.pyramids.size(); ++i) add_tets(t, m.cell(CellType::Pyramid, i), kPyramidTets);
  for (const Tet& x : m.tets) add_tet(t, x);
  std::vector<index_t> perm(t.points.size());
  std::iota(perm.begin(), perm.end(), index_t{0});
  std::shuffle(perm.begin(), perm.end(), std::mt19937(seed));
  TetMesh r;
  r.points.resize(t.points.size());
  for (std::size_t v = 0; v < perm.size(); ++v) r.points[perm[v]] = t.points[v];
  for (const Tet& x : t.tets) r.tets.push_back({perm[x[0]], perm[x[1]], perm[x[2]], perm[x[3]]});
  return r;
}

MeshCheckResult check_against(const HexDomMesh& m, const TetMesh& ref) {
  MeshCheckParams p;
  p.reference_tets = &ref;
  return check_hexdom(m, p);
}

std::size_t violations_of(const MeshCheckResult& r, Violation v) { return r.violations[static_cast<std::size_t>(v)].count; }

TEST(PartitionCheck, EveryFillIsAPartitionOfItsOwnTets) {
  std::mt19937 rng(3);
  const HexDomMesh mixed = test::make_mixed_grid(3, [&](int, int, int) { return static_cast<CubeFill>(rng() % 4); });
  std::vector<std::pair<HexDomMesh, bool>> cases;  // (mesh, meets the compatibility rules)
  for (CubeFill f : {CubeFill::Hex, CubeFill::Prisms, CubeFill::Pyramids, CubeFill::Tets})
    cases.emplace_back(test::make_mixed_grid(2, [f](int, int, int) { return f; }), true);
  cases.emplace_back(mixed, false);  // a random mix breaks the rules; it is a partition all the same
  for (const auto& [m, rules_ok] : cases) {
    const TetMesh ref = decompose(m);
    const MeshCheckResult r = check_against(m, ref);
    for (Violation v : {Violation::UncoveredTet, Violation::UntiledCell, Violation::PartitionVolume})
      EXPECT_EQ(violations_of(r, v), 0u) << r.summary();
    if (rules_ok) {
      EXPECT_TRUE(r.ok()) << r.summary();
    }
    ASSERT_TRUE(r.partition.has_value());
    EXPECT_EQ(r.partition->tets, ref.tets.size());
    EXPECT_EQ(r.partition->shared_slivers, 0u);
    EXPECT_NEAR(r.partition->tet_volume, r.volume, 1e-12);  // unit cubes: the cells' own volume is exact
    EXPECT_NEAR(r.partition->partition_volume, r.partition->tet_volume, 1e-12);
  }
}

TEST(PartitionCheck, SameVerdictAtOneAndTwoThreads) {
  std::mt19937 rng(11);
  const HexDomMesh m = test::make_mixed_grid(4, [&](int, int, int) { return static_cast<CubeFill>(rng() % 4); });
  TetMesh ref = decompose(m);
  ref.tets.erase(ref.tets.begin() + 17);  // a hole: the same first violation either way
  MeshCheckResult one, two;
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 1);
    one = check_against(m, ref);
  }
  {
    oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    two = check_against(m, ref);
  }
  EXPECT_EQ(one.summary(), two.summary());
  EXPECT_EQ(one.partition->partition_volume, two.partition->partition_volume);
}

// Two unit cubes side by side; the left one's tets split their shared quad (x = 1) along
// (1,0,0)-(1,1,1), the right one's along (1,1,0)-(1,0,1), and a flat tet on the quad fills the
// gap between the two triangulations.
struct TwoCubes {
  HexDomMesh cells;
  TetMesh tets;
};

TwoCubes two_cubes_with_a_sliver() {
  TwoCubes t;
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= 1; ++j)
      for (int i = 0; i <= 2; ++i) t.cells.points.emplace_back(i, j, k);
  auto v = [](int i, int j, int k) { return static_cast<index_t>(i + 3 * (j + 2 * k)); };
  t.cells.hexes.push_back({v(0, 0, 0), v(1, 0, 0), v(1, 1, 0), v(0, 1, 0), v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)});
  t.cells.hexes.push_back({v(1, 0, 0), v(2, 0, 0), v(2, 1, 0), v(1, 1, 0), v(1, 0, 1), v(2, 0, 1), v(2, 1, 1), v(1, 1, 1)});
  t.tets.points = t.cells.points;
  add_tets(t.tets, t.cells.cell(CellType::Hex, 0), kHexTets);  // diagonal 0-6 meets x = 1 in (1,0,0)-(1,1,1)
  // The right cube fanned around its 3-5 diagonal, (1,1,0)-(2,0,1): on x = 1 that is (1,1,0)-(1,0,1).
  const auto right = t.cells.cell(CellType::Hex, 1);
  for (const auto& l : std::array<std::array<int, 4>, 6>{{{3, 0, 1, 5}, {3, 1, 2, 5}, {3, 2, 6, 5},
                                                          {3, 6, 7, 5}, {3, 7, 4, 5}, {3, 4, 0, 5}}})
    add_tet(t.tets, {right[l[0]], right[l[1]], right[l[2]], right[l[3]]});
  add_tet(t.tets, {v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)});
  return t;
}

TEST(PartitionCheck, AFlatTetBetweenTwoTriangulationsOfASharedQuadGoesToOneCell) {
  const TwoCubes t = two_cubes_with_a_sliver();
  const MeshCheckResult r = check_against(t.cells, t.tets);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.partition->tets, 13u);
  EXPECT_EQ(r.partition->shared_slivers, 1u);
  EXPECT_NEAR(r.partition->partition_volume, 2.0, 1e-14);
  // Without the flat tet the left cube's tets end on one diagonal of the quad, the right one's on
  // the other: both cells are still tiled (the sliver has no volume), so this too is a partition.
  TwoCubes no_sliver = t;
  no_sliver.tets.tets.pop_back();
  EXPECT_TRUE(check_against(no_sliver.cells, no_sliver.tets).ok());
}

TEST(PartitionCheck, AMissingTetLeavesItsCellUntiled) {
  const HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  TetMesh ref = decompose(m);
  ref.tets.erase(ref.tets.begin() + 9);  // hex 1's fourth tet
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 1u);
  EXPECT_EQ(violations_of(r, Violation::UncoveredTet), 0u);
  EXPECT_EQ(violations_of(r, Violation::PartitionVolume), 0u);  // the tet is missing from both sides
  EXPECT_NE(r.violations[static_cast<std::size_t>(Violation::UntiledCell)].first.find("hexahedron 1: 5 reference tets"),
            std::string::npos)
      << r.violations[static_cast<std::size_t>(Violation::UntiledCell)].first;
}

TEST(PartitionCheck, ADuplicatedTetOverlapsItsCell) {
  const HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Prisms; });
  TetMesh ref = decompose(m);
  ref.tets.push_back(ref.tets[4]);
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 1u);
  EXPECT_EQ(violations_of(r, Violation::UncoveredTet), 0u);
}

TEST(PartitionCheck, AMissingCellLeavesItsTetsUncovered) {
  HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  const TetMesh ref = decompose(m);
  m.hexes.erase(m.hexes.begin() + 3);
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UncoveredTet), 6u);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 0u);
  EXPECT_EQ(violations_of(r, Violation::PartitionVolume), 1u);
}

TEST(PartitionCheck, ACellWithTheWrongCornerOrderIsNotTiledByItsTets) {
  HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  const TetMesh ref = decompose(m);
  // Corners 2 and 6 exchanged: the same eight vertices, but faces that cut through the cube.
  std::swap(m.hexes[5][2], m.hexes[5][6]);
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 1u);
  EXPECT_EQ(violations_of(r, Violation::UncoveredTet), 0u);
  EXPECT_EQ(violations_of(r, Violation::PartitionVolume), 0u);  // all tets are still counted once
}

TEST(PartitionCheck, AMovedVertexIsNoVertexOfTheReference) {
  HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  const TetMesh ref = decompose(m);
  m.points[test::grid_vertex(2, 1, 1, 1)].x() += 1e-12;  // the centre, a corner of all 8 hexes
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 8u);
  EXPECT_EQ(violations_of(r, Violation::UncoveredTet), 48u);
  EXPECT_NE(r.violations[static_cast<std::size_t>(Violation::UntiledCell)].first.find("no vertex of the reference"),
            std::string::npos);
}

TEST(PartitionCheck, AnInvertedReferenceTetTilesNothing) {
  const HexDomMesh m = test::make_mixed_grid(1, [](int, int, int) { return CubeFill::Hex; });
  TetMesh ref = decompose(m);
  std::swap(ref.tets[2][0], ref.tets[2][1]);
  const MeshCheckResult r = check_against(m, ref);
  EXPECT_EQ(violations_of(r, Violation::UntiledCell), 1u);
}

}  // namespace
}  // namespace hexflow
