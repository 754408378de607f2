/// AabbTree: a bounding-volume hierarchy over boxes (triangles, tets), for overlap queries.
#pragma once
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Median-split binary tree over item boxes; leaves hold up to kLeafSize items. Deterministic.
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
          if (overlaps(boxes_[items_[k]], query)) f(items_[k]);
      } else {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }
  std::size_t size() const { return boxes_.size(); }
  const BoundingBox& box(std::size_t item) const { return boxes_[item]; }

  static bool overlaps(const BoundingBox& a, const BoundingBox& b) {
    return a.min.x() <= b.max.x() && b.min.x() <= a.max.x() && a.min.y() <= b.max.y() && b.min.y() <= a.max.y() &&
           a.min.z() <= b.max.z() && b.min.z() <= a.max.z();
  }

 private:
  struct Node {
    BoundingBox box;
    std::size_t first = 0;  ///< leaf: first item slot; inner: index of the left child (right = +1)
    std::size_t count = 0;  ///< items in a leaf, 0 for inner nodes
  };
  std::vector<BoundingBox> boxes_;
  std::vector<std::size_t> items_;
  std::vector<Node> nodes_;
};

}  // namespace hexflow
