// Greedy selection (paper Algorithm 2): the sequential reference and the parallel version with
// per-vertex reservations (docs Sec. 9.4, variant B), which decides exactly the same set.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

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
  // Tets named by the candidates (core tets and face slivers): the owner arrays' size.
  const std::size_t num_tets = oneapi::tbb::parallel_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, n, kGrainCheap), std::size_t{0},
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, std::size_t m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          for (TetId t : sorted[i].tets) m = t == kInvalid ? m : std::max<std::size_t>(m, std::size_t{t} + 1);
          for (TetId t : sorted[i].slivers) m = t == kInvalid ? m : std::max<std::size_t>(m, std::size_t{t} + 1);
        }
        return m;
      },
      [](std::size_t a, std::size_t b) { return std::max(a, b); });
  // The accepted candidates at each vertex: only a committing candidate writes them, at its own
  // vertices, and no other candidate committing in the same round shares a vertex with it (each
  // won its vertices' reservations), so no other reads or writes those rows then.
  // The accepted owner of each tet (as a core tet, as a face sliver): written in the commit pass,
  // read only in the reservation pass after its barrier. Matched candidates sharing a tet share its
  // vertices, so one writer per entry and round; hand-made ones may share a tet id without a
  // vertex, hence relaxed atomics (any accepted value is a valid hint).
  std::vector<std::vector<index_t>> accepted_at(num_vertices);
  std::vector<index_t> core_owner(num_tets, kInvalid), sliver_owner(num_tets, kInvalid);
  auto owner = [](std::vector<index_t>& o, TetId t) { return std::atomic_ref<index_t>(o[t]).load(std::memory_order_relaxed); };
  auto set_owner = [](std::vector<index_t>& o, TetId t, index_t h) { std::atomic_ref<index_t>(o[t]).store(h, std::memory_order_relaxed); };
  std::vector<std::uint8_t> state(n, kUndecided);
  auto reserve = std::make_unique<std::atomic<index_t>[]>(num_vertices);
  for (index_t v = 0; v < num_vertices; ++v) reserve[v].store(kInvalid, std::memory_order_relaxed);

  // An accepted candidate g that is incompatible with h sinks h at once, whatever h's other
  // neighbours do: incompatible() needs two shared corners (its first test), so g shares a vertex
  // with h and was accepted while h was undecided, which means g precedes h (h was live, so it
  // held that vertex's reservation against anything later), and Algorithm 2 rejects h for it.
  // Most candidates die this way (they share a tet with an accepted cell) without waiting for a
  // reservation.
  auto sunk_by_owner = [&](index_t h) {
    const Candidate& c = sorted[h];
    auto sinks = [&](TetId t) {
      if (t == kInvalid) return false;
      const index_t g = owner(core_owner, t), gs = owner(sliver_owner, t);
      return (g != kInvalid && incompatible(c, sorted[g])) || (gs != kInvalid && incompatible(c, sorted[gs]));
    };
    for (int i = 0; i < c.num_tets; ++i)
      if (sinks(c.tets[static_cast<std::size_t>(i)])) return true;
    for (TetId s : c.slivers)
      if (sinks(s)) return true;
    return false;
  };
  // The full test of Algorithm 2 against the accepted cells at h's corners.
  auto conflicts = [&](index_t h) {
    const Candidate& c = sorted[h];
    const auto cc = corners_of(c);
    for (std::size_t ci = 0; ci < cc.size(); ++ci)
      for (index_t g : accepted_at[cc[ci]]) {
        // A neighbour on several corners of c is tested at the first of them only.
        const auto gc = corners_of(sorted[g]);
        bool seen = false;
        for (std::size_t j = 0; j < ci && !seen; ++j) seen = std::find(gc.begin(), gc.end(), cc[j]) != gc.end();
        if (!seen && incompatible(c, sorted[g])) return true;
      }
    return false;
  };
  auto accept = [&](index_t h) {
    const Candidate& c = sorted[h];
    for (index_t v : corners_of(c)) accepted_at[v].push_back(h);
    for (int i = 0; i < c.num_tets; ++i)
      if (c.tets[static_cast<std::size_t>(i)] != kInvalid) set_owner(core_owner, c.tets[static_cast<std::size_t>(i)], h);
    for (TetId s : c.slivers)
      if (s != kInvalid) set_owner(sliver_owner, s, h);
  };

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
        if (sunk_by_owner(h)) {
          state[h] = kOut;
          return;
        }
        for (index_t v : corners_of(sorted[h])) atomic_min(reserve[v], h);
      });
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        const index_t h = live[k];
        if (state[h] != kUndecided) return;
        for (index_t v : corners_of(sorted[h]))
          if (reserve[v].load(std::memory_order_relaxed) != h) return;  // an earlier neighbour is undecided
        state[h] = conflicts(h) ? kOut : kIn;
        if (state[h] == kIn) accept(h);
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
