// The mesh check on conforming meshes with known counts: grids of hexes, prisms, pyramids and
// Kuhn tets, mixed at random, against a brute-force face count; 1 and 2 threads agree.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "hexflow/kernels/check/mesh_check.h"
#include "mixed_grid.h"

namespace hexflow {
namespace {

using kernels::check_hexdom;
using kernels::MeshCheckResult;
using test::CubeFill;

void expect_ok(const MeshCheckResult& r) { EXPECT_TRUE(r.ok()) << r.summary(); }

TEST(MeshCheck, HexGridCountsItsFaces) {
  const int n = 3;
  const auto r = check_hexdom(test::make_mixed_grid(n, [](int, int, int) { return CubeFill::Hex; }));
  expect_ok(r);
  EXPECT_EQ(r.interior_faces, 3u * n * n * (n - 1));
  EXPECT_EQ(r.boundary_quads, 6u * n * n);
  EXPECT_EQ(r.boundary_triangles, 0u);
  EXPECT_EQ(r.quad_triangle_pairs, 0u);
  EXPECT_NEAR(r.volume, n * n * n, 1e-12);
}

TEST(MeshCheck, KuhnTetGridIsConforming) {
  const int n = 2;
  const auto r = check_hexdom(test::make_mixed_grid(n, [](int, int, int) { return CubeFill::Tets; }));
  expect_ok(r);
  EXPECT_EQ(r.cells[static_cast<std::size_t>(CellType::Tet)], 48u);
  EXPECT_EQ(r.boundary_triangles, 2u * 6 * n * n);
  EXPECT_EQ(r.interior_faces, (48u * 4 - 48u) / 2);
  EXPECT_NEAR(r.volume, 8.0, 1e-12);
}

// Two conforming grids pushed into each other (or placed face to face without shared vertices)
// are each closed and conforming: only the boundary's self-intersection test sees them.
TEST(MeshCheck, OverlappingPartsFailTheSelfIntersectionTest) {
  kernels::MeshCheckParams p;
  p.self_intersection = true;
  // Hexes, a Kuhn-tet corner (quads against two triangles) and a layer of pyramid cubes.
  auto fill = [](int i, int j, int k) {
    return i + j + k == 0 ? CubeFill::Tets : k == 2 ? CubeFill::Pyramids : CubeFill::Hex;
  };
  const HexDomMesh one = test::make_mixed_grid(3, fill);
  expect_ok(check_hexdom(one, p));
  for (const Vec3& offset : {Vec3(1.5, 0.5, 0.25), Vec3(3, 0, 0)}) {
    HexDomMesh two = one;
    const auto n = static_cast<index_t>(one.points.size());
    for (const Vec3& x : one.points) two.points.push_back(x + offset);
    auto shift = [n](auto cells) {
      for (auto& c : cells)
        for (index_t& v : c) v += n;
      return cells;
    };
    for (const auto& c : shift(one.tets)) two.tets.push_back(c);
    for (const auto& c : shift(one.hexes)) two.hexes.push_back(c);
    for (const auto& c : shift(one.prisms)) two.prisms.push_back(c);
    for (const auto& c : shift(one.pyramids)) two.pyramids.push_back(c);
    EXPECT_TRUE(check_hexdom(two).ok()) << "without the test: " << offset.transpose();
    const MeshCheckResult r = check_hexdom(two, p);
    EXPECT_GT(r.violations[static_cast<std::size_t>(kernels::Violation::SelfIntersectingBoundary)].count, 0u)
        << offset.transpose();
  }
}

TEST(MeshCheck, QuadsAgainstTwoTrianglesAreTolerated) {
  // One corner cube of a 2 x 2 x 2 hex block in tets: its three inner faces are quads of the
  // neighbouring hexes against two triangles each.
  const auto r = check_hexdom(test::make_mixed_grid(
      2, [](int i, int j, int k) { return i + j + k == 0 ? CubeFill::Tets : CubeFill::Hex; }));
  expect_ok(r);
  EXPECT_EQ(r.quad_triangle_pairs, 3u);
  EXPECT_EQ(r.interior_faces, 9u + 6u);  // hex-hex quads, then the Kuhn cube's inner triangles
  EXPECT_EQ(r.boundary_quads, 21u);
  EXPECT_EQ(r.boundary_triangles, 6u);
}

TEST(MeshCheck, PrismsAndPyramidsArePositiveAndConforming) {
  for (CubeFill f : {CubeFill::Prisms, CubeFill::Pyramids}) {
    const auto r = check_hexdom(test::make_mixed_grid(2, [f](int, int, int) { return f; }));
    expect_ok(r);
    EXPECT_NEAR(r.volume, 8.0, 1e-12);
    EXPECT_EQ(r.unreferenced_vertices, 0u);
  }
}

// Brute force: faces by vertex set in a std::map, then the same pairing rule.
struct FaceCensus {
  std::size_t interior = 0, pairs = 0, boundary_tris = 0, boundary_quads = 0;
};
FaceCensus brute_force_faces(const HexDomMesh& m) {
  std::map<std::vector<index_t>, int> count;
  std::vector<std::vector<index_t>> quads;
  for (CellType t : kAllCellTypes)
    for (std::size_t c = 0; c < m.num_cells(t); ++c)
      for (const CellFace& f : cell_info(t).faces) {
        std::vector<index_t> v;
        for (int k = 0; k < f.size; ++k) v.push_back(m.cell(t, c)[f.v[k]]);
        if (f.size == 4) quads.push_back(v);
        std::sort(v.begin(), v.end());
        ++count[v];
      }
  FaceCensus fc;
  auto tri = [](index_t a, index_t b, index_t c) {
    std::vector<index_t> v = {a, b, c};
    std::sort(v.begin(), v.end());
    return v;
  };
  std::map<std::vector<index_t>, int> used;  // triangles taken by a quad
  for (const auto& q : quads) {
    std::vector<index_t> key = q;
    std::sort(key.begin(), key.end());
    if (count[key] != 1) continue;
    for (int d = 0; d < 2; ++d) {
      const auto t0 = d == 0 ? tri(q[0], q[1], q[2]) : tri(q[0], q[1], q[3]);
      const auto t1 = d == 0 ? tri(q[0], q[2], q[3]) : tri(q[1], q[2], q[3]);
      if (count.count(t0) && count[t0] == 1 && count.count(t1) && count[t1] == 1) {
        ++fc.pairs;
        used[t0] = used[t1] = 1;
        count[key] = -1;  // paired
        break;
      }
    }
  }
  for (const auto& [key, n] : count) {
    if (n == 2) ++fc.interior;
    if (n == 1 && !used.count(key)) ++(key.size() == 3 ? fc.boundary_tris : fc.boundary_quads);
  }
  return fc;
}

TEST(MeshCheck, RandomMixedGridsAgreeWithBruteForceAtAnyThreadCount) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    std::vector<CubeFill> fills;
    const int n = 4;
    for (int c = 0; c < n * n * n; ++c) fills.push_back(static_cast<CubeFill>(rng() % 4));
    // Two prisms under a quad are forbidden (their shared edge is the quad's diagonal, rules 2
    // and 3): such prism cubes become tets, whose edges may be a quad's diagonal.
    auto at = [&](int i, int j, int k) { return fills[static_cast<std::size_t>(i + n * (j + n * k))]; };
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          if (at(i, j, k) != CubeFill::Prisms) continue;
          for (int dk : {-1, 1}) {
            if (k + dk < 0 || k + dk >= n) continue;
            const CubeFill o = at(i, j, k + dk);
            if (o == CubeFill::Hex || o == CubeFill::Pyramids) fills[static_cast<std::size_t>(i + n * (j + n * k))] = CubeFill::Tets;
          }
        }
    const HexDomMesh m = test::make_mixed_grid(n, [&](int i, int j, int k) { return fills[i + n * (j + n * k)]; });
    const FaceCensus expected = brute_force_faces(m);
    std::vector<MeshCheckResult> runs;
    for (int threads : {1, 2}) {
      oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, threads);
      runs.push_back(check_hexdom(m));
    }
    for (const auto& r : runs) {
      expect_ok(r);
      EXPECT_EQ(r.interior_faces, expected.interior) << seed;
      EXPECT_EQ(r.quad_triangle_pairs, expected.pairs) << seed;
      EXPECT_EQ(r.boundary_triangles, expected.boundary_tris) << seed;
      EXPECT_EQ(r.boundary_quads, expected.boundary_quads) << seed;
      EXPECT_NEAR(r.volume, n * n * n, 1e-9);
    }
    EXPECT_EQ(runs[0].volume, runs[1].volume);  // bitwise: deterministic sum
  }
}

TEST(MeshCheck, VolumeAgainstTheReference) {
  const HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  kernels::MeshCheckParams p;
  p.reference_volume = 8.3;  // within 5%
  expect_ok(check_hexdom(m, p));
  p.reference_volume = 9.0;
  const auto r = check_hexdom(m, p);
  EXPECT_EQ(r.violation_count(), 1u);
  EXPECT_EQ(r.violations[static_cast<std::size_t>(kernels::Violation::VolumeMismatch)].count, 1u);
  EXPECT_NE(r.summary().find("volume mismatch"), std::string::npos) << r.summary();
}

TEST(MeshCheck, BoundaryDistanceAgainstEpsilon) {
  const HexDomMesh m = test::make_mixed_grid(2, [](int, int, int) { return CubeFill::Hex; });
  kernels::MeshCheckParams p;
  p.boundary = kernels::MeshCheckParams::BoundaryDistance{0.01, 0.02, 0.02};  // on the bound: ok
  expect_ok(check_hexdom(m, p));
  for (const auto& b : {kernels::MeshCheckParams::BoundaryDistance{0.03, 0.01, 0.02},
                        kernels::MeshCheckParams::BoundaryDistance{0.01, 0.05, 0.02},
                        kernels::MeshCheckParams::BoundaryDistance{std::nan(""), 0.0, 0.02}}) {
    p.boundary = b;
    const auto r = check_hexdom(m, p);
    EXPECT_EQ(r.violation_count(), 1u) << r.summary();
    EXPECT_EQ(r.violations[static_cast<std::size_t>(kernels::Violation::BoundaryDistance)].count, 1u);
    EXPECT_NE(r.summary().find("above epsilon"), std::string::npos) << r.summary();
  }
}

}  // namespace
}  // namespace hexflow
