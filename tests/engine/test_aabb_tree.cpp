#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <random>

#include "hexflow/engine/aabb_tree.h"

namespace hexflow {
namespace {

std::vector<BoundingBox> random_boxes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0, 10), size(0, 0.3);
  std::vector<BoundingBox> boxes(n);
  for (auto& b : boxes) {
    const Vec3 p(pos(rng), pos(rng), pos(rng));
    b.extend(p);
    b.extend(p + Vec3(size(rng), size(rng), size(rng)));
  }
  // Repeated centres: the median split's tie-break by id must keep the tree well defined.
  for (std::size_t i = 0; i + 1 < n; i += 97) boxes[i + 1] = boxes[i];
  return boxes;
}

std::vector<std::size_t> reported(const AabbTree& tree, const BoundingBox& q) {
  std::vector<std::size_t> out;
  tree.for_each_overlap(q, [&](std::size_t i) { out.push_back(i); });
  return out;
}

// Every overlapping box is reported once, no other (brute force over all boxes), with sizes
// around the parallel build's threshold and the leaf size.
TEST(AabbTree, OverlapQueriesMatchBruteForce) {
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 17u, 4095u, 4096u, 20000u}) {
    const auto boxes = random_boxes(n, static_cast<unsigned>(n));
    const AabbTree tree(boxes);
    ASSERT_EQ(tree.size(), n);
    std::vector<std::size_t> order(tree.order().begin(), tree.order().end());
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(order[i], i) << "order() is not a permutation, n " << n;
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::size_t> pick(0, n ? n - 1 : 0);
    for (int q = 0; q < 200 && n; ++q) {
      BoundingBox query = boxes[pick(rng)];
      query.extend(query.max + Vec3(0.5, 0.2, 0.1) * (q % 3));
      auto got = reported(tree, query);
      std::sort(got.begin(), got.end());
      ASSERT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end()) << "an item reported twice";
      std::vector<std::size_t> want;
      for (std::size_t i = 0; i < n; ++i)
        if (AabbTree::overlaps(boxes[i], query)) want.push_back(i);
      ASSERT_EQ(got, want) << "n " << n << " query " << q;
    }
  }
}

// The parallel build makes the same tree at any thread count: the same leaf order and the same
// order of reported items.
TEST(AabbTree, TreeDoesNotDependOnThreadCount) {
  const auto boxes = random_boxes(50000, 11);
  auto build = [&](int threads) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return AabbTree(boxes);
  };
  const AabbTree one = build(1), many = build(4);
  ASSERT_TRUE(std::equal(one.order().begin(), one.order().end(), many.order().begin(), many.order().end()));
  for (std::size_t i = 0; i < boxes.size(); i += 1000) EXPECT_EQ(reported(one, boxes[i]), reported(many, boxes[i]));
}

}  // namespace
}  // namespace hexflow
