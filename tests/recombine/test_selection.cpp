// Compatibility rules (paper Sec. 3.2.4) and the greedy selection: parallel == sequential.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <bit>
#include <random>

#include "grid_generator.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"
#include "recombine/detail/cell_shape.h"
#include "recombine/detail/selection_lanes.h"

namespace hexflow {
namespace {

using kernels::Candidate;
using kernels::incompatible;

// A synthetic hex: only ids matter to C. Tets are fresh ids so that rule 1 never fires by accident.
Candidate hex(std::array<index_t, 8> corners, index_t first_tet, std::uint8_t diag = 1) {
  Candidate c;
  c.type = CellType::Hex;
  c.corners = corners;
  c.num_tets = 5;
  c.tets.fill(kInvalid);
  c.slivers.fill(kInvalid);
  for (index_t k = 0; k < 5; ++k) c.tets[k] = first_tet + k;
  c.diagonals.fill(diag);
  return c;
}

const Candidate kUnit = hex({0, 1, 2, 3, 4, 5, 6, 7}, 1000);

TEST(RecombineCompatibility, GridNeighboursAreCompatible) {
  // Face neighbour along +x (shares quad 1,2,6,5), edge neighbour, vertex neighbour.
  EXPECT_FALSE(incompatible(kUnit, hex({1, 10, 11, 2, 5, 12, 13, 6}, 2000)));
  EXPECT_FALSE(incompatible(kUnit, hex({2, 20, 21, 22, 6, 23, 24, 25}, 2000)));
  EXPECT_FALSE(incompatible(kUnit, hex({6, 30, 31, 32, 33, 34, 35, 36}, 2000)));
}

TEST(RecombineCompatibility, Rule1SharedTet) {
  // A shared tet comes with its four corners shared (incompatible() relies on it): the face
  // neighbour, compatible, made to claim one of the unit cube's tets.
  Candidate other = hex({1, 10, 11, 2, 5, 12, 13, 6}, 2000);
  EXPECT_FALSE(incompatible(kUnit, other));
  other.tets[0] = 1000 + 3;
  std::sort(other.tets.begin(), other.tets.begin() + 5);
  EXPECT_TRUE(incompatible(kUnit, other));
  // A face sliver shared by two neighbours is optional for both: no conflict ...
  Candidate a = kUnit, b = hex({1, 10, 11, 2, 5, 12, 13, 6}, 2000);
  a.slivers[3] = 999;
  b.slivers[5] = 999;
  EXPECT_FALSE(incompatible(a, b));
  // ... but a sliver that is the other's core tet is.
  b.tets[0] = 999;
  std::sort(b.tets.begin(), b.tets.begin() + 5);
  EXPECT_TRUE(incompatible(a, b));
}

// Forbidden configuration (1): an edge of one cell is a face diagonal of the other. For hexes
// this always comes with rule 3, so a pyramid's apex edge (on no quad) shows rule 2 alone.
TEST(RecombineCompatibility, Rule2EdgeIsDiagonal) {
  Candidate pyr;
  pyr.type = CellType::Pyramid;
  pyr.corners = {10, 11, 12, 13, 0, kInvalid, kInvalid, kInvalid};
  pyr.num_tets = 2;
  pyr.tets = {500, 501, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid};
  pyr.slivers.fill(kInvalid);
  pyr.diagonals = {1, 0, 0, 0, 0, 0};
  // Hex whose face F0 = (c0, c3, c2, c1) has diagonal c0-c2 = 0-10, the pyramid's apex edge.
  Candidate h = hex({0, 20, 10, 21, 22, 23, 24, 25}, 2000, 2);
  h.diagonals[0] = 1;  // F0 split along v0-v2 of (c0,c3,c2,c1) = c0-c2
  EXPECT_TRUE(incompatible(pyr, h));
  EXPECT_TRUE(incompatible(h, pyr));
  h.diagonals[0] = 2;  // the other diagonal: 0-10 is no longer a mesh edge of h
  EXPECT_FALSE(incompatible(pyr, h));
}

// Forbidden configuration (2): two quads share two diagonally opposite vertices.
TEST(RecombineCompatibility, Rule3DiagonallyOppositeVertices) {
  // kUnit's F0 = (0,3,2,1): 0 and 2 are opposite. Another hex's F0 holds 0 and 2 opposite too,
  // with diagonals that are nobody's edges (rule 2 silent).
  Candidate a = kUnit;
  a.diagonals[0] = 2;  // 3-1
  Candidate b = hex({0, 50, 2, 51, 52, 53, 54, 55}, 2000, 1);
  b.diagonals[0] = 2;  // F0 of b = (0,51,2,50): v1-v3 = 51-50
  EXPECT_TRUE(incompatible(a, b));
  // Sharing 0 and 2 as an edge of both is fine (rule 3 needs opposite corners).
  EXPECT_FALSE(incompatible(kUnit, hex({0, 60, 61, 62, 1, 63, 64, 65}, 2000)));
}

// Forbidden configuration (3): two quads share three vertices.
TEST(RecombineCompatibility, Rule4ThreeSharedVertices) {
  EXPECT_TRUE(incompatible(kUnit, hex({0, 1, 2, 70, 71, 72, 73, 74}, 2000)));
}

// Remark 3: two hexes sharing three quad vertices with no tet of one adjacent to a tet of the
// other. Only the vertex -> candidates lists can see them; both selections must reject one.
TEST(RecombineCompatibility, Remark3ConfigurationRejectedBySelection) {
  std::vector<Candidate> cands = {kUnit, hex({2, 1, 0, 80, 81, 82, 83, 84}, 3000)};
  std::sort(cands.begin(), cands.end(), kernels::precedes);
  EXPECT_TRUE(incompatible(cands[0], cands[1]));
  const auto seq = kernels::select_sequential(100, cands);
  const auto par = kernels::select_parallel(100, cands);
  EXPECT_EQ(seq, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(par, seq);
}

// Hand-made candidates: a candidate without tet ids is legal input, and one that claims a tet of
// an accepted cell it meets (sharing the corners, as the selections' precondition asks) is
// sunk by it. The parallel selection must agree (and, under TSan, not race on the tet owners).
TEST(RecombineSelection, HandMadeCandidatesWithAndWithoutTetIds) {
  std::vector<Candidate> cands = {kUnit, hex({10, 11, 12, 13, 14, 15, 16, 17}, 1100),
                                  hex({20, 21, 22, 23, 24, 25, 26, 27}, 1200)};
  cands[2].error = 1;
  cands[2].tets.fill(kInvalid);
  cands.push_back(hex({30, 31, 32, 33, 34, 35, 36, 37}, 1300));
  cands.back().error = 2;
  Candidate claims = hex({1, 40, 41, 2, 5, 42, 43, 6}, 1400);  // kUnit's face neighbour ...
  claims.tets[0] = 1000 + 3;                                    // ... holding one of its tets
  std::sort(claims.tets.begin(), claims.tets.begin() + 5);
  claims.error = 3;
  cands.push_back(claims);
  std::sort(cands.begin(), cands.end(), kernels::precedes);
  const auto seq = kernels::select_sequential(100, cands);
  EXPECT_EQ(seq, (std::vector<std::uint8_t>{1, 1, 1, 1, 0}));
  for (int threads : {1, 2, 4}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    EXPECT_EQ(kernels::select_parallel(100, cands), seq) << threads << " threads";
  }
}

// Candidates without tet ids: 40 disjoint ones are all accepted (the parallel selection sizes
// its store of accepted cells by the tet ids given, and these give none).
TEST(RecombineSelection, ManyCandidatesWithoutTetIds) {
  std::vector<Candidate> cands;
  for (index_t k = 0; k < 40; ++k) {
    Candidate c = hex({8 * k, 8 * k + 1, 8 * k + 2, 8 * k + 3, 8 * k + 4, 8 * k + 5, 8 * k + 6, 8 * k + 7}, 0);
    c.tets.fill(kInvalid);
    c.error = k;
    cands.push_back(c);
  }
  cands[0].tets[0] = 7;  // one id: the owner array exists, the bound does not
  // Without ids rule 1 cannot apply (kInvalid is no tet): a face neighbour of a cell, both
  // without ids, is compatible with it (rules 2-4), in both selections (review finding: the
  // sequential one used to see a shared "tet kInvalid" there).
  Candidate face = hex({0, 320, 321, 1, 4, 322, 323, 5}, 0);  // shares face 0-1-5-4 with the first
  face.tets.fill(kInvalid);
  face.error = 40;
  EXPECT_FALSE(incompatible(cands[0], face));
  cands.push_back(face);
  // Repeated ids count once in the parallel selection's bound on accepted cells.
  for (index_t k = 0; k < 3; ++k) {
    Candidate c = hex({400 + 8 * k, 401 + 8 * k, 402 + 8 * k, 403 + 8 * k, 404 + 8 * k, 405 + 8 * k, 406 + 8 * k, 407 + 8 * k}, 0);
    c.tets = {1000 + k, 1000 + k, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid};
    c.num_tets = 2;
    c.error = 50 + k;
    cands.push_back(c);
  }
  const std::vector<std::uint8_t> all(cands.size(), 1);
  EXPECT_EQ(kernels::select_sequential(432, cands), all);
  for (int threads : {1, 2, 4}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    EXPECT_EQ(kernels::select_parallel(432, cands), all) << threads << " threads";
  }
}

// Meshes with many overlapping candidates: perturbed grids with loose angle limits.
std::vector<TetMesh> random_inputs() {
  std::vector<TetMesh> out;
  for (std::uint32_t seed = 11; seed <= 13; ++seed) {
    test::RandomGridOptions o;
    o.n = 6;
    o.perturbation = 0.25;
    o.seed = seed;
    out.push_back(test::make_random_decomposition_grid(o));
  }
  TetMesh kuhn = datasets::make_structured_grid(7, 6, 5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (auto& p : kuhn.points) p += Vec3(u(rng), u(rng), u(rng));
  out.push_back(std::move(kuhn));
  return out;
}

// Loose limits (sheared and folded candidates too): the meshes fill with conflicts.
kernels::RecombineParams loose_params() {
  kernels::RecombineParams p;
  p.max_angle_deviation_deg = 80;
  p.min_scaled_jacobian = 0.0;
  return p;
}

// A mesh's candidates under loose limits, and the sequential selection of them.
struct LooseSelection {
  kernels::CandidateList cands;
  std::vector<std::uint8_t> seq;
};
LooseSelection select_loose(const TetMesh& mesh) {
  LooseSelection s{kernels::match_candidates(mesh, build_tet_adjacency(mesh), loose_params()), {}};
  s.seq = kernels::select_sequential(mesh.num_vertices(), s.cands);
  return s;
}

// C(H1, H2) spelled out rule by rule over vertex ids, as paper Sec. 3.2.4 states it: the
// reference for incompatible(), which decides on masks of the shared corners.
bool incompatible_reference(const Candidate& a, const Candidate& b) {
  auto has_tet = [](const Candidate& c, TetId t) {
    return t != kInvalid && std::find(c.tets.begin(), c.tets.begin() + c.num_tets, t) != c.tets.begin() + c.num_tets;
  };
  for (int i = 0; i < a.num_tets; ++i)
    if (has_tet(b, a.tets[static_cast<std::size_t>(i)])) return true;
  for (TetId s : a.slivers)
    if (has_tet(b, s)) return true;
  for (TetId s : b.slivers)
    if (has_tet(a, s)) return true;
  auto edge_is_diagonal = [](const Candidate& x, const Candidate& y) {
    const auto qy = kernels::quad_faces(y.type);
    for (const auto& e : cell_info(x.type).edges) {
      const index_t u = x.corners[e[0]], v = x.corners[e[1]];
      for (std::size_t q = 0; q < qy.size(); ++q)
        for (int d = 0; d < 2; ++d) {
          const index_t p = y.corners[qy[q][static_cast<std::size_t>(d)]], r = y.corners[qy[q][static_cast<std::size_t>(d + 2)]];
          if (((y.diagonals[q] >> d) & 1) && ((u == p && v == r) || (u == r && v == p))) return true;
        }
    }
    return false;
  };
  if (edge_is_diagonal(a, b) || edge_is_diagonal(b, a)) return true;
  for (const auto& fa : kernels::quad_faces(a.type))
    for (const auto& fb : kernels::quad_faces(b.type)) {
      std::vector<std::pair<int, int>> shared;  // (place in fa, place in fb)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (a.corners[fa[static_cast<std::size_t>(i)]] == b.corners[fb[static_cast<std::size_t>(j)]]) shared.emplace_back(i, j);
      if (shared.size() == 3) return true;
      if (shared.size() == 2 && ((shared[1].first - shared[0].first) % 2 == 0 || (shared[1].second - shared[0].second) % 2 == 0))
        return true;
    }
  return false;
}

// A sample (1 in 32) of the pairs of overlapping candidates of meshes full of conflicts, with
// random extra face diagonals (sliver-carrying faces), all cell types mixed: f(a, b) for each.
template <class F>
void for_sampled_meeting_pairs(std::uint32_t seed, F&& f) {
  const kernels::RecombineParams p = loose_params();
  std::mt19937 rng(seed);
  for (const TetMesh& mesh : random_inputs()) {
    auto cands = kernels::match_candidates(mesh, build_tet_adjacency(mesh), p);
    for (auto& c : cands)
      for (auto& d : c.diagonals)
        if (rng() % 8 == 0) d = 3;
    std::vector<std::vector<std::size_t>> at(mesh.num_vertices());
    for (std::size_t i = 0; i < cands.size(); ++i)
      for (int k = 0; k < kernels::num_corners(cands[i].type); ++k) at[cands[i].corners[static_cast<std::size_t>(k)]].push_back(i);
    for (const auto& list : at)
      for (std::size_t x : list)
        for (std::size_t y : list)
          if (rng() % 32 == 0) f(cands[x], cands[y]);  // there are 24 M pairs
  }
}

TEST(RecombineCompatibility, EqualsTheRuleByRuleReferenceOnAllMeetingPairs) {
  std::size_t pairs = 0, conflicts = 0;
  for_sampled_meeting_pairs(3, [&](const Candidate& a, const Candidate& b) {
    const bool ref = incompatible_reference(a, b);
    ASSERT_EQ(incompatible(a, b), ref) << pairs;
    ++pairs;
    conflicts += ref ? 1 : 0;
  });
  EXPECT_GT(pairs, 100000u);
  EXPECT_GT(conflicts, pairs / 10);
  EXPECT_LT(conflicts, pairs);
}

// Tets are no candidates of the matcher, but incompatible() takes them: a tet has edges (rule 2)
// and no quads. Every tet on 2-4 corners of the unit hex (and new vertices), both orders, with the
// hex's face diagonals carried in each way.
TEST(RecombineCompatibility, TetsAgainstTheRuleByRuleReference) {
  std::size_t cases = 0, conflicts = 0;
  for (int diag = 0; diag < 4; ++diag) {
    Candidate h = kUnit;
    h.diagonals.fill(static_cast<std::uint8_t>(diag));
    for (std::uint32_t subset = 0; subset < 256; ++subset) {
      const int k = std::popcount(subset);
      if (k < 2 || k > 4) continue;
      Candidate t;
      t.type = CellType::Tet;
      t.corners.fill(kInvalid);
      t.tets.fill(kInvalid);
      t.slivers.fill(kInvalid);
      t.num_tets = 0;
      std::size_t c = 0;
      for (index_t v = 0; v < 8; ++v)
        if (subset >> v & 1) t.corners[c++] = v;
      for (index_t extra = 100; c < 4;) t.corners[c++] = extra++;
      for (const auto& [a, b] : {std::pair{t, h}, std::pair{h, t}}) {
        const bool ref = incompatible_reference(a, b);
        ASSERT_EQ(incompatible(a, b), ref) << "subset " << subset << " diagonals " << diag;
        ++cases;
        conflicts += ref ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(cases, 4u * 2 * (28 + 56 + 70));
  EXPECT_GT(conflicts, 0u);
  EXPECT_LT(conflicts, cases);
}

// The selection tests accepted neighbours by their shapes (rules 2-4), rule 1 being decided by the
// tet owners first: on every meeting pair that shares no tet, the shapes' test is the full one.
TEST(RecombineCompatibility, ShapesTestEqualsTheFullTestWithoutSharedTets) {
  auto tets_of = [](const Candidate& c) {
    std::vector<TetId> t(c.tets.begin(), c.tets.begin() + c.num_tets);
    for (TetId s : c.slivers)
      if (s != kInvalid) t.push_back(s);
    std::sort(t.begin(), t.end());
    return t;
  };
  std::size_t pairs = 0, conflicts = 0;
  for_sampled_meeting_pairs(4, [&](const Candidate& a, const Candidate& b) {
    const auto ta = tets_of(a), tb = tets_of(b);
    std::vector<TetId> common;
    std::set_intersection(ta.begin(), ta.end(), tb.begin(), tb.end(), std::back_inserter(common));
    if (!common.empty()) return;
    const bool full = incompatible(a, b);
    ASSERT_EQ(kernels::detail::incompatible_shapes(kernels::detail::shape_of(a), kernels::detail::shape_of(b)), full) << pairs;
    ++pairs;
    conflicts += full ? 1 : 0;
  });
  EXPECT_GT(pairs, 50000u);
  EXPECT_GT(conflicts, pairs / 20);
}

// A vertex crowded with accepted cells (70 hexes around one corner: the row's line holds 16, the
// rest overflow, and a candidate there meets more than the small counting table takes): a later
// hex with three corners on a quad of one of them conflicts (rule 4), one meeting them all at
// that corner only does not.
TEST(RecombineSelection, CrowdedVertexOverflowsItsRow) {
  constexpr index_t kFan = 70;
  std::vector<Candidate> cands;
  index_t next_vertex = 1, next_tet = 0;
  auto fresh_hex = [&](std::array<index_t, 8> corners, double error) {
    for (auto& v : corners)
      if (v == kInvalid) v = next_vertex++;
    Candidate c = hex(corners, next_tet);
    next_tet += 5;
    c.error = error;
    return c;
  };
  for (index_t k = 0; k < kFan; ++k)
    cands.push_back(fresh_hex({0, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid}, k));
  const std::array<index_t, 8> seventh = cands[7].corners;
  cands.push_back(fresh_hex({0, seventh[1], seventh[2], kInvalid, kInvalid, kInvalid, kInvalid, kInvalid}, kFan));
  cands.push_back(fresh_hex({0, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid}, kFan + 1));
  std::sort(cands.begin(), cands.end(), kernels::precedes);
  const auto seq = kernels::select_sequential(next_vertex, cands);
  std::vector<std::uint8_t> expected(kFan + 2, 1);
  expected[kFan] = 0;
  ASSERT_EQ(seq, expected);
  for (int threads : {1, 2, 4}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    EXPECT_EQ(kernels::select_parallel(next_vertex, cands), seq) << threads << " threads";
  }
}

// The same crowded vertex, now shared by two lanes: the rank puts vertex 0 between the two
// halves of the other vertices, and the fan's hexes alternate between them, so both lanes add
// cells at vertex 0 at once (claimed entries, then the overflow under its lock). Disjoint hexes
// on either side fill the lanes.
TEST(RecombineSelection, CrowdedVertexSharedByLanes) {
  constexpr index_t kFan = 70, kPad = 1200;
  std::vector<Candidate> cands;
  index_t next_vertex = 1, next_tet = 0;
  std::vector<index_t> low, high;  // vertices by side of vertex 0 along the rank
  auto fresh_hex = [&](std::array<index_t, 8> corners, double error, bool on_low_side) {
    for (auto& v : corners)
      if (v == kInvalid) {
        v = next_vertex++;
        (on_low_side ? low : high).push_back(v);
      }
    Candidate c = hex(corners, next_tet);
    next_tet += 5;
    c.error = error;
    return c;
  };
  constexpr index_t X = kInvalid;
  for (index_t k = 0; k < kFan; ++k) cands.push_back(fresh_hex({0, X, X, X, X, X, X, X}, k, k % 2 == 0));
  const std::array<index_t, 8> seventh = cands[7].corners;
  cands.push_back(fresh_hex({0, seventh[1], seventh[2], X, X, X, X, X}, kFan, true));
  cands.push_back(fresh_hex({0, X, X, X, X, X, X, X}, kFan + 1, false));
  for (index_t k = 0; k < kPad; ++k) cands.push_back(fresh_hex({X, X, X, X, X, X, X, X}, 100 + k, k % 2 == 0));
  std::sort(cands.begin(), cands.end(), kernels::precedes);
  std::vector<index_t> rank(next_vertex);
  index_t r = 0;
  for (index_t v : low) rank[v] = r++;
  rank[0] = r++;
  for (index_t v : high) rank[v] = r++;
  const auto seq = kernels::select_sequential(next_vertex, cands);
  std::size_t rejected = 0;
  for (auto x : seq) rejected += x ? 0 : 1;
  ASSERT_EQ(rejected, 1u);
  for (int round = 0; round < 20; ++round) {  // the two lanes race at vertex 0 differently each time
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, 2);
    oneapi::tbb::task_arena two(2);
    two.execute([&] {
      kernels::SelectionStats st;
      EXPECT_EQ(kernels::select_parallel(next_vertex, cands, rank, &st), seq);
      EXPECT_EQ(st.lanes, 2u);
      EXPECT_GE(st.shared_vertices, 1u);
    });
  }
}

TEST(RecombineSelection, ParallelEqualsSequentialAtAnyThreadCount) {
  const kernels::RecombineParams p = loose_params();
  for (const TetMesh& mesh : random_inputs()) {
    const auto cands = kernels::match_candidates(mesh, build_tet_adjacency(mesh), p);
    ASSERT_GT(cands.size(), mesh.tets.size() / 4);
    const auto seq = kernels::select_sequential(mesh.num_vertices(), cands);
    std::size_t rejected = 0;
    for (auto s : seq) rejected += s ? 0 : 1;
    EXPECT_GT(rejected, 0u);  // the input really has conflicts
    for (int threads : {1, 2, 4, 8}) {
      oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      EXPECT_EQ(kernels::select_parallel(mesh.num_vertices(), cands), seq) << threads << " threads";
      // The candidate list itself does not depend on the thread count either.
      const auto again = kernels::match_candidates(mesh, build_tet_adjacency(mesh), p);
      ASSERT_EQ(again.size(), cands.size());
      for (std::size_t i = 0; i < cands.size(); ++i) {
        ASSERT_EQ(again[i].tets, cands[i].tets);
        ASSERT_EQ(again[i].corners, cands[i].corners);
        ASSERT_EQ(again[i].error, cands[i].error);
      }
    }
  }
}

// The lanes: at 2 threads the candidates are cut into 2 lanes that meet at shared vertices; at 8
// (an arena of 8 threads on however many cores) into 8, whose scheduler then runs more lanes than
// cores. Either way the selection equals the sequential one.
TEST(RecombineSelection, LanesMeetAtSharedVerticesAndAgreeWithSequential) {
  const TetMesh mesh = random_inputs().front();
  const LooseSelection loose = select_loose(mesh);
  const auto& cands = loose.cands;
  const auto& seq = loose.seq;
  for (int threads : {2, 8}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    oneapi::tbb::task_arena arena(threads);
    arena.execute([&] {
      kernels::SelectionStats st;
      EXPECT_EQ(kernels::select_parallel(mesh.num_vertices(), cands, {}, &st), seq) << threads << " threads";
      EXPECT_EQ(st.lanes, std::min<std::size_t>(threads, cands.size() / 512));  // 512: the fewest a lane gets
      EXPECT_GE(st.lanes, 2u);
      EXPECT_GT(st.shared_vertices, 0u);
      EXPECT_GT(st.boundary_candidates, 0u);
      if (threads == 2) {  // at 7-8 lanes this small mesh is all boundary
        EXPECT_LT(st.boundary_candidates, cands.size());
      }
      EXPECT_GE(st.shared_list_entries, st.shared_vertices);
    });
  }
  oneapi::tbb::task_arena one(1);
  one.execute([&] {
    kernels::SelectionStats st;
    EXPECT_EQ(kernels::select_parallel(mesh.num_vertices(), cands, {}, &st), seq);
    EXPECT_EQ(st.lanes, 1u);
  });
}

// Lane counts chosen here, not by the threads: 8 lanes on one thread (every wait blocks and hands
// the thread to the lane waited on) and on an arena of 3; and lanes left empty when every
// candidate falls in the first bucket of the rank.
TEST(RecombineSelection, AnyLaneCountOnAnyThreads) {
  const TetMesh mesh = random_inputs()[1];
  const LooseSelection loose = select_loose(mesh);
  const auto& cands = loose.cands;
  const auto& seq = loose.seq;
  const index_t nv = mesh.num_vertices();
  for (int threads : {1, 3}) {
    oneapi::tbb::task_arena arena(threads);
    arena.execute([&] {
      for (std::size_t lanes : {2, 5, 8}) {
        kernels::SelectionStats st;
        EXPECT_EQ(kernels::detail::select_in_lanes(nv, cands, {}, lanes, &st), seq) << lanes << " lanes on " << threads;
        EXPECT_EQ(st.lanes, lanes);
        EXPECT_GT(st.boundary_candidates, 0u);
      }
    });
  }
  // 1100 x the vertices, numbered (and ranked) first: all candidates fall in the first of the
  // rank's 1024 buckets, so one lane gets them all and three get none.
  const auto many = static_cast<index_t>(1100 * std::size_t{nv});
  kernels::SelectionStats st;
  EXPECT_EQ(kernels::detail::select_in_lanes(many, cands, {}, 4, &st), seq);
  EXPECT_EQ(st.lanes, 4u);
  EXPECT_EQ(st.boundary_candidates, 0u);
  // A rank out of range is refused, not read past its tables.
  std::vector<index_t> bad(nv);
  for (index_t v = 0; v < nv; ++v) bad[v] = 2 * v;
  EXPECT_THROW(kernels::detail::select_in_lanes(nv, cands, bad, 2, nullptr), InternalError);
  EXPECT_THROW(kernels::detail::select_in_lanes(nv, cands, bad, 1, nullptr), InternalError);
}

// A mesh whose vertex numbers follow no curve (shuffled): lanes cut by the numbers are spread all
// over it and meet nearly everywhere, lanes cut by the Morton rank are pieces of it; both select
// what the sequential selection does, and the rank makes far fewer shared vertices.
TEST(RecombineSelection, ShuffledNumberingWithAndWithoutRank) {
  TetMesh mesh = datasets::make_structured_grid(14, 12, 10);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (auto& x : mesh.points) x += Vec3(u(rng), u(rng), u(rng));
  const kernels::RecombineParams p;
  std::vector<index_t> to(mesh.num_vertices());
  for (index_t v = 0; v < to.size(); ++v) to[v] = v;
  std::shuffle(to.begin(), to.end(), std::mt19937(17));
  TetMesh shuffled;
  shuffled.points.resize(mesh.points.size());
  for (index_t v = 0; v < to.size(); ++v) shuffled.points[to[v]] = mesh.points[v];
  for (const Tet& t : mesh.tets) shuffled.tets.push_back({to[t[0]], to[t[1]], to[t[2]], to[t[3]]});
  const auto cands = kernels::match_candidates(shuffled, build_tet_adjacency(shuffled), p);
  const auto seq = kernels::select_sequential(shuffled.num_vertices(), cands);
  const std::vector<index_t> rank = morton_vertex_rank(shuffled);
  ASSERT_EQ(rank.size(), shuffled.num_vertices());
  EXPECT_TRUE(morton_vertex_rank(renumber_along_morton(shuffled).mesh).empty());
  for (int threads : {2, 4}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    oneapi::tbb::task_arena arena(threads);
    arena.execute([&] {
      kernels::SelectionStats by_number, by_rank;
      EXPECT_EQ(kernels::select_parallel(shuffled.num_vertices(), cands, {}, &by_number), seq);
      EXPECT_EQ(kernels::select_parallel(shuffled.num_vertices(), cands, rank, &by_rank), seq);
      EXPECT_EQ(by_rank.lanes, static_cast<std::size_t>(threads));
      EXPECT_LT(2 * by_rank.shared_vertices, by_number.shared_vertices) << threads << " threads: " << by_rank.shared_vertices << " against " << by_number.shared_vertices;
    });
  }
}

TEST(RecombineSelection, SelectedSetIsIndependentAndMaximal) {
  const auto [cands, sel] = select_loose(random_inputs().front());
  // Brute force over all pairs: selected ones are compatible, and each rejected candidate
  // conflicts with an earlier selected one (the greedy's defining property).
  for (std::size_t i = 0; i < cands.size(); ++i) {
    bool blocked = false;
    for (std::size_t j = 0; j < i; ++j) {
      if (!sel[j] || !incompatible(cands[i], cands[j])) continue;
      blocked = true;
      EXPECT_FALSE(sel[i]) << i << " " << j;
    }
    EXPECT_EQ(static_cast<bool>(sel[i]), !blocked) << i;
  }
}

TEST(RecombineSelection, WholeResultIdenticalAtAnyThreadCount) {
  const TetMesh mesh = random_inputs().back();
  kernels::RecombineResult ref;
  for (int threads : {1, 2, 4, 8}) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    auto r = kernels::recombine(mesh, kernels::RecombineParams{});
    if (threads == 1) {
      ref = std::move(r);
      EXPECT_GT(ref.mesh.hexes.size(), 0u);
      continue;
    }
    EXPECT_EQ(r.mesh.hexes, ref.mesh.hexes);
    EXPECT_EQ(r.mesh.prisms, ref.mesh.prisms);
    EXPECT_EQ(r.mesh.pyramids, ref.mesh.pyramids);
    EXPECT_EQ(r.mesh.tets, ref.mesh.tets);
    EXPECT_EQ(r.stats.hvol, ref.stats.hvol);
    EXPECT_EQ(r.stats.sj_mean, ref.stats.sj_mean);
  }
}

}  // namespace
}  // namespace hexflow
