// Morton keys and orders: order_by_key against a stable sort, the renumbering's permutations and
// its fixed point (a renumbered mesh is kept as it is, and is_morton_ordered says so).
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/spatial_order.h"

namespace hexflow {
namespace {

std::vector<index_t> stable_order(const std::vector<std::uint64_t>& key) {
  std::vector<index_t> order(key.size());
  std::iota(order.begin(), order.end(), index_t{0});
  std::stable_sort(order.begin(), order.end(), [&](index_t a, index_t b) { return key[a] < key[b]; });
  return order;
}

TEST(SpatialOrder, OrderByKeyIsTheStableSortAtAnyThreadCount) {
  std::mt19937_64 rng(7);
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{100000}}) {
    std::vector<std::uint64_t> key(n);
    for (auto& k : key) k = rng() % (n / 3 + 1);  // many ties
    const auto ref = stable_order(key);
    for (int threads : {1, 4}) {
      oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
      EXPECT_EQ(order_by_key(key), ref) << n;
    }
    // Already in order (ties included): the identity, by the shortcut that skips the sort.
    std::sort(key.begin(), key.end());
    std::vector<index_t> identity(n);
    std::iota(identity.begin(), identity.end(), index_t{0});
    EXPECT_EQ(order_by_key(key), identity) << n;
    const auto rank = inverse_permutation(ref);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(rank[ref[i]], i);
  }
}

TEST(SpatialOrder, RenumberingIsAPermutationAndItsOwnFixedPoint) {
  TetMesh m = datasets::make_structured_grid(9, 7, 6, 0.3);
  std::mt19937 rng(3);
  std::shuffle(m.tets.begin(), m.tets.end(), rng);
  EXPECT_FALSE(is_morton_ordered(m));
  const MortonRenumbering r = renumber_along_morton(m);
  ASSERT_EQ(r.mesh.points.size(), m.points.size());
  ASSERT_EQ(r.mesh.tets.size(), m.tets.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    ASSERT_EQ(r.new_vertex[r.old_vertex[i]], i);
    ASSERT_EQ(r.mesh.points[i], m.points[r.old_vertex[i]]);
  }
  for (std::size_t t = 0; t < m.tets.size(); ++t) {
    ASSERT_EQ(r.new_tet[r.old_tet[t]], t);
    for (unsigned k = 0; k < 4; ++k) ASSERT_EQ(r.old_vertex[r.mesh.tets[t][k]], m.tets[r.old_tet[t]][k]);  // same corner order
  }
  // Keys along the new numbering never decrease: renumbering again changes nothing.
  EXPECT_TRUE(is_morton_ordered(r.mesh));
  const MortonRenumbering again = renumber_along_morton(r.mesh);
  EXPECT_EQ(again.mesh.points, r.mesh.points);
  EXPECT_EQ(again.mesh.tets, r.mesh.tets);
  // One tet out of place is enough to need a copy.
  TetMesh swapped = r.mesh;
  std::swap(swapped.tets.front(), swapped.tets.back());
  EXPECT_FALSE(is_morton_ordered(swapped));
}

}  // namespace
}  // namespace hexflow
