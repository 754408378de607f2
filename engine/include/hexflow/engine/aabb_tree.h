/// AabbTree: a bounding-volume hierarchy over boxes (triangles, tets), for overlap queries.
#pragma once
#include <span>
#include <utility>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Median-split binary tree over item boxes; leaves hold up to kLeafSize items. Deterministic:
/// the tree, and so the order in which a query reports items, does not depend on the thread
/// count (the build runs the two halves of large nodes in parallel).
class AabbTree {
 public:
  static constexpr std::size_t kLeafSize = 4;

  AabbTree() = default;
  explicit AabbTree(std::vector<BoundingBox> boxes);

  /// Calls f(item) for every item whose box overlaps `query` (closed boxes).
  template <class F>
  void for_each_overlap(const BoundingBox& query, F&& f) const {
    if (nodes_.empty()) return;
    std::size_t stack[64];
    std::size_t top = 0;
    stack[top++] = 0;
    while (top) {
      const Node& n = nodes_[stack[--top]];
      if (!overlaps(n.box, query)) continue;
      if (n.count) {
        for (std::size_t k = n.first; k < n.first + n.count; ++k)
          if (overlaps(slot_boxes_[k], query)) f(items_[k]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.right;
      }
    }
  }
  std::size_t size() const { return boxes_.size(); }
  const BoundingBox& box(std::size_t item) const { return boxes_[item]; }
  /// The items leaf by leaf: neighbours in space are near each other here, so queries made in
  /// this order walk the same nodes one after another.
  std::span<const std::size_t> order() const { return items_; }

  static bool overlaps(const BoundingBox& a, const BoundingBox& b) {
    return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() && b.min.y() <= a.max.y() &&
           a.min.z() <= b.max.z() && b.min.z() <= a.max.z();
  }

 private:
  struct Node {
    BoundingBox box;
    std::size_t first = 0;  ///< leaf: first item slot; inner: index of the left child
    std::size_t right = 0;  ///< inner: index of the right child
    std::size_t count = 0;  ///< items in a leaf, 0 for inner nodes
  };
  struct SubtreeSizes {                           // nodes of a subtree over n items
    std::vector<std::pair<std::size_t, std::size_t>> memo;  // (n, nodes), sorted
    std::size_t count(std::size_t items);          // computes and remembers
    std::size_t operator()(std::size_t items) const;  // looks up what count() remembered
  };
  void build(std::size_t node, std::size_t first, std::size_t count, const std::vector<Vec3>& centre,
             const SubtreeSizes& sizes);

  std::vector<BoundingBox> boxes_;       // by item
  std::vector<std::size_t> items_;       // by slot
  std::vector<BoundingBox> slot_boxes_;  // by slot: a leaf's boxes side by side
  std::vector<Node> nodes_;              // pre-order: a node's left subtree follows it
};

}  // namespace hexflow
