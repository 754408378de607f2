#include "hexflow/engine/aabb_tree.h"

#include <algorithm>
#include <numeric>

namespace hexflow {

AabbTree::AabbTree(std::vector<BoundingBox> boxes) : boxes_(std::move(boxes)) {
  items_.resize(boxes_.size());
  std::iota(items_.begin(), items_.end(), 0);
  if (boxes_.empty()) return;
  nodes_.reserve(2 * boxes_.size() / kLeafSize + 2);
  nodes_.push_back({});
  // Iterative build: (node, first, count) ranges split at the median of the widest axis of the
  // box centres; ties broken by item id so that the tree does not depend on sort internals.
  struct Job {
    std::size_t node, first, count;
  };
  std::vector<Job> jobs = {{0, 0, items_.size()}};
  std::vector<Vec3> centre(boxes_.size());
  for (std::size_t i = 0; i < boxes_.size(); ++i) centre[i] = 0.5 * (boxes_[i].min + boxes_[i].max);
  while (!jobs.empty()) {
    const Job j = jobs.back();
    jobs.pop_back();
    BoundingBox box, cbox;
    for (std::size_t k = j.first; k < j.first + j.count; ++k) {
      box.extend(boxes_[items_[k]]);
      cbox.extend(centre[items_[k]]);
    }
    nodes_[j.node].box = box;
    if (j.count <= kLeafSize) {
      nodes_[j.node].first = j.first;
      nodes_[j.node].count = j.count;
      continue;
    }
    int axis = 0;
    const Vec3 ext = cbox.extent();
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    const std::size_t half = j.count / 2;
    auto begin = items_.begin() + std::ptrdiff_t(j.first);
    std::nth_element(begin, begin + std::ptrdiff_t(half), begin + std::ptrdiff_t(j.count),
                     [&](std::size_t a, std::size_t b) {
                       return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
                     });
    const std::size_t left = nodes_.size();
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[j.node].first = left;
    nodes_[j.node].count = 0;
    jobs.push_back({left, j.first, half});
    jobs.push_back({left + 1, j.first + half, j.count - half});
  }
}

}  // namespace hexflow
