/// Deduplication of nearly coincident points (the lattice points found by several tets) with a
/// lock-free concurrent spatial hash: cells of side <= tolerance / sqrt(3) keyed by their
/// quantized position, each holding the smallest point id inserted into it (atomic min).
/// Every point then maps to the smallest cell minimum within the tolerance among its 27
/// neighbouring cells, and chains are followed to a fixed point. The result depends only on
/// the points and their order, never on the thread count or on the insertion order.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/geometry.h"
#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels {

/// Open-addressing table from a 63-bit cell key to the smallest item id inserted with it. A slot
/// holds the item id alone (4 bytes): its key is `key_of(item)`, recomputed where needed (the
/// deduplication reads the point anyway). One word per slot instead of a key and a value halves
/// the cache misses of an insert and shrinks the table the construction clears to a third,
/// which is what kept the inserts memory-bound at 2 threads. A bit filter of the keys (16 bits
/// per item, a second hash) answers most lookups of empty cells without touching the table.
template <class KeyOf>
class CellMinHash {
 public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  /// `key_of(item)` must be a pure function; keys of different items may be equal.
  CellMinHash(std::size_t items, KeyOf key_of)
      : key_of_(std::move(key_of)),
        slots_(std::bit_ceil(std::max<std::size_t>(16, 2 * items))),
        filter_(std::bit_ceil(std::max<std::size_t>(64, 16 * items)) / 64),
        mask_(slots_.size() - 1),
        filter_shift_(64 - std::countr_zero(64 * filter_.size())) {
    // Before any insert; the parallel_for's end publishes these plain stores to every thread.
    using Range = oneapi::tbb::blocked_range<std::size_t>;
    oneapi::tbb::parallel_for(Range(0, slots_.size(), kGrainCheap), [&](const Range& r) {
      std::fill(slots_.begin() + static_cast<std::ptrdiff_t>(r.begin()),
                slots_.begin() + static_cast<std::ptrdiff_t>(r.end()), kNone);
    });
    oneapi::tbb::parallel_for(Range(0, filter_.size(), kGrainCheap), [&](const Range& r) {
      std::fill(filter_.begin() + static_cast<std::ptrdiff_t>(r.begin()),
                filter_.begin() + static_cast<std::ptrdiff_t>(r.end()), 0);
    });
  }

  /// Thread-safe and lock-free: a CAS claims an empty slot, a CAS-min lowers a slot's item. A
  /// slot's key never changes once claimed (only smaller items of the same key replace its
  /// item), so a reader that saw a key in a slot keeps seeing it there. `key == key_of(item)`.
  void insert(std::uint64_t key, std::uint32_t item) {
    HEXFLOW_ASSERT(item != kNone);
    for (std::size_t s = slot(key), probes = 0;; s = (s + 1) & mask_, ++probes) {
      HEXFLOW_ASSERT(probes <= mask_);
      std::atomic_ref<std::uint32_t> a(slots_[s]);
      std::uint32_t cur = a.load(std::memory_order_acquire);
      for (;;) {
        if (cur == kNone) {
          if (a.compare_exchange_weak(cur, item, std::memory_order_acq_rel)) {
            const std::size_t b = filter_bit(key);  // once per key: by the thread that placed it
            std::atomic_ref<std::uint64_t>(filter_[b >> 6])
                .fetch_or(std::uint64_t{1} << (b & 63), std::memory_order_relaxed);
            return;
          }
          continue;  // cur reloaded: someone claimed the slot, perhaps for another key
        }
        if (key_of_(cur) != key) break;  // another key's slot: probe on
        if (item >= cur || a.compare_exchange_weak(cur, item, std::memory_order_acq_rel)) return;
      }
    }
  }

  /// The smallest item of `key`, or kNone; call once every insert has returned (a barrier
  /// between: plain reads then see the final values).
  std::uint32_t find(std::uint64_t key) const {
    const std::size_t b = filter_bit(key);
    if (!((filter_[b >> 6] >> (b & 63)) & 1)) return kNone;  // never inserted
    for (std::size_t s = slot(key);; s = (s + 1) & mask_) {
      const std::uint32_t item = slots_[s];
      if (item == kNone || key_of_(item) == key) return item;
    }
  }

 private:
  std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: spreads neighbouring cells over the table.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
  }
  std::size_t filter_bit(std::uint64_t key) const {
    // Another multiplier than slot()'s, the top bits: independent of the slot.
    return static_cast<std::size_t>((key * 0xC2B2AE3D27D4EB4Full) >> filter_shift_);
  }

  KeyOf key_of_;
  // Plain words accessed through std::atomic_ref: a vector of std::atomic is zeroed serially on
  // construction; these are first written by the parallel clear.
  NoInitVector<std::uint32_t> slots_;
  NoInitVector<std::uint64_t> filter_;
  std::size_t mask_;
  int filter_shift_;
};

struct Deduplication {
  NoInitVector<std::uint32_t> representative;  ///< per input point: the kept point (input id) it merges into
  std::vector<std::uint32_t> kept;             ///< input ids of the kept points, increasing
};

/// Points closer than `tolerance` (at least those closer than tolerance / sqrt(3)) merge into the
/// one with the smallest id. Cells are enlarged to keep 2^20 cells per axis at most.
Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance);

}  // namespace hexflow::kernels
