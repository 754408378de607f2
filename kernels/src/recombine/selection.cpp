// Greedy selection (paper Algorithm 2): the sequential reference and the parallel version with
// per-vertex reservations (docs Sec. 9.4, variant B), which decides exactly the same set.
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <memory>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels {

namespace {

constexpr std::uint8_t kUndecided = 0, kIn = 1, kOut = 2;

std::span<const index_t> corners_of(const Candidate& c) {
  return {c.corners.data(), static_cast<std::size_t>(num_corners(c.type))};
}

// vertex -> candidates touching it, ascending (count, exclusive scan, fill, sort each row).
struct VertexIndex {
  std::vector<std::size_t> offset;
  std::vector<index_t> items;

  VertexIndex(index_t nv, std::span<const Candidate> cands) : offset(std::size_t{nv} + 1, 0) {
    auto count = std::make_unique<std::atomic<std::size_t>[]>(nv);
    oneapi::tbb::parallel_for(std::size_t{0}, cands.size(), [&](std::size_t i) {
      for (index_t v : corners_of(cands[i])) count[v].fetch_add(1, std::memory_order_relaxed);
    });
    for (index_t v = 0; v < nv; ++v) offset[std::size_t{v} + 1] = offset[v] + count[v].load(std::memory_order_relaxed);
    items.resize(offset[nv]);
    for (index_t v = 0; v < nv; ++v) count[v].store(offset[v], std::memory_order_relaxed);
    oneapi::tbb::parallel_for(std::size_t{0}, cands.size(), [&](std::size_t i) {
      for (index_t v : corners_of(cands[i])) items[count[v].fetch_add(1, std::memory_order_relaxed)] = static_cast<index_t>(i);
    });
    // The fill order depends on the schedule; sorting each row makes the index deterministic.
    oneapi::tbb::parallel_for(index_t{0}, nv, [&](index_t v) {
      std::sort(items.begin() + static_cast<std::ptrdiff_t>(offset[v]), items.begin() + static_cast<std::ptrdiff_t>(offset[std::size_t{v} + 1]));
    });
  }
  std::span<const index_t> at(index_t v) const { return {items.data() + offset[v], offset[std::size_t{v} + 1] - offset[v]}; }
};

void atomic_min(std::atomic<index_t>& a, index_t x) {
  index_t cur = a.load(std::memory_order_relaxed);
  while (x < cur && !a.compare_exchange_weak(cur, x, std::memory_order_relaxed)) {
  }
}

}  // namespace

std::vector<std::uint8_t> select_sequential(index_t num_vertices, std::span<const Candidate> sorted) {
  std::vector<std::vector<index_t>> accepted_at(num_vertices);
  std::vector<std::uint8_t> selected(sorted.size(), 0);
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const Candidate& h = sorted[i];
    bool ok = true;
    for (index_t v : corners_of(h)) {
      for (index_t j : accepted_at[v])
        if (incompatible(h, sorted[j])) { ok = false; break; }
      if (!ok) break;
    }
    if (!ok) continue;
    selected[i] = 1;
    for (index_t v : corners_of(h)) accepted_at[v].push_back(static_cast<index_t>(i));
  }
  return selected;
}

std::vector<std::uint8_t> select_parallel(index_t num_vertices, std::span<const Candidate> sorted) {
  const std::size_t n = sorted.size();
  HEXFLOW_ASSERT(n < kInvalid);
  const VertexIndex index(num_vertices, sorted);
  // state[i] is written only by i's own commit; a committing candidate reads only candidates
  // sharing a vertex with it, and none of those commits in the same round (they would have had
  // to win the same vertex reservation), so plain bytes are race-free between the loop barriers.
  std::vector<std::uint8_t> state(n, kUndecided);
  auto reserve = std::make_unique<std::atomic<index_t>[]>(num_vertices);
  for (index_t v = 0; v < num_vertices; ++v) reserve[v].store(kInvalid, std::memory_order_relaxed);
  // Windows of the sorted list bound the wasted reservations; every candidate before a window
  // is decided when it starts, so a win inside the window means all earlier neighbours are done.
  const std::size_t window = std::max<std::size_t>(4096, n / 64);
  std::vector<index_t> live, next;
  for (std::size_t lo = 0; lo < n; lo += window) {
    const std::size_t hi = std::min(n, lo + window);
    live.clear();
    for (std::size_t i = lo; i < hi; ++i) live.push_back(static_cast<index_t>(i));
    while (!live.empty()) {
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        const index_t h = live[k];
        for (index_t v : corners_of(sorted[h])) atomic_min(reserve[v], h);
      });
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        const index_t h = live[k];
        const Candidate& c = sorted[h];
        for (index_t v : corners_of(c))
          if (reserve[v].load(std::memory_order_relaxed) != h) return;  // an earlier neighbour is undecided
        std::uint8_t s = kIn;
        const auto cc = corners_of(c);
        for (std::size_t ci = 0; ci < cc.size() && s == kIn; ++ci)
          for (index_t g : index.at(cc[ci])) {
            if (g >= h) break;  // rows are ascending: the rest come after h in the order
            if (state[g] != kIn) continue;
            // A neighbour on several corners of c is tested at the first of them only.
            const auto gc = corners_of(sorted[g]);
            bool seen = false;
            for (std::size_t j = 0; j < ci && !seen; ++j) seen = std::find(gc.begin(), gc.end(), cc[j]) != gc.end();
            if (!seen && incompatible(c, sorted[g])) { s = kOut; break; }
          }
        state[h] = s;
      });
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        for (index_t v : corners_of(sorted[live[k]])) reserve[v].store(kInvalid, std::memory_order_relaxed);
      });
      next.clear();
      for (index_t h : live)
        if (state[h] == kUndecided) next.push_back(h);
      live.swap(next);
    }
  }
  std::vector<std::uint8_t> selected(n);
  for (std::size_t i = 0; i < n; ++i) selected[i] = state[i] == kIn ? 1 : 0;
  return selected;
}

}  // namespace hexflow::kernels
