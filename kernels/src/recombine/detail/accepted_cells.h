// detail: the cells the greedy selection has accepted so far, in the form its tests read.
#pragma once
#include <oneapi/tbb/spin_mutex.h>

#include <array>
#include <atomic>
#include <span>
#include <unordered_map>
#include <vector>

#include "cell_shape.h"
#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels::detail {

/// Per vertex the accepted cells there, per tet its accepted owner, per cell its shape; and the
/// three questions of Algorithm 2 about a candidate h. Lanes running at the same time each write
/// their own slice of the shapes and only their own candidates' vertices and tets; at a vertex
/// that several lanes' candidates meet (`shared`), a row entry is claimed by compare-and-swap, and
/// an entry is published (release) after its shape is written, so a reader that sees a cell sees
/// its shape. Nothing here decides when a test may run: the caller makes sure every earlier
/// candidate incompatible with h is decided first (then the answers are the sequential ones).
class AcceptedCells {
 public:
  /// `shared`: one flag per vertex (or empty: none shared); `lane_capacity`: the most cells each
  /// lane may accept.
  AcceptedCells(index_t num_vertices, std::size_t num_tets, std::span<const Candidate> sorted,
                std::span<const std::uint8_t> shared, std::span<const std::size_t> lane_capacity);

  /// An accepted cell owns a tet of h (core tet or face sliver) in a way that makes them
  /// incompatible: h is out whatever else is decided. Such a cell precedes h: a later one would
  /// have waited for h.
  bool sunk_by_owner(index_t h) const {
    const Candidate& c = sorted_[h];
    // A core tet of c owned by an accepted cell, as its core tet or its sliver, or a sliver of c
    // that is an accepted cell's core tet: rule 1, with the four shared corners the precondition
    // promises (so incompatible() would say yes), without a cache miss on the owner. Two cells
    // sharing a face sliver may well be compatible: that one needs the full test.
    for (int i = 0; i < c.num_tets; ++i) {
      const TetId t = c.tets[static_cast<std::size_t>(i)];
      if (t != kInvalid && (load(owners_[t].core) != kInvalid || load(owners_[t].sliver) != kInvalid)) return true;
    }
    for (TetId s : c.slivers) {
      if (s == kInvalid) continue;
      if (load(owners_[s].core) != kInvalid) return true;
      const index_t gs = load(owners_[s].sliver);
      if (gs != kInvalid && incompatible(c, sorted_[gs])) return true;
    }
    return false;
  }

  /// Asks for the lines sunk_by_owner(h) reads first: the owners of h's core tets (h's own lines
  /// should be in cache already). A hint only.
  void prefetch_owners(index_t h) const {
    const Candidate& c = sorted_[h];
    for (int i = 0; i < c.num_tets; ++i)
      if (const TetId t = c.tets[static_cast<std::size_t>(i)]; t != kInvalid) __builtin_prefetch(&owners_[t]);
  }

  /// The full test of Algorithm 2 against the accepted cells at h's corners, after
  /// sunk_by_owner(h) said no (so no accepted cell shares a core tet with h: rules 2-4 decide).
  bool conflicts(index_t h) const;

  /// Records h as accepted by `lane`.
  void accept(index_t h, std::size_t lane);

 private:
  // A vertex's cache line: the first accepted cells at it (their shape slots), kInvalid-terminated;
  // the rest go to `overflow_` (a hex-dominant mesh has 8 cells at most vertices, 14 at the most
  // seen).
  struct alignas(64) VertexRow {
    std::array<index_t, 16> cells;
  };
  struct TetOwners {  // both in one entry: one cache miss per tet
    index_t core, sliver;
  };
  struct alignas(64) LaneSlice {
    std::size_t begin = 0, capacity = 0, used = 0;
  };

  static index_t load(const index_t& x) { return std::atomic_ref<index_t>(const_cast<index_t&>(x)).load(std::memory_order_acquire); }
  template <class F>
  void for_each_at(index_t v, F&& f) const;

  std::span<const Candidate> sorted_;
  std::span<const std::uint8_t> shared_;
  NoInitVector<VertexRow> rows_;
  // Owners: written when a cell is accepted, read by later candidates. Two cells accepted at the
  // same time never share a core tet (they would be incompatible); they may share a face sliver,
  // and then either owner does (conflicts() decides such a pair by rules 2-4 either way).
  NoInitVector<TetOwners> owners_;
  NoInitVector<CellShape> shapes_;
  std::vector<LaneSlice> lanes_;
  mutable oneapi::tbb::spin_mutex overflow_lock_;
  std::unordered_map<index_t, std::vector<index_t>> overflow_;  // rows that are full: rare
};

}  // namespace hexflow::kernels::detail
