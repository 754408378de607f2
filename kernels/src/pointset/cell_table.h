/// The deduplication's table from a cell key to the smallest item in that cell, built without
/// atomics: the items are counting-sorted into regions (a hash of their coarse block, a cube of
/// 2^block_shift cells a side), and each region is an open-addressing table with a bit filter of
/// its keys, filled by one task. The 27 cells around a point share its block unless it lies on a
/// block face, so the lookups of the items of one region read one small table that stays in
/// cache. (A single table with CAS inserts was slower at 2 threads than at 1: the claimed slots
/// and the filter words moved between the cores on nearly every insert.)
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/no_init_allocator.h"

namespace hexflow::kernels::detail {

/// A cell key: three 21-bit fields, each a cell coordinate plus one, so that the -1 neighbours of
/// cell 0 have a key too. Adding (dx << 42) + (dy << 21) + dz to a key, with coordinates below
/// 2^20 and |d| <= 1, gives the neighbour's key: no field carries into another.
inline constexpr int kCellBits = 21;
inline constexpr std::uint64_t kCellFieldMask = (std::uint64_t{1} << kCellBits) - 1;

inline std::uint64_t pack_cell(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
  return ((x + 1) << (2 * kCellBits)) | ((y + 1) << kCellBits) | (z + 1);
}

class CellTable {
 public:
  static constexpr std::uint32_t kNone = UINT32_MAX;

  /// keys[i] is the cell of item i; the table keeps the smallest item of each cell. Every
  /// structure depends on the keys and block_shift only, never on the thread count.
  CellTable(std::span<const std::uint64_t> keys, int block_shift);

  std::size_t regions() const { return region_begin_.size() - 1; }
  std::uint32_t region_of(std::uint64_t key) const {
    if (region_bits_ == 0) return 0;
    const int s = block_shift_;
    const std::uint64_t block = ((key >> (2 * kCellBits) >> s) << (2 * kCellBits)) |
                                ((((key >> kCellBits) & kCellFieldMask) >> s) << kCellBits) |
                                ((key & kCellFieldMask) >> s);
    return static_cast<std::uint32_t>((block * 0x9E3779B97F4A7C15ull) >> (64 - region_bits_));
  }
  /// The items of region r, increasing, and their keys (the same positions in sorted_keys()).
  std::size_t region_begin(std::size_t r) const { return region_begin_[r]; }
  std::size_t region_end(std::size_t r) const { return region_begin_[r + 1]; }
  std::span<const std::uint32_t> order() const { return order_; }
  std::span<const std::uint64_t> sorted_keys() const { return sorted_keys_; }
  /// Whether every neighbour of the cell (|d| <= 1 per axis) lies in the cell's own block.
  bool neighbours_in_block(std::uint64_t key) const {
    const std::uint64_t low = (std::uint64_t{1} << block_shift_) - 1;  // a coordinate within its block
    for (int d = 0; d < 3; ++d) {
      const std::uint64_t c = (key >> (d * kCellBits)) & low;
      if (c == 0 || c == low) return false;
    }
    return true;
  }

  /// One region's table: the lookups of a point's cells inline, with the region's layout read once.
  struct Region {
    const std::uint64_t* filter;
    const std::uint64_t* keys;
    const std::uint32_t* mins;
    int filter_bits, slot_bits;
    /// The smallest item of `key` (a key of this region), or kNone.
    std::uint32_t find(std::uint64_t key) const {
      const std::uint64_t bit = (key * kFilterMul) >> (64 - filter_bits);
      if (!((filter[bit >> 6] >> (bit & 63)) & 1)) return kNone;  // never inserted
      const std::size_t mask = (std::size_t{1} << slot_bits) - 1;
      for (std::size_t s = (key * kSlotMul) >> (64 - slot_bits);; s = (s + 1) & mask) {
        if (keys[s] == key) return mins[s];
        if (keys[s] == kEmpty) return kNone;
      }
    }
  };
  Region region(std::uint32_t r) const {
    return {filter_.data() + filter_begin_[r], keys_.data() + slot_begin_[r], mins_.data() + slot_begin_[r],
            filter_bits_[r], slot_bits_[r]};
  }
  std::uint32_t find(std::uint64_t key) const { return region(region_of(key)).find(key); }

  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // 63-bit keys are never all ones
  static constexpr std::uint64_t kSlotMul = 0xD6E8FEB86659FD93ull;
  static constexpr std::uint64_t kFilterMul = 0xC2B2AE3D27D4EB4Full;

 private:
  int block_shift_;
  int region_bits_;
  std::vector<std::size_t> region_begin_;  // regions + 1 item offsets into order_
  std::vector<std::size_t> slot_begin_;    // regions + 1 slot offsets into keys_ / mins_
  std::vector<std::size_t> filter_begin_;  // regions + 1 word offsets into filter_
  std::vector<std::uint8_t> slot_bits_, filter_bits_;  // log2 of each region's slots / filter bits
  NoInitVector<std::uint32_t> order_;
  NoInitVector<std::uint64_t> sorted_keys_;
  NoInitVector<std::uint64_t> keys_;
  NoInitVector<std::uint32_t> mins_;
  NoInitVector<std::uint64_t> filter_;
};

/// The largest block shift (at most 20) whose blocks still cut a box of the given extent, in
/// cells per axis, into at least `min_blocks` blocks; 0 if even single cells are fewer.
int block_shift_for(const std::uint64_t cells_per_axis[3], double min_blocks);

}  // namespace hexflow::kernels::detail
