// Greedy selection (paper Algorithm 2): the sequential reference and the parallel version with
// per-vertex reservations (docs Sec. 9.4, variant B), which decides exactly the same set.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <memory>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels {

namespace {

constexpr std::uint8_t kUndecided = 0, kIn = 1, kOut = 2;
constexpr std::size_t kWindowPerThread = 2048;  // candidates per selection window and thread

// The first accepted candidates at a vertex, kInvalid-terminated, in one cache line.
struct alignas(64) AcceptedAt {
  AcceptedAt() { g.fill(kInvalid); }
  std::array<index_t, 16> g;
};

struct TetOwners {
  index_t core = kInvalid, sliver = kInvalid;
};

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
  // won its vertices' reservations), so no other reads or writes those rows then. One cache line
  // per vertex holds the first 16 (a hex-dominant mesh has 8 cells at most vertices, 14 at the
  // most seen); the rest go to an overflow list.
  std::vector<AcceptedAt> accepted_at(num_vertices);
  std::vector<std::vector<index_t>> overflow(num_vertices);
  // The accepted owner of each tet (as a core tet, as a face sliver): written in the commit pass,
  // read only in the reservation pass after its barrier. Candidates sharing a tet share its
  // corners (the precondition), so one writer per entry and round; relaxed atomics all the same (plain
  // moves): input breaking the precondition gets a wrong answer, not a data race. Both owners
  // in one entry: one cache miss per tet.
  std::vector<TetOwners> owners(num_tets);
  auto owner = [](index_t& o) { return std::atomic_ref<index_t>(o).load(std::memory_order_relaxed); };
  auto set_owner = [](index_t& o, index_t h) { std::atomic_ref<index_t>(o).store(h, std::memory_order_relaxed); };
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
    // A core tet of c owned by an accepted cell, as its core tet or its sliver, or a sliver of c
    // that is an accepted cell's core tet: rule 1, with the four shared corners the precondition
    // promises (so incompatible() would say yes), without a cache miss on the owner. Two cells
    // sharing a face sliver may well be compatible: that one needs the full test.
    for (int i = 0; i < c.num_tets; ++i) {
      const TetId t = c.tets[static_cast<std::size_t>(i)];
      if (t != kInvalid && (owner(owners[t].core) != kInvalid || owner(owners[t].sliver) != kInvalid)) return true;
    }
    for (TetId s : c.slivers) {
      if (s == kInvalid) continue;
      if (owner(owners[s].core) != kInvalid) return true;
      const index_t gs = owner(owners[s].sliver);
      if (gs != kInvalid && incompatible(c, sorted[gs])) return true;
    }
    return false;
  };
  // The full test of Algorithm 2 against the accepted cells at h's corners.
  auto conflicts = [&](index_t h) {
    const Candidate& c = sorted[h];
    const auto cc = corners_of(c);
    auto test = [&](std::size_t ci, index_t g) {
      // A neighbour on several corners of c is tested at the first of them only.
      const auto gc = corners_of(sorted[g]);
      for (std::size_t j = 0; j < ci; ++j)
        if (std::find(gc.begin(), gc.end(), cc[j]) != gc.end()) return false;
      return incompatible(c, sorted[g]);
    };
    for (std::size_t ci = 0; ci < cc.size(); ++ci) {
      const AcceptedAt& row = accepted_at[cc[ci]];
      for (index_t g : row.g) {
        if (g == kInvalid) break;
        if (test(ci, g)) return true;
      }
      if (row.g.back() != kInvalid)
        for (index_t g : overflow[cc[ci]])
          if (test(ci, g)) return true;
    }
    return false;
  };
  auto accept = [&](index_t h) {
    const Candidate& c = sorted[h];
    for (index_t v : corners_of(c)) {
      auto& row = accepted_at[v].g;
      const auto free = std::find(row.begin(), row.end(), kInvalid);
      if (free != row.end()) *free = h;
      else overflow[v].push_back(h);
    }
    for (int i = 0; i < c.num_tets; ++i)
      if (c.tets[static_cast<std::size_t>(i)] != kInvalid) set_owner(owners[c.tets[static_cast<std::size_t>(i)]].core, h);
    for (TetId s : c.slivers)
      if (s != kInvalid) set_owner(owners[s].sliver, h);
  };

  // Windows of the sorted list bound the wasted reservations; every candidate before a window
  // is decided when it starts, so a win inside the window means all earlier neighbours are done.
  // Small windows: most candidates are sunk by a cell accepted in an earlier window, without a
  // reservation, and a round's vertices stay in cache (2.4 M candidates: 37 k per window took
  // 1.0 s, 4 k 0.55 s). 2 k per thread keeps each round's parallel loops worth their barriers.
  // (The window changes the work, never the result.)
  const std::size_t window = kWindowPerThread * static_cast<std::size_t>(oneapi::tbb::this_task_arena::max_concurrency());
  std::vector<index_t> live, next;
  for (std::size_t lo = 0; lo < n; lo += window) {
    const std::size_t hi = std::min(n, lo + window);
    live.clear();
    for (std::size_t i = lo; i < hi; ++i) live.push_back(static_cast<index_t>(i));
    while (!live.empty()) {
      // Reservations: each vertex ends up holding the smallest live candidate at it. Plain
      // stores first (a locked min per corner was half of this pass), the later candidates
      // first so that within a task the smallest is left; then the few that were overwritten
      // by a larger one from another task take the vertex back by an atomic min. No reset is
      // needed between rounds: every vertex read in a round (a corner of a live candidate that
      // was not sunk) was written in that round's first pass.
      oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, live.size()),
                                [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                                  for (std::size_t k = r.end(); k-- > r.begin();) {
                                    const index_t h = live[k];
                                    if (sunk_by_owner(h)) {
                                      state[h] = kOut;
                                      continue;
                                    }
                                    for (index_t v : corners_of(sorted[h])) reserve[v].store(h, std::memory_order_relaxed);
                                  }
                                });
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        const index_t h = live[k];
        if (state[h] != kUndecided) return;
        for (index_t v : corners_of(sorted[h]))
          if (reserve[v].load(std::memory_order_relaxed) > h) atomic_min(reserve[v], h);
      });
      oneapi::tbb::parallel_for(std::size_t{0}, live.size(), [&](std::size_t k) {
        const index_t h = live[k];
        if (state[h] != kUndecided) return;
        for (index_t v : corners_of(sorted[h]))
          if (reserve[v].load(std::memory_order_relaxed) != h) return;  // an earlier neighbour is undecided
        state[h] = conflicts(h) ? kOut : kIn;
        if (state[h] == kIn) accept(h);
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
