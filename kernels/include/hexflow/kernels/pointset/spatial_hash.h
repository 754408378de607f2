/// Deduplication of nearly coincident points (the lattice points found by several tets) with a
/// lock-free concurrent spatial hash: cells of side <= tolerance / sqrt(3) keyed by their
/// quantized position, each holding the smallest point id inserted into it (atomic min).
/// Every point then maps to the smallest cell minimum within the tolerance among its 27
/// neighbouring cells, and chains are followed to a fixed point. The result depends only on
/// the points and their order, never on the thread count or on the insertion order.
#pragma once
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/no_init_allocator.h"

namespace hexflow::kernels {

/// Open-addressing table from a 63-bit cell key to the smallest item id inserted with it, with
/// a bit filter of the keys in front (16 bits per item, a second hash): the deduplication looks
/// up 27 cells per point and nearly all of them are empty; the filter (a few hundred KB, in
/// cache) answers most of those without a random read of the table, which made the lookups
/// memory-bound (no faster at 2 threads than at 1).
class CellMinHash {
 public:
  explicit CellMinHash(std::size_t items);
  /// Thread-safe and lock-free (CAS on the key, CAS-min on the value).
  void insert(std::uint64_t key, std::uint32_t item);
  /// The smallest item of `key`, or UINT32_MAX; call once every insert has returned.
  std::uint32_t find(std::uint64_t key) const;

 private:
  std::size_t slot(std::uint64_t key) const;
  std::size_t filter_bit(std::uint64_t key) const;
  // Plain words accessed through std::atomic_ref: a vector of std::atomic is zeroed serially on
  // construction (26 MB at 740 k points, a third of the 2-thread time); these are first
  // written by the parallel clear.
  NoInitVector<std::uint64_t> keys_;
  NoInitVector<std::uint32_t> mins_;
  NoInitVector<std::uint64_t> filter_;
  std::size_t mask_;
  int filter_shift_;
};

struct Deduplication {
  std::vector<std::uint32_t> representative;  ///< per input point: the kept point (input id) it merges into
  std::vector<std::uint32_t> kept;            ///< input ids of the kept points, increasing
};

/// Points closer than `tolerance` (at least those closer than tolerance / sqrt(3)) merge into the
/// one with the smallest id. Cells are enlarged to keep 2^20 cells per axis at most.
Deduplication deduplicate_points(std::span<const Vec3> points, double tolerance);

}  // namespace hexflow::kernels
