#include "detail/accepted_cells.h"

#include <algorithm>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/uncached_fill.h"

namespace hexflow::kernels::detail {

namespace {
std::atomic_ref<index_t> ref(index_t& x) { return std::atomic_ref<index_t>(x); }
}  // namespace

AcceptedCells::AcceptedCells(index_t num_vertices, std::size_t num_tets, std::span<const Candidate> sorted,
                             std::span<const std::uint8_t> shared, std::span<const std::size_t> lane_capacity)
    : sorted_(sorted), shared_(shared), rows_(num_vertices), owners_(num_tets), lanes_(lane_capacity.size()) {
  HEXFLOW_ASSERT(shared.empty() || shared.size() == num_vertices);
  // All bits set is kInvalid in both. Uncached: the lanes that read these next each work on a
  // piece of their own, and a line left dirty in the other core's cache costs more than memory.
  static_assert(kInvalid == ~index_t{0});
  fill_bytes_uncached(rows_.data(), rows_.size() * sizeof(VertexRow), 0xFF);
  fill_bytes_uncached(owners_.data(), owners_.size() * sizeof(TetOwners), 0xFF);
  // Untouched pages of the slices cost nothing: each is sized by a bound, not by what it holds.
  std::size_t total = 0;
  for (std::size_t p = 0; p < lanes_.size(); ++p) {
    lanes_[p].begin = total;
    lanes_[p].capacity = lane_capacity[p];
    total += lane_capacity[p];
  }
  HEXFLOW_ASSERT(total < kInvalid);
  shapes_.resize(total);
}

template <class F>
void AcceptedCells::for_each_at(index_t v, F&& f) const {
  const auto& row = rows_[v].cells;
  for (const index_t& e : row) {
    const index_t g = load(e);
    if (g == kInvalid) return;
    f(g);
  }
  // A full row: the rest under the lock (a lane may be appending there).
  const oneapi::tbb::spin_mutex::scoped_lock lock(overflow_lock_);
  if (const auto it = overflow_.find(v); it != overflow_.end())
    for (index_t g : it->second) f(g);
}

bool AcceptedCells::conflicts(index_t h) const {
  const Candidate& c = sorted_[h];
  const CellShape hs = shape_of(c);
  // One snapshot of the cells at h's corners (another lane may add compatible ones meanwhile:
  // seen or not, they change nothing). A cell listed at k corners shares exactly those k with h,
  // and every rule needs two: the cells meeting h at one corner are skipped without a look at
  // their shapes.
  constexpr std::size_t kLocal = 64;
  std::array<index_t, kLocal> local;
  std::vector<index_t> spill;
  std::size_t num = 0;
  for (int k = 0; k < num_corners(c.type); ++k)
    for_each_at(c.corners[static_cast<std::size_t>(k)], [&](index_t g) {
      if (num < kLocal) {
        local[num++] = g;
        return;
      }
      if (spill.empty()) spill.assign(local.begin(), local.end());
      spill.push_back(g);
      ++num;
    });
  if (!spill.empty()) {
    std::sort(spill.begin(), spill.end());
    for (std::size_t i = 0, j; i < spill.size(); i = j) {
      for (j = i + 1; j < spill.size() && spill[j] == spill[i];) ++j;
      if (j - i >= 2 && incompatible_shapes(hs, shapes_[spill[i]])) return true;
    }
    return false;
  }
  constexpr std::size_t kSlots = 2 * kLocal;  // a power of 2, at most half full
  std::array<index_t, kSlots> key;
  key.fill(kInvalid);
  std::array<std::uint8_t, kSlots> count{};
  std::array<std::uint8_t, kLocal> used;  // the slots taken, in order
  std::size_t num_used = 0;
  for (std::size_t e = 0; e < num; ++e) {
    const index_t g = local[e];
    static_assert(sizeof(index_t) == 4 && kSlots == 128);  // the hash below keeps 7 of 32 bits
    std::size_t i = (g * 2654435761u) >> 25;  // Fibonacci hash to 7 bits
    while (key[i] != kInvalid && key[i] != g) i = (i + 1) & (kSlots - 1);
    if (key[i] == kInvalid) {
      key[i] = g;
      used[num_used++] = static_cast<std::uint8_t>(i);
    }
    ++count[i];
  }
  for (std::size_t u = 0; u < num_used; ++u)
    if (count[used[u]] >= 2 && incompatible_shapes(hs, shapes_[key[used[u]]])) return true;
  return false;
}

void AcceptedCells::accept(index_t h, std::size_t lane) {
  const Candidate& c = sorted_[h];
  LaneSlice& slice = lanes_[lane];
  HEXFLOW_ASSERT(slice.used < slice.capacity);
  const auto slot = static_cast<index_t>(slice.begin + slice.used++);
  shapes_[slot] = shape_of(c);
  for (int k = 0; k < num_corners(c.type); ++k) {
    const index_t v = c.corners[static_cast<std::size_t>(k)];
    auto& row = rows_[v].cells;
    bool placed = false;
    if (!shared_.empty() && shared_[v]) {
      // Another lane may be adding a cell here too: claim an entry.
      for (index_t& e : row) {
        index_t expected = kInvalid;
        if (load(e) == kInvalid && ref(e).compare_exchange_strong(expected, slot, std::memory_order_acq_rel)) {
          placed = true;
          break;
        }
      }
    } else {
      for (index_t& e : row)
        if (e == kInvalid) {
          ref(e).store(slot, std::memory_order_release);
          placed = true;
          break;
        }
    }
    if (!placed) {
      const oneapi::tbb::spin_mutex::scoped_lock lock(overflow_lock_);
      overflow_[v].push_back(slot);
    }
  }
  for (int i = 0; i < c.num_tets; ++i)
    if (const TetId t = c.tets[static_cast<std::size_t>(i)]; t != kInvalid) ref(owners_[t].core).store(h, std::memory_order_release);
  for (TetId s : c.slivers)
    if (s != kInvalid) ref(owners_[s].sliver).store(h, std::memory_order_release);
}

}  // namespace hexflow::kernels::detail
