#include "hexflow/engine/aabb_tree.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>

#include <algorithm>
#include <numeric>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {

// Nodes below this many items are built on one thread (a task is not worth less).
constexpr std::size_t kParallelBuild = 4096;

}  // namespace

// Nodes of the subtree over `count` items: the layout is fixed by the counts alone, so the
// halves of a node are built in parallel into their own, known, ranges of the node array. The
// counts of one level differ by one at most, so the memo holds O(log n) of them.
std::size_t AabbTree::SubtreeSizes::count(std::size_t items) {
  if (items <= kLeafSize) return 1;
  const auto at = [&] { return std::lower_bound(memo.begin(), memo.end(), std::pair{items, std::size_t{0}}); };
  if (const auto it = at(); it != memo.end() && it->first == items) return it->second;
  const std::size_t nodes = 1 + count(items / 2) + count(items - items / 2);
  memo.insert(at(), {items, nodes});
  return nodes;
}

std::size_t AabbTree::SubtreeSizes::operator()(std::size_t items) const {
  if (items <= kLeafSize) return 1;
  const auto it = std::lower_bound(memo.begin(), memo.end(), std::pair{items, std::size_t{0}});
  HEXFLOW_ASSERT(it != memo.end() && it->first == items);
  return it->second;
}

AabbTree::AabbTree(std::vector<BoundingBox> boxes) : boxes_(std::move(boxes)) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t n = boxes_.size();
  items_.resize(n);
  std::iota(items_.begin(), items_.end(), 0);
  if (n == 0) return;
  std::vector<Vec3> centre(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) centre[i] = 0.5 * (boxes_[i].min + boxes_[i].max);
  });
  SubtreeSizes sizes;
  nodes_.resize(sizes.count(n));  // fills the memo the parallel build then only reads
  build(0, 0, n, centre, sizes);
  slot_boxes_.resize(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) slot_boxes_[k] = boxes_[items_[k]];
  });
}

// The node over slots [first, first + count): split at the median of the widest axis of the box
// centres, ties broken by item id so that the tree does not depend on sort internals.
void AabbTree::build(std::size_t node, std::size_t first, std::size_t count, const std::vector<Vec3>& centre,
                     const SubtreeSizes& sizes) {
  BoundingBox box, cbox;
  for (std::size_t k = first; k < first + count; ++k) {
    box.extend(boxes_[items_[k]]);
    cbox.extend(centre[items_[k]]);
  }
  Node& nd = nodes_[node];
  nd.box = box;
  if (count <= kLeafSize) {
    nd.first = first;
    nd.count = count;
    return;
  }
  int axis = 0;
  const Vec3 ext = cbox.extent();
  if (ext.y() > ext[axis]) axis = 1;
  if (ext.z() > ext[axis]) axis = 2;
  const std::size_t half = count / 2;
  auto begin = items_.begin() + std::ptrdiff_t(first);
  std::nth_element(begin, begin + std::ptrdiff_t(half), begin + std::ptrdiff_t(count), [&](std::size_t a, std::size_t b) {
    return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
  });
  nd.first = node + 1;
  nd.right = node + 1 + sizes(half);
  nd.count = 0;
  const std::size_t left = nd.first, right = nd.right;
  auto build_left = [&] { build(left, first, half, centre, sizes); };
  auto build_right = [&] { build(right, first + half, count - half, centre, sizes); };
  if (count >= kParallelBuild) {
    oneapi::tbb::parallel_invoke(build_left, build_right);
  } else {
    build_left();
    build_right();
  }
}

}  // namespace hexflow
