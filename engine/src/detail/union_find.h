/// detail: a small union-find with path halving and union by size (engine-internal).
#pragma once
#include <numeric>
#include <vector>

#include "hexflow/engine/index.h"

namespace hexflow::detail {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n), size_(n, 1), sets_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  index_t find(index_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  bool unite(index_t a, index_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    --sets_;
    return true;
  }
  std::size_t num_sets() const { return sets_; }

 private:
  std::vector<index_t> parent_;
  std::vector<index_t> size_;
  std::size_t sets_;
};

}  // namespace hexflow::detail
