#include "hexflow/engine/spatial_order.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <utility>

#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr double kCells = double((1u << 21) - 1);

std::uint64_t spread_bits(std::uint64_t v) {  // bit b of v to bit 3b
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

MortonCoder::MortonCoder(const BoundingBox& box) {
  lo_ = box.empty() ? Vec3::Zero() : box.min;
  scale_ = box.extent().cwiseMax(Vec3::Constant(1e-300)).cwiseInverse() * kCells;
}

std::uint64_t MortonCoder::operator()(const Vec3& x) const {
  // Clamped, so that a point off the box (or NaN) still gets a key in range.
  auto cell = [&](int d) {
    const double f = (x[d] - lo_[d]) * scale_[d];
    return std::uint64_t(f >= 0 ? std::min(f, kCells) : 0.0);
  };
  return spread_bits(cell(0)) | spread_bits(cell(1)) << 1 | spread_bits(cell(2)) << 2;
}

std::vector<index_t> order_by_key(std::span<const std::uint64_t> key) {
  std::vector<std::pair<std::uint64_t, index_t>> pairs(key.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) pairs[i] = {key[i], static_cast<index_t>(i)};
  });
  oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // pairs are unique: deterministic
  std::vector<index_t> order(key.size());
  oneapi::tbb::parallel_for(Range(0, key.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) order[i] = pairs[i].second;
  });
  return order;
}

std::vector<index_t> rank_by_key(std::span<const std::uint64_t> key) {
  const std::vector<index_t> order = order_by_key(key);
  std::vector<index_t> rank(order.size());
  oneapi::tbb::parallel_for(Range(0, order.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) rank[order[i]] = static_cast<index_t>(i);
  });
  return rank;
}

}  // namespace hexflow
