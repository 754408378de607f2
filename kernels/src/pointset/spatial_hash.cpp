#include "hexflow/kernels/pointset/spatial_hash.h"

#include <oneapi/tbb/parallel_for.h>

#include <bit>
#include <cmath>
#include <limits>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kBits = 21;  // per axis; 3 x 21 = 63 bits, so a key is never kEmpty
constexpr std::int64_t kMaxCell = (std::int64_t{1} << 20);

std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  // Cells are offset by 1 so that the -1 neighbours of cell 0 stay non-negative.
  return (static_cast<std::uint64_t>(x + 1) << (2 * kBits)) | (static_cast<std::uint64_t>(y + 1) << kBits) |
         static_cast<std::uint64_t>(z + 1);
}
}  // namespace

CellMinHash::CellMinHash(std::size_t items)
    : keys_(std::bit_ceil(std::max<std::size_t>(16, 2 * items))),
      mins_(keys_.size()),
      filter_(std::bit_ceil(std::max<std::size_t>(64, 16 * items)) / 64),
      mask_(keys_.size() - 1),
      filter_shift_(64 - std::countr_zero(64 * filter_.size())) {
  // Before any insert; the parallel_for's end publishes these plain stores to every thread.
  oneapi::tbb::parallel_for(Range(0, keys_.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) keys_[i] = kEmpty, mins_[i] = kNone;
  });
  oneapi::tbb::parallel_for(Range(0, filter_.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) filter_[i] = 0;
  });
}

std::size_t CellMinHash::filter_bit(std::uint64_t key) const {
  // Another multiplier than slot()'s, the top bits: independent of the slot.
  return static_cast<std::size_t>((key * 0xC2B2AE3D27D4EB4Full) >> filter_shift_);
}

std::size_t CellMinHash::slot(std::uint64_t key) const {
  // Fibonacci hashing: spreads neighbouring cells over the table.
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
}

void CellMinHash::insert(std::uint64_t key, std::uint32_t item) {
  for (std::size_t s = slot(key), probes = 0;; s = (s + 1) & mask_, ++probes) {
    HEXFLOW_ASSERT(probes <= mask_);
    std::atomic_ref<std::uint64_t> slot_key(keys_[s]);
    std::uint64_t k = slot_key.load(std::memory_order_acquire);
    if (k == kEmpty && slot_key.compare_exchange_strong(k, key, std::memory_order_acq_rel)) {
      k = key;
      const std::size_t b = filter_bit(key);  // once per key: by the thread that placed it
      std::atomic_ref<std::uint64_t>(filter_[b >> 6]).fetch_or(std::uint64_t{1} << (b & 63), std::memory_order_relaxed);
    }
    if (k != key) continue;
    std::atomic_ref<std::uint32_t> min(mins_[s]);
    std::uint32_t cur = min.load(std::memory_order_relaxed);
    while (item < cur && !min.compare_exchange_weak(cur, item, std::memory_order_relaxed)) {
    }
    return;
  }
}

std::uint32_t CellMinHash::find(std::uint64_t key) const {
  // Only after every insert returned (a barrier between): plain reads see the final values.
  const std::size_t b = filter_bit(key);
  if (!((filter_[b >> 6] >> (b & 63)) & 1)) return kNone;  // never inserted
  for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
    const std::uint64_t k = keys_[s];
    if (k == key) return mins_[s];
    if (k == kEmpty) return kNone;
  }
}

Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance) {
  const std::size_t n = points.size();
  HEXFLOW_ASSERT(n < kNone);
  Deduplication out;
  if (n == 0) return out;
  const BoundingBox box = bounding_box(points);
  const Vec3 extent = box.max - box.min;
  double cell = tolerance / std::sqrt(3.0);
  cell = std::max(cell, extent.maxCoeff() / static_cast<double>(kMaxCell - 2));
  if (!(cell > 0)) cell = 1;  // all points coincide
  auto cell_of = [&](const Vec3& p) {
    std::array<std::int64_t, 3> c;
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((p[d] - box.min[d]) / cell)), 0,
                                      kMaxCell - 1);
    return c;
  };
  CellMinHash hash(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto c = cell_of(points[i]);
      hash.insert(pack(c[0], c[1], c[2]), static_cast<std::uint32_t>(i));
    }
  });
  // First step: the smallest cell minimum within the tolerance (the own cell's always counts).
  NoInitVector<std::uint32_t> step(n);  // every entry written below
  const double tol2 = tolerance * tolerance;
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto c = cell_of(points[i]);
      std::uint32_t best = hash.find(pack(c[0], c[1], c[2]));
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const std::uint32_t m = hash.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
            if (m < best && (points[m] - points[i]).squaredNorm() <= tol2) best = m;
          }
      step[i] = best;
    }
  });
  out.representative.resize(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      std::uint32_t x = step[i];
      while (step[x] != x) x = step[x];  // ids decrease along a chain: it ends
      out.representative[i] = x;
    }
  });
  for (std::size_t i = 0; i < n; ++i)
    if (step[i] == i) out.kept.push_back(static_cast<std::uint32_t>(i));
  return out;
}

}  // namespace hexflow::kernels
