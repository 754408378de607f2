#include "cell_table.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <bit>

#include "hexflow/engine/errors.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
// A region's table (2-4 slots of 12 bytes per item) and filter stay within a core's L2 cache.
constexpr std::size_t kItemsPerRegion = 2048;
constexpr std::size_t kMaxRegionBits = 16;
// Counting-sort chunks: a fixed number, so the sort is the same at any thread count.
constexpr std::size_t kChunks = 64;

int log2_ceil(std::size_t x) { return std::countr_zero(std::bit_ceil(x)); }
}  // namespace

int block_shift_for(const std::uint64_t cells_per_axis[3], double min_blocks) {
  for (int s = 20; s > 0; --s) {
    double blocks = 1;
    for (int d = 0; d < 3; ++d) blocks *= static_cast<double>(((cells_per_axis[d] - 1) >> s) + 1);
    if (blocks >= min_blocks) return s;
  }
  return 0;
}

CellTable::CellTable(std::span<const std::uint64_t> keys, int block_shift) : block_shift_(block_shift) {
  const std::size_t n = keys.size();
  HEXFLOW_ASSERT(n < kNone && block_shift >= 0 && block_shift <= 20);
  region_bits_ = std::min<int>(kMaxRegionBits, log2_ceil((n + kItemsPerRegion - 1) / kItemsPerRegion));
  const std::size_t regions = std::size_t{1} << region_bits_;
  const std::size_t chunk = std::max<std::size_t>(1, (n + kChunks - 1) / kChunks);
  const std::size_t chunks = (n + chunk - 1) / chunk;

  // Counting sort by region: per-chunk counts, offsets in (region, chunk) order, a scatter. The
  // items of a region end up increasing, so the first item inserted for a key is its smallest.
  std::vector<std::size_t> offset(chunks * regions, 0);
  oneapi::tbb::parallel_for(Range(0, chunks, 1), [&](const Range& cr) {
    for (std::size_t c = cr.begin(); c != cr.end(); ++c) {
      std::size_t* count = offset.data() + c * regions;
      for (std::size_t i = c * chunk, e = std::min(n, i + chunk); i < e; ++i) ++count[region_of(keys[i])];
    }
  });
  region_begin_.assign(regions + 1, 0);
  for (std::size_t r = 0, pos = 0; r < regions; ++r) {
    region_begin_[r] = pos;
    for (std::size_t c = 0; c < chunks; ++c) pos += std::exchange(offset[c * regions + r], pos);
    region_begin_[r + 1] = pos;
  }
  order_.resize(n);
  sorted_keys_.resize(n);
  oneapi::tbb::parallel_for(Range(0, chunks, 1), [&](const Range& cr) {
    for (std::size_t c = cr.begin(); c != cr.end(); ++c) {
      std::size_t* next = offset.data() + c * regions;
      for (std::size_t i = c * chunk, e = std::min(n, i + chunk); i < e; ++i) {
        const std::size_t pos = next[region_of(keys[i])]++;
        order_[pos] = static_cast<std::uint32_t>(i);
        sorted_keys_[pos] = keys[i];
      }
    }
  });

  // Each region's table: 2-4 slots per item, and 16-32 filter bits per item.
  slot_begin_.assign(regions + 1, 0);
  filter_begin_.assign(regions + 1, 0);
  slot_bits_.resize(regions);
  filter_bits_.resize(regions);
  for (std::size_t r = 0; r < regions; ++r) {
    const std::size_t items = region_end(r) - region_begin(r);
    slot_bits_[r] = static_cast<std::uint8_t>(log2_ceil(std::max<std::size_t>(8, 2 * items)));
    filter_bits_[r] = static_cast<std::uint8_t>(log2_ceil(std::max<std::size_t>(64, 16 * items)));
    slot_begin_[r + 1] = slot_begin_[r] + (std::size_t{1} << slot_bits_[r]);
    filter_begin_[r + 1] = filter_begin_[r] + (std::size_t{1} << (filter_bits_[r] - 6));
  }
  keys_.resize(slot_begin_[regions]);
  mins_.resize(slot_begin_[regions]);
  filter_.resize(filter_begin_[regions]);
  oneapi::tbb::parallel_for(Range(0, regions, 1), [&](const Range& rr) {
    for (std::size_t r = rr.begin(); r != rr.end(); ++r) {
      std::uint64_t* table = keys_.data() + slot_begin_[r];
      std::uint32_t* mins = mins_.data() + slot_begin_[r];
      std::uint64_t* filter = filter_.data() + filter_begin_[r];
      const int bits = slot_bits_[r], fbits = filter_bits_[r];
      const std::size_t mask = (std::size_t{1} << bits) - 1;
      std::fill(table, table + mask + 1, kEmpty);  // mins are read only where a key was written
      std::fill(filter, filter + (std::size_t{1} << (fbits - 6)), 0);
      for (std::size_t j = region_begin(r); j != region_end(r); ++j) {
        const std::uint64_t key = sorted_keys_[j];
        for (std::size_t s = (key * kSlotMul) >> (64 - bits);; s = (s + 1) & mask) {
          if (table[s] == key) break;  // an earlier, smaller item holds the cell
          if (table[s] != kEmpty) continue;
          table[s] = key;
          mins[s] = order_[j];
          const std::uint64_t bit = (key * kFilterMul) >> (64 - fbits);
          filter[bit >> 6] |= std::uint64_t{1} << (bit & 63);
          break;
        }
      }
    }
  });
}

}  // namespace hexflow::kernels::detail
