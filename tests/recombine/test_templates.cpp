// The templates come out of the enumeration with the counts of docs Sec. 8.1-8.2 (paper Fig. 11).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow {
namespace {

using kernels::templates;

TEST(RecombineTemplates, SymmetryGroups) {
  EXPECT_EQ(kernels::cell_symmetries(CellType::Hex).size(), 48u);
  EXPECT_EQ(kernels::cell_symmetries(CellType::Prism).size(), 12u);
  EXPECT_EQ(kernels::cell_symmetries(CellType::Pyramid).size(), 8u);
}

// The inline corner and quad counts agree with the cell tables they abbreviate.
TEST(RecombineTemplates, CornerAndQuadCountsMatchTheCellTables) {
  for (CellType t : kAllCellTypes) {
    EXPECT_EQ(kernels::num_corners(t), cell_info(t).num_vertices);
    if (t != CellType::Tet) {
      EXPECT_EQ(kernels::num_quads(t), static_cast<int>(kernels::quad_faces(t).size()));
    }
  }
  EXPECT_EQ(kernels::num_quads(CellType::Tet), 0);
}

TEST(RecombineTemplates, HexDecompositionCounts) {
  const auto decs = kernels::enumerate_decompositions(CellType::Hex);
  EXPECT_EQ(decs.size(), 182u);  // 74 triangulations + 108 with an interior sliver
  std::size_t without_sliver = 0;
  for (const auto& d : decs) {
    EXPECT_GE(d.tets.size(), 5u);
    EXPECT_LE(d.tets.size(), 7u);
    EXPECT_EQ(d.num_slivers, d.tets.size() == 7 ? 1 : 0);
    without_sliver += d.num_slivers == 0 ? 1 : 0;
  }
  EXPECT_EQ(without_sliver, 74u);
  const auto& ts = templates(CellType::Hex);
  ASSERT_EQ(ts.size(), 10u);
  std::vector<std::pair<std::size_t, std::size_t>> got, want = {{5, 2},  {6, 24}, {6, 24}, {6, 12}, {6, 8},
                                                                {6, 4},  {7, 48}, {7, 24}, {7, 24}, {7, 12}};
  for (const auto& t : ts) got.push_back({t.rep.tets.size(), t.instances});
  EXPECT_EQ(got, want);
  for (std::size_t i = 0; i < ts.size(); ++i) EXPECT_EQ(ts[i].name, "H" + std::to_string(i));
}

TEST(RecombineTemplates, TemplateStructure) {
  for (CellType type : {CellType::Hex, CellType::Prism, CellType::Pyramid}) {
    for (const auto& t : templates(type)) {
      const std::size_t n = t.rep.tets.size();
      // A connected tree plus closing arcs; free facets = boundary triangles of the cell.
      std::size_t tree = 0;
      for (const auto& s : t.steps) tree += s.tree ? 1 : 0;
      EXPECT_EQ(tree, n - 1) << t.name;
      const std::size_t boundary = type == CellType::Hex ? 12 : type == CellType::Prism ? 8 : 6;
      EXPECT_EQ(4 * n - 2 * t.steps.size(), boundary) << t.name;
      EXPECT_FALSE(t.flat[0]) << "the root must be a regular tet";
      // Every corner label is reached.
      std::set<int> labels;
      for (const auto& tet : t.rep.tets) labels.insert(tet.begin(), tet.end());
      EXPECT_EQ(labels.size(), kernels::ideal_corners(type).size()) << t.name;
      // Each quad's halves are owned by two different tets.
      for (const auto& q : t.quads) EXPECT_NE(q[0].node, q[1].node) << t.name;
    }
  }
  // The 5-tet template is the central tet with 4 corner tets: the root has degree 4.
  const auto& h0 = templates(CellType::Hex)[0];
  EXPECT_EQ(std::count_if(h0.steps.begin(), h0.steps.end(), [](const auto& s) { return s.from == 0; }), 4);
  // The 7-tet ones have their interior sliver, flagged.
  for (std::size_t i = 6; i < 10; ++i) {
    const auto& f = templates(CellType::Hex)[i].flat;
    EXPECT_EQ(std::count(f.begin(), f.end(), 1), 1);
  }
}

TEST(RecombineTemplates, RootOrbits) {
  for (CellType type : {CellType::Hex, CellType::Prism, CellType::Pyramid})
    for (const auto& t : templates(type)) {
      ASSERT_EQ(t.root_orbit.size(), t.rep.tets.size()) << t.name;
      EXPECT_EQ(t.root_orbit[0], 1) << t.name;
      // A relabelling that keeps the tet set keeps adjacency: orbit nodes have the root's degree
      // and are regular like it.
      auto degree = [&](std::size_t i) {
        std::size_t d = 0;
        for (const auto& s : t.steps) d += (s.from == i || s.to == i) ? 1 : 0;
        return d;
      };
      for (std::size_t i = 0; i < t.rep.tets.size(); ++i)
        if (t.root_orbit[i]) {
          EXPECT_EQ(degree(i), degree(0)) << t.name << " node " << i;
          EXPECT_FALSE(t.flat[i]) << t.name << " node " << i;
        }
    }
  // The 5-tet hex's central tet and the prism's middle tet are unique; the pyramid's two tets
  // are mirror images (through the plane of the base diagonal).
  const auto& h0 = templates(CellType::Hex)[0].root_orbit;
  EXPECT_EQ(std::count(h0.begin(), h0.end(), 1), 1);
  const auto& p0 = templates(CellType::Prism)[0].root_orbit;
  EXPECT_EQ(std::count(p0.begin(), p0.end(), 1), 1);
  const auto& y0 = templates(CellType::Pyramid)[0].root_orbit;
  EXPECT_EQ(std::count(y0.begin(), y0.end(), 1), 2);
}

// The root labellings are one per orbit of the symmetries fixing the decomposition and its root,
// recomputed here by brute force: every one of the 24 labellings of the root is a kept one
// composed with such a symmetry, for exactly one kept one.
TEST(RecombineTemplates, RootLabellingsAreOnePerSymmetryOrbit) {
  auto masks = [](const std::vector<kernels::LabelTet>& tets, const std::array<std::uint8_t, 8>& s) {
    std::multiset<int> m;
    for (const auto& t : tets) m.insert((1 << s[t[0]]) | (1 << s[t[1]]) | (1 << s[t[2]]) | (1 << s[t[3]]));
    return m;
  };
  for (CellType type : {CellType::Hex, CellType::Prism, CellType::Pyramid})
    for (const auto& t : templates(type)) {
      const auto& root = t.rep.tets[0];
      std::array<std::uint8_t, 8> id{};
      for (std::uint8_t k = 0; k < 8; ++k) id[k] = k;
      const auto own = masks(t.rep.tets, id);
      std::vector<kernels::LabelTet> group;  // on root positions
      for (const auto& s : kernels::cell_symmetries(type)) {
        if (masks(t.rep.tets, s) != own) continue;
        kernels::LabelTet g{};
        bool fixes_root = true;
        for (std::size_t k = 0; k < 4; ++k) {
          const auto it = std::find(root.begin(), root.end(), s[root[k]]);
          fixes_root = fixes_root && it != root.end();
          if (it != root.end()) g[k] = static_cast<std::uint8_t>(it - root.begin());
        }
        if (fixes_root) group.push_back(g);
      }
      ASSERT_FALSE(group.empty()) << t.name;  // the identity
      EXPECT_EQ(t.root_labellings.size() * group.size(), 24u) << t.name;
      kernels::LabelTet p = {0, 1, 2, 3};
      do {
        int hits = 0;
        for (const auto& g : group)
          hits += static_cast<int>(std::count(t.root_labellings.begin(), t.root_labellings.end(),
                                              kernels::LabelTet{p[g[0]], p[g[1]], p[g[2]], p[g[3]]}));
        EXPECT_EQ(hits, 1) << t.name;
      } while (std::next_permutation(p.begin(), p.end()));
    }
  // The 5-tet hex's 24 symmetries all fix its central tet and permute its corners every way.
  EXPECT_EQ(templates(CellType::Hex)[0].root_labellings.size(), 1u);
}

TEST(RecombineTemplates, EveryQuadCornerIsTestedOnceAsSoonAsItsLabelsAreKnown) {
  for (CellType type : {CellType::Hex, CellType::Prism, CellType::Pyramid})
    for (const auto& t : templates(type)) {
      std::multiset<std::array<std::uint8_t, 3>> all, tested;
      for (const auto& q : kernels::quad_faces(type))
        for (std::size_t k = 0; k < 4; ++k) all.insert({q[k], q[(k + 1) % 4], q[(k + 3) % 4]});
      int known = 0;
      for (std::uint8_t l : t.rep.tets[0]) known |= 1 << l;
      auto check = [&](const std::vector<std::array<std::uint8_t, 3>>& corners, int before, int after) {
        for (const auto& c : corners) {
          const int m = (1 << c[0]) | (1 << c[1]) | (1 << c[2]);
          EXPECT_EQ(after & m, m) << t.name;   // known here
          EXPECT_NE(before & m, m) << t.name;  // and not earlier
          tested.insert(c);
        }
      };
      check(t.root_corners, 0, known);
      ASSERT_EQ(t.step_corners.size(), t.steps.size()) << t.name;
      for (std::size_t s = 0; s < t.steps.size(); ++s) {
        const int before = known;
        if (t.steps[s].tree) known |= 1 << t.steps[s].apex;
        check(t.step_corners[s], before, known);
      }
      EXPECT_EQ(tested, all) << t.name;
    }
}

TEST(RecombineTemplates, PrismAndPyramid) {
  const auto prisms = kernels::enumerate_decompositions(CellType::Prism);
  EXPECT_EQ(prisms.size(), 6u);
  for (const auto& d : prisms) EXPECT_EQ(d.tets.size(), 3u);
  ASSERT_EQ(templates(CellType::Prism).size(), 1u);
  EXPECT_EQ(templates(CellType::Prism)[0].instances, 6u);
  const auto pyramids = kernels::enumerate_decompositions(CellType::Pyramid);
  EXPECT_EQ(pyramids.size(), 2u);
  for (const auto& d : pyramids) EXPECT_EQ(d.tets.size(), 2u);
  ASSERT_EQ(templates(CellType::Pyramid).size(), 1u);
  EXPECT_EQ(templates(CellType::Pyramid)[0].instances, 2u);
}

// Every labelled instance is the image of its class representative under some symmetry, and
// every decomposition is consistent with the diagonals it reports.
TEST(RecombineTemplates, InstancesAreSymmetricImages) {
  const auto decs = kernels::enumerate_decompositions(CellType::Hex);
  const auto syms = kernels::cell_symmetries(CellType::Hex);
  auto masks = [](const std::vector<kernels::LabelTet>& tets, const std::array<std::uint8_t, 8>& p) {
    std::vector<int> m;
    for (const auto& t : tets) m.push_back((1 << p[t[0]]) | (1 << p[t[1]]) | (1 << p[t[2]]) | (1 << p[t[3]]));
    std::sort(m.begin(), m.end());
    return m;
  };
  std::array<std::uint8_t, 8> id = {0, 1, 2, 3, 4, 5, 6, 7};
  std::size_t total = 0;
  for (const auto& t : templates(CellType::Hex)) {
    std::set<std::vector<int>> images;
    for (const auto& s : syms) images.insert(masks(t.rep.tets, s));
    EXPECT_EQ(images.size(), t.instances) << t.name;
    total += images.size();
    for (const auto& d : decs)
      if (images.count(masks(d.tets, id))) --total;
  }
  EXPECT_EQ(total, 0u);
}

}  // namespace
}  // namespace hexflow
