// Greedy selection (paper Algorithm 2): the sequential reference and the parallel version with
// per-vertex reservations (docs Sec. 9.4, variant B), which decides exactly the same set.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/lockstep.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "detail/cell_shape.h"

namespace hexflow::kernels {

namespace {

constexpr std::uint8_t kUndecided = 0, kIn = 1, kOut = 2;
// Candidates per selection window: at least kMinWindow, and kWindowPerThread per thread beyond.
constexpr std::size_t kMinWindow = 1024, kWindowPerThread = 512;

// A vertex's cache line: the live candidate holding its reservation in this round, then the
// first accepted cells at it (their shape slots), kInvalid-terminated. The reservation beside
// the list: a round's passes read both, and a reservation array of its own (16 vertices per
// line, touched all over by every round) had the two threads' stores sharing its lines.
struct alignas(64) VertexRow {
  index_t reserve;
  std::array<index_t, 15> accepted;
};

struct TetOwners {
  index_t core = kInvalid, sliver = kInvalid;
};

std::span<const index_t> corners_of(const Candidate& c) {
  return {c.corners.data(), static_cast<std::size_t>(num_corners(c.type))};
}

void atomic_min(std::atomic_ref<index_t> a, index_t x) {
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
  // Tets named by the candidates (core tets and face slivers): the owner arrays' size; and the
  // fewest core tet ids of a candidate, which bounds the number of accepted cells (they share
  // none) when it is 2 or more.
  struct TetRange {
    std::size_t num_tets = 0, min_core = 8;
  };
  const TetRange tr = oneapi::tbb::parallel_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, n, kGrainCheap), TetRange{},
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, TetRange m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          for (TetId t : sorted[i].tets) m.num_tets = t == kInvalid ? m.num_tets : std::max<std::size_t>(m.num_tets, std::size_t{t} + 1);
          for (TetId t : sorted[i].slivers) m.num_tets = t == kInvalid ? m.num_tets : std::max<std::size_t>(m.num_tets, std::size_t{t} + 1);
          std::size_t core = 0;  // tet ids given (a candidate without them is legal input)
          const auto& ts = sorted[i].tets;  // sorted: a repeated id is next to its copy
          for (std::size_t k = 0; k < sorted[i].num_tets; ++k) core += ts[k] != kInvalid && (k == 0 || ts[k] != ts[k - 1]) ? 1 : 0;
          m.min_core = std::min(m.min_core, core);
        }
        return m;
      },
      [](TetRange a, TetRange b) { return TetRange{std::max(a.num_tets, b.num_tets), std::min(a.min_core, b.min_core)}; });
  const std::size_t num_tets = tr.num_tets;
  // The shapes of the accepted cells, in the order they were accepted (a slot taken by an atomic
  // counter: its position varies with the threads, never what is stored or decided). Untouched
  // pages of the bound cost nothing.
  const std::size_t max_accepted = tr.min_core >= 2 ? std::min(n, num_tets / tr.min_core + 1) : n;
  NoInitVector<detail::CellShape> shapes(max_accepted);
  std::atomic<index_t> num_accepted{0};
  // The accepted cells (their shape slots) at each vertex: only a committing candidate writes them, at its own
  // vertices, and no other candidate committing in the same round shares a vertex with it (each
  // won its vertices' reservations), so no other reads or writes those rows then. A vertex's line
  // holds the first 15 (a hex-dominant mesh has 8 cells at most vertices, 14 at the most seen);
  // the rest go to an overflow list.
  NoInitVector<VertexRow> rows(num_vertices);
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, num_vertices, kGrainCheap),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t v = r.begin(); v != r.end(); ++v) {
                                rows[v].reserve = kInvalid;
                                rows[v].accepted.fill(kInvalid);
                              }
                            });
  auto reservation = [&](index_t v) { return std::atomic_ref<index_t>(rows[v].reserve); };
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

  // An accepted candidate g that is incompatible with h sinks h at once, whatever h's other
  // neighbours do: incompatible() needs two shared corners (its first test), so g shares a vertex
  // with h and was accepted while h was undecided, which means g precedes h (h was live, so it
  // held that vertex's reservation against anything later; or h was not in the window yet, which
  // is a prefix of the undecided), and Algorithm 2 rejects h for it.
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
  // The full test of Algorithm 2 against the accepted cells at h's corners. A cell listed at k of
  // them shares exactly those k corners with h, and every rule needs two: counted from the rows
  // alone, the cells meeting h at one corner are skipped without a look at their shapes. No
  // accepted cell shares a tet with h here (it would have sunk h in this round's first pass, and
  // none accepted in this round shares a vertex with h), so rules 2-4 decide.
  auto conflicts = [&](index_t h) {
    const Candidate& c = sorted[h];
    const auto cc = corners_of(c);
    const detail::CellShape hs = detail::shape_of(c);
    auto for_each_at = [&](auto&& f) {
      for (index_t v : cc) {
        const auto& row = rows[v].accepted;
        for (index_t g : row) {
          if (g == kInvalid) break;
          f(g);
        }
        if (row.back() != kInvalid)
          for (index_t g : overflow[v]) f(g);
      }
    };
    std::size_t entries = 0;
    for_each_at([&](index_t) { ++entries; });
    constexpr std::size_t kSlots = 128;  // a power of 2, at most half full
    if (entries > kSlots / 2) {
      std::vector<index_t> all;
      all.reserve(entries);
      for_each_at([&](index_t g) { all.push_back(g); });
      std::sort(all.begin(), all.end());
      for (std::size_t i = 0, j; i < all.size(); i = j) {
        for (j = i + 1; j < all.size() && all[j] == all[i];) ++j;
        if (j - i >= 2 && detail::incompatible_shapes(hs, shapes[all[i]])) return true;
      }
      return false;
    }
    std::array<index_t, kSlots> key;
    key.fill(kInvalid);
    std::array<std::uint8_t, kSlots> count{};
    std::array<std::uint8_t, kSlots / 2> used;  // the slots taken, in order
    std::size_t num_used = 0;
    for_each_at([&](index_t g) {
      static_assert(sizeof(index_t) == 4);  // the hash below keeps 7 of 32 bits
      std::size_t i = (g * 2654435761u) >> 25;  // Fibonacci hash to 7 bits
      while (key[i] != kInvalid && key[i] != g) i = (i + 1) & (kSlots - 1);
      if (key[i] == kInvalid) {
        key[i] = g;
        used[num_used++] = static_cast<std::uint8_t>(i);
      }
      ++count[i];
    });
    for (std::size_t u = 0; u < num_used; ++u)
      if (count[used[u]] >= 2 && detail::incompatible_shapes(hs, shapes[key[used[u]]])) return true;
    return false;
  };
  auto accept = [&](index_t h) {
    const Candidate& c = sorted[h];
    const index_t slot = num_accepted.fetch_add(1, std::memory_order_relaxed);
    HEXFLOW_ASSERT(slot < max_accepted);
    shapes[slot] = detail::shape_of(c);
    for (index_t v : corners_of(c)) {
      auto& row = rows[v].accepted;
      const auto free = std::find(row.begin(), row.end(), kInvalid);
      if (free != row.end()) *free = slot;
      else overflow[v].push_back(slot);
    }
    for (int i = 0; i < c.num_tets; ++i)
      if (c.tets[static_cast<std::size_t>(i)] != kInvalid) set_owner(owners[c.tets[static_cast<std::size_t>(i)]].core, h);
    for (TetId s : c.slivers)
      if (s != kInvalid) set_owner(owners[s].sliver, h);
  };

  // A sliding window of the sorted list bounds the wasted reservations: the live candidates are
  // always the first `window` undecided ones (the decided leave it, the next ones join at its
  // end), so every candidate before the window is decided and a win inside it means all earlier
  // neighbours are done. Small windows: most candidates are sunk by a cell accepted earlier,
  // without a reservation, and a round's vertices stay in cache. On the 1 M block's T' (2.4 M
  // candidates) and the grid benchmark, windows of 1 k were the fastest at 1 and 2 threads (but
  // for the grid at 2 threads in a phase of the VM with slow core-to-core traffic), 2 k 5-10%
  // slower, 8 k 30-60%; the window grows with the threads only where each one's share would get
  // too small for the barriers. Sliding rather than fixed, every round is full: a fixed window's
  // last rounds ran three parallel loops for a few candidates each. (The window changes the
  // work, never the result.)
  // The live candidates in lanes, one per thread that may take part (the arena's and the global
  // limit's): lane p holds the blocks of `lane_block` candidates p, p + L, p + 2 L, ... below the
  // window's end, in order. A lane is its run_lockstep task's home, on the same thread through
  // the passes and rounds where the threads keep up (best effort: it may move), so its list and
  // its candidates' states stay in that thread's cache; only the lanes' sizes cross between rounds.
  // (Lanes change who does the work, never the result.)
  const std::size_t num_lanes = std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(oneapi::tbb::this_task_arena::max_concurrency()),
                               oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism)));
  const std::size_t window = std::max(kMinWindow, kWindowPerThread * num_lanes);
  // Blocks of a window's half share per lane (256 candidates at 2 threads). Fine blocks put the
  // neighbouring candidates of a grid (whose sorted order runs along it) in different lanes,
  // which then share many vertices: at a 2 k window the grid benchmark took 3.4x the time of
  // 1024-blocks with 64-blocks, 1.1x with 512; on the 1 M block's T' (a spatially random order)
  // 512 took 0.88x of 1024. At the 1 k window, 256 and 512 were within 5% on both. A window of
  // consecutive candidates holds about as many of each lane's (exactly when 2 L blocks fill it).
  const std::size_t lane_block = std::max<std::size_t>(1, window / (2 * num_lanes));
  std::vector<std::vector<index_t>> lanes(num_lanes);
  // The window of the round now running: [begin, end) joins it; written only between phases.
  std::size_t begin = 0, end = std::min(n, window);
  // Each round is three phases in lockstep (a fork-join per pass was most of a round's time at
  // two threads: ~10 k rounds of ~20 us on the grid benchmark).
  auto step = [&](std::uint64_t phase, std::size_t p) {
    std::vector<index_t>& live = lanes[p];
    switch (phase % 3) {
      case 0:
        // Reservations: each vertex ends up holding the smallest live candidate at it. Plain
        // stores first (a locked min per corner was half of this pass), the later candidates
        // first so that within a lane the smallest is left; then (next phase) the few that
        // were overwritten by a larger one from another lane take the vertex back by an atomic
        // min. No reset is needed between rounds: every vertex read in a round (a corner of a
        // live candidate that was not sunk) was written in that round's first pass.
        for (std::size_t blk = begin / lane_block; blk * lane_block < end; ++blk) {
          if (blk % num_lanes != p) continue;
          for (std::size_t h = std::max(begin, blk * lane_block); h < std::min(end, (blk + 1) * lane_block); ++h)
            live.push_back(static_cast<index_t>(h));
        }
        for (std::size_t k = live.size(); k-- > 0;) {
          const index_t h = live[k];
          if (sunk_by_owner(h)) {
            state[h] = kOut;
            continue;
          }
          for (index_t v : corners_of(sorted[h])) reservation(v).store(h, std::memory_order_relaxed);
        }
        break;
      case 1:
        for (index_t h : live) {
          if (state[h] != kUndecided) continue;
          for (index_t v : corners_of(sorted[h]))
            if (reservation(v).load(std::memory_order_relaxed) > h) atomic_min(reservation(v), h);
        }
        break;
      default: {
        // Decisions; a lane keeps its undecided candidates, in order.
        std::size_t kept = 0;
        for (index_t h : live) {
          if (state[h] != kUndecided) continue;
          bool holds_all = true;
          for (index_t v : corners_of(sorted[h]))
            if (reservation(v).load(std::memory_order_relaxed) != h) {
              holds_all = false;  // an earlier neighbour is undecided
              break;
            }
          if (!holds_all) {
            live[kept++] = h;
            continue;
          }
          state[h] = conflicts(h) ? kOut : kIn;
          if (state[h] == kIn) accept(h);
        }
        live.resize(kept);
      }
    }
  };
  auto next_round = [&](std::uint64_t phase) {
    if (phase % 3 != 2) return true;
    std::size_t num_live = 0;
    for (const auto& live : lanes) num_live += live.size();
    // The window's new end: `window` live candidates, or the list's end.
    begin = end;
    end = std::min(n, end + (window - std::min(window, num_live)));
    return num_live != 0 || begin != end;
  };
  if (n > 0) run_lockstep(num_lanes, step, next_round);
  std::vector<std::uint8_t> selected(n);
  for (std::size_t i = 0; i < n; ++i) selected[i] = state[i] == kIn ? 1 : 0;
  return selected;
}

}  // namespace hexflow::kernels
