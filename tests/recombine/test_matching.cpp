// Matching: every template in every orientation is found once, with the right corners; grids
// cut by random decompositions (with and without face slivers) recombine to 100% hexes.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "grid_generator.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/check/mesh_check.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow {
namespace {

using kernels::Candidate;

kernels::RecombineParams only(CellType type) {
  kernels::RecombineParams p;
  p.hexes = type == CellType::Hex;
  p.prisms = type == CellType::Prism;
  p.pyramids = type == CellType::Pyramid;
  return p;
}

// The candidate's corner order is a positively oriented labelling of the ideal cell: some
// orientation-preserving symmetry maps label k to the label of corner k.
bool is_proper_labelling(CellType type, const Candidate& c, const std::array<std::uint8_t, 8>& label_of_id) {
  const int n = kernels::num_corners(type);
  const auto ideal = kernels::ideal_corners(type);
  for (const auto& s : kernels::cell_symmetries(type)) {
    bool same = true;
    for (int k = 0; k < n; ++k) same = same && s[static_cast<std::size_t>(k)] == label_of_id[c.corners[static_cast<std::size_t>(k)]];
    if (!same) continue;
    // Orientation: the first tet (0, 1, then two more corners) keeps its sign under s.
    auto P = [&](int l) { return Vec3(ideal[l][0], ideal[l][1], ideal[l][2]); };
    const int a = 0, b = 1, d = type == CellType::Pyramid ? 4 : 3, e = type == CellType::Pyramid ? 3 : (type == CellType::Hex ? 4 : 2);
    const double before = (P(b) - P(a)).dot((P(d) - P(a)).cross(P(e) - P(a)));
    const double after = (P(s[b]) - P(s[a])).dot((P(s[d]) - P(s[a])).cross(P(s[e]) - P(s[a])));
    return before * after > 0;
  }
  return false;
}

class SingleCell : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(SingleCell, EveryTemplateInEverySymmetryIsOneCellWithTheRightCorners) {
  const auto type = static_cast<CellType>(std::get<0>(GetParam()));
  const double perturbation = std::get<1>(GetParam());
  std::mt19937 rng(7);
  const auto syms = kernels::cell_symmetries(type);
  const std::size_t nc = kernels::ideal_corners(type).size();
  std::size_t cases = 0;
  for (std::size_t ti = 0; ti < kernels::templates(type).size(); ++ti)
    for (const auto& s : syms) {
      std::array<std::uint8_t, 8> shuffle{};
      std::iota(shuffle.begin(), shuffle.begin() + static_cast<std::ptrdiff_t>(nc), std::uint8_t{0});
      std::shuffle(shuffle.begin(), shuffle.begin() + static_cast<std::ptrdiff_t>(nc), rng);
      const TetMesh mesh = test::make_single_cell(static_cast<int>(type), ti, s.data(), shuffle.data(), perturbation, rng);
      std::array<std::uint8_t, 8> label_of_id{};
      for (std::size_t l = 0; l < nc; ++l) label_of_id[shuffle[l]] = static_cast<std::uint8_t>(l);
      const auto cands = kernels::match_candidates(mesh, build_tet_adjacency(mesh), only(type));
      ASSERT_EQ(cands.size(), 1u) << kernels::templates(type)[ti].name;
      const Candidate& c = cands[0];
      EXPECT_EQ(c.type, type);
      EXPECT_EQ(c.template_id, ti);
      EXPECT_EQ(c.num_tets, mesh.tets.size());
      EXPECT_TRUE(is_proper_labelling(type, c, label_of_id)) << kernels::templates(type)[ti].name;
      EXPECT_GT(cell_volume(type, mesh.points, std::span<const index_t>(c.corners.data(), nc)), 0);
      // The full pipeline turns it into exactly one cell and no tet.
      const auto r = kernels::recombine(mesh, kernels::RecombineParams{});
      EXPECT_EQ(r.mesh.num_cells(type), 1u);
      EXPECT_EQ(r.mesh.num_cells(), 1u);
      ++cases;
    }
  EXPECT_EQ(cases, kernels::templates(type).size() * syms.size());
}

INSTANTIATE_TEST_SUITE_P(AllCells, SingleCell,
                         ::testing::Combine(::testing::Values(static_cast<int>(CellType::Hex), static_cast<int>(CellType::Prism),
                                                              static_cast<int>(CellType::Pyramid)),
                                            ::testing::Values(0.0, 0.08)));

void expect_all_hexes(const TetMesh& mesh, std::size_t expected) {
  const auto r = kernels::recombine(mesh, kernels::RecombineParams{});
  EXPECT_EQ(r.stats.cells[static_cast<int>(CellType::Hex)], expected);
  EXPECT_EQ(r.mesh.hexes.size(), expected);
  EXPECT_EQ(r.mesh.tets.size(), 0u);
  EXPECT_EQ(r.mesh.prisms.size() + r.mesh.pyramids.size(), 0u);
  EXPECT_DOUBLE_EQ(r.stats.hnbr, 1.0);
  EXPECT_NEAR(r.stats.hvol, 1.0, 1e-12);
  EXPECT_GT(r.stats.sj_min, 0.0);
  const auto census = census_cell_volumes(r.mesh);
  EXPECT_EQ(census.nonpositive, 0u);
  // Every hex is a distinct set of corners.
  std::set<std::array<index_t, 8>> distinct;
  for (auto h : r.mesh.hexes) {
    std::sort(h.begin(), h.end());
    distinct.insert(h);
  }
  EXPECT_EQ(distinct.size(), expected);
}

TEST(RecombineGrid, KuhnAndAlternatingGrids) {
  expect_all_hexes(datasets::make_structured_grid(5, 4, 3), 60);
  expect_all_hexes(datasets::make_structured_grid(4, 4, 4, 1.0, Vec3::Zero(), datasets::CubeSplit::Alternating5), 64);
}

// Far from unit size (edges of 1e-80, whose fourth powers are no normal doubles, and of 1e60)
// the matcher's shortcuts must not drop what its final tests accept: the same candidates.
TEST(RecombineGrid, CandidatesDoNotDependOnTheScale) {
  test::RandomGridOptions o;
  o.n = 4;
  o.seed = 7;
  o.perturbation = 0.15;
  const TetMesh unit = test::make_random_decomposition_grid(o);
  // As sets: scaling rounds the coordinates anew, which may reorder candidates of nearly equal error.
  auto primitives = [](const TetMesh& m) {
    std::set<std::pair<CellType, std::array<index_t, 7>>> out;
    for (const Candidate& c : kernels::match_candidates(m, build_tet_adjacency(m), {})) out.insert({c.type, c.tets});
    return out;
  };
  const auto ref = primitives(unit);
  ASSERT_GT(ref.size(), 64u);
  for (double scale : {1e-80, 1e60}) {
    TetMesh m = unit;
    for (Vec3& p : m.points) p *= scale;
    EXPECT_EQ(primitives(m), ref) << scale;
  }
}

TEST(RecombineGrid, RandomDecompositionsRecombineToAllHexes) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    test::RandomGridOptions o;
    o.n = 5;
    o.seed = seed;
    expect_all_hexes(test::make_random_decomposition_grid(o), 125);
    o.perturbation = 0.1;
    expect_all_hexes(test::make_random_decomposition_grid(o), 125);
  }
}

TEST(RecombineGrid, FaceSliversAreMerged) {
  test::RandomGridOptions o;
  o.n = 4;
  o.sliver_probability = 0.5;
  o.seed = 3;
  const TetMesh mesh = test::make_random_decomposition_grid(o);
  const auto r = kernels::recombine(mesh, kernels::RecombineParams{});
  EXPECT_EQ(r.mesh.hexes.size(), 64u);
  EXPECT_EQ(r.mesh.tets.size(), 0u);
  EXPECT_GT(r.stats.merged_slivers, 0u);
  std::size_t with_slivers = 0;
  for (std::size_t k = 1; k < r.stats.hex_slivers.size(); ++k) with_slivers += r.stats.hex_slivers[k];
  EXPECT_GT(with_slivers, 0u);
  EXPECT_NEAR(r.stats.hvol, 1.0, 1e-12);
}

// A primitive's matches all start from its canonical root, whose list is deduplicated: no tet
// set may come out twice, on unstructured TetGen meshes (many overlapping hexes, prisms and
// pyramids) as on a grid with face slivers.
TEST(RecombineMatching, NoPrimitiveComesOutTwice) {
  test::RandomGridOptions o;
  o.n = 5;
  o.sliver_probability = 0.5;
  o.perturbation = 0.05;
  o.seed = 11;
  datasets::ModelTetsParams p;
  p.target_tets = 8000;
  const std::vector<TetMesh> meshes = {datasets::make_model_tets("cylinder", p).mesh,
                                       datasets::make_model_tets("lblock", p).mesh, test::make_random_decomposition_grid(o)};
  for (const TetMesh& mesh : meshes) {
    const auto cands = kernels::match_candidates(mesh, build_tet_adjacency(mesh), kernels::RecombineParams{});
    std::set<std::pair<CellType, std::array<index_t, 7>>> seen;
    std::array<std::size_t, 4> per_type{};
    for (const Candidate& c : cands) {
      seen.insert({c.type, c.tets});
      ++per_type[static_cast<std::size_t>(c.type)];
    }
    EXPECT_EQ(seen.size(), cands.size()) << mesh.tets.size() << " tets";
    for (CellType t : {CellType::Hex, CellType::Prism, CellType::Pyramid})
      EXPECT_GT(per_type[static_cast<std::size_t>(t)], 10u) << mesh.tets.size() << " tets";
    EXPECT_TRUE(std::is_sorted(cands.begin(), cands.end(), kernels::precedes));
  }
}

// A Morton-numbered mesh is matched as it is, any other on a Morton-numbered copy: both paths
// give the same candidates, up to the numbering.
TEST(RecombineMatching, MortonNumberedMeshNeedsNoCopy) {
  datasets::ModelTetsParams p;
  p.target_tets = 8000;
  const TetMesh mesh = datasets::make_model_tets("cylinder", p).mesh;
  ASSERT_FALSE(is_morton_ordered(mesh));
  const MortonRenumbering r = renumber_along_morton(mesh);
  ASSERT_TRUE(is_morton_ordered(r.mesh));
  const auto via_copy = kernels::match_candidates(mesh, build_tet_adjacency(mesh), kernels::RecombineParams{});
  const auto direct = kernels::match_candidates(r.mesh, build_tet_adjacency(r.mesh), kernels::RecombineParams{});
  ASSERT_EQ(direct.size(), via_copy.size());
  ASSERT_GT(direct.size(), 1000u);
  // The copy's candidates in the renumbered mesh's numbering.
  std::set<std::tuple<CellType, std::array<index_t, 8>, std::vector<TetId>, double>> a, b;
  for (const Candidate& c : via_copy) {
    std::array<index_t, 8> corners = c.corners;
    for (int k = 0; k < kernels::num_corners(c.type); ++k) corners[static_cast<std::size_t>(k)] = r.new_vertex[corners[static_cast<std::size_t>(k)]];
    std::vector<TetId> tets;
    for (int i = 0; i < c.num_tets; ++i) tets.push_back(r.new_tet[c.tets[static_cast<std::size_t>(i)]]);
    std::sort(tets.begin(), tets.end());
    a.insert({c.type, corners, tets, c.error});
  }
  for (const Candidate& c : direct)
    b.insert({c.type, c.corners, std::vector<TetId>(c.tets.begin(), c.tets.begin() + c.num_tets), c.error});
  EXPECT_EQ(a, b);
}

TEST(RecombineGrid, PrismsAndPyramidsWithoutHexes) {
  // A Kuhn cube is 2 prisms (3 tets each, split by the plane through its diagonal 0-6 and the
  // edge 4-... ) or other combinations: with hexes off, every tet must end in a prism or pyramid.
  const TetMesh mesh = datasets::make_structured_grid(3, 3, 3);
  kernels::RecombineParams p;
  p.hexes = false;
  const auto r = kernels::recombine(mesh, p);
  EXPECT_EQ(r.mesh.hexes.size(), 0u);
  EXPECT_GT(r.mesh.prisms.size(), 0u);
  EXPECT_EQ(3 * r.mesh.prisms.size() + 2 * r.mesh.pyramids.size() + r.mesh.tets.size(), mesh.tets.size());
  EXPECT_EQ(census_cell_volumes(r.mesh).nonpositive, 0u);
  // Kuhn: 6 tets around the diagonal form 2 prisms per cube.
  EXPECT_EQ(r.mesh.prisms.size(), 2u * 27u);
}

// The smallest case of an inverted prism corner that `hexflow check` found in a recombined
// bracket (recombine --max-angle 60): three positive tets whose prism is twisted about its axis,
// so one corner tet (corner + its three edge neighbours) is negative. The cell volume agrees with
// the tets' and the quads pass a 60 degree angle bound, so only a per-corner sign test drops it.
TEST(RecombineValidity, TwistedPrismWithAnInvertedCornerIsNoCandidate) {
  TetMesh mesh;
  mesh.points = {{0.24716422398351673, 0.28045446811363284, 1.4008327592868202},
                 {0.2802492758719658, 0.2868752661300773, 1.3663610048405461},
                 {0.2878876894693376, 0.269302408896283, 1.378201989903646},
                 {0.23813933640512375, 0.2627427557495453, 1.3411446120126178},
                 {0.2879999965820067, 0.29825298375499154, 1.3505638294339666},
                 {0.3000000039949602, 0.27000003860984084, 1.3500000017004343}};
  mesh.tets = {{3, 5, 1, 2}, {3, 5, 4, 1}, {0, 3, 1, 2}};
  for (TetId t = 0; t < mesh.num_tets(); ++t) ASSERT_GT(mesh.volume(t), 0);
  kernels::RecombineParams p;
  p.max_angle_deviation_deg = 60;
  for (const Candidate& c : kernels::match_candidates(mesh, build_tet_adjacency(mesh), p))
    EXPECT_NE(c.type, CellType::Prism);  // a pyramid of two of the tets is fine
  const auto r = kernels::recombine(mesh, p);
  EXPECT_EQ(r.mesh.prisms.size(), 0u);
  const auto check = kernels::check_hexdom(r.mesh);
  EXPECT_TRUE(check.ok()) << check.summary();
}

}  // namespace
}  // namespace hexflow
