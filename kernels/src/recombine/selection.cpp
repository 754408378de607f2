// Greedy selection (paper Algorithm 2): the sequential reference and the parallel version in
// lanes (docs Sec. 9.4: every candidate decided after all earlier candidates incompatible with it),
// which decides exactly the same set.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <memory>

#include "detail/accepted_cells.h"
#include "detail/selection_lanes.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/lanes.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels {

namespace {

// Fewer candidates per lane than this and a lane's set-up costs more than it saves.
constexpr std::size_t kMinLaneCandidates = 512;
// A lane publishes how far it has got when another lane waits for it, when it blocks, and at least
// every this many candidates (the others' views of it then stay recent enough to skip most tests).
constexpr std::size_t kPublishEvery = 256;
// Pauses a blocked lane spins before it hands its thread back to the scheduler.
constexpr int kSpins = 4096;

// Prefetch distances, in candidates: a candidate's own lines this far ahead, the owners of its
// core tets (found in those lines) this far.
constexpr std::size_t kAheadLines = 16, kAheadOwners = 6;

void prefetch_lines(const Candidate& c) {
  const char* p = reinterpret_cast<const char*>(&c);
  __builtin_prefetch(p);
  __builtin_prefetch(p + 64);
  __builtin_prefetch(p + sizeof(Candidate) - 1);
}

// The set bits of a bit set from a given one on, in order.
class BitCursor {
 public:
  static constexpr std::size_t kEnd = ~std::size_t{0};
  BitCursor(const std::uint64_t* words, std::size_t num_words, std::size_t from)
      : words_(words), num_words_(num_words), w_(from / 64),
        bits_(w_ < num_words ? words[w_] & (~std::uint64_t{0} << (from % 64)) : 0) {}
  std::size_t next() {
    while (bits_ == 0) {
      if (w_ + 1 >= num_words_) return kEnd;
      bits_ = words_[++w_];
    }
    const std::size_t h = 64 * w_ + static_cast<std::size_t>(std::countr_zero(bits_));
    bits_ &= bits_ - 1;
    return h;
  }

 private:
  const std::uint64_t* words_;
  std::size_t num_words_, w_;
  std::uint64_t bits_;
};

std::span<const index_t> corners_of(const Candidate& c) {
  return {c.corners.data(), static_cast<std::size_t>(num_corners(c.type))};
}

// The number of tets the candidates name (core tets and face slivers) and the bound on the
// accepted cells (the lanes' partition finds both in its own pass).
std::pair<std::size_t, std::size_t> tets_and_accept_bound(std::span<const Candidate> sorted) {
  const detail::TetRange tr = oneapi::tbb::parallel_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, sorted.size(), kGrainCheap), detail::TetRange{},
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, detail::TetRange m) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) m.add(sorted[i]);
        return m;
      },
      [](detail::TetRange a, const detail::TetRange& b) {
        a.add(b);
        return a;
      });
  return {tr.num_tets, detail::accept_bound(sorted.size(), tr.num_tets, tr.min_core)};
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

std::vector<std::uint8_t> select_parallel(index_t num_vertices, std::span<const Candidate> sorted,
                                          std::span<const index_t> vertex_rank, SelectionStats* stats) {
  // One lane per thread that may take part (the arena's and the global limit's).
  const std::size_t threads = std::min<std::size_t>(
      static_cast<std::size_t>(oneapi::tbb::this_task_arena::max_concurrency()),
      oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism));
  const std::size_t num_lanes = std::clamp<std::size_t>(std::min(threads, sorted.size() / kMinLaneCandidates), 1, 64);
  return detail::select_in_lanes(num_vertices, sorted, vertex_rank, num_lanes, stats);
}

std::vector<std::uint8_t> detail::select_in_lanes(index_t num_vertices, std::span<const Candidate> sorted,
                                                  std::span<const index_t> vertex_rank, std::size_t num_lanes,
                                                  SelectionStats* stats) {
  const std::size_t n = sorted.size();
  HEXFLOW_ASSERT(n < kInvalid && num_lanes >= 1 && num_lanes <= 64);
  HEXFLOW_ASSERT(vertex_rank.empty() || vertex_rank.size() == num_vertices);
  // A rank out of range is refused at any lane count (the one-lane loop does not read it).
  const bool ranks_in_range = oneapi::tbb::parallel_reduce(
      oneapi::tbb::blocked_range<std::size_t>(0, vertex_rank.size(), kGrainCheap), true,
      [&](const oneapi::tbb::blocked_range<std::size_t>& r, bool ok) {
        for (std::size_t v = r.begin(); ok && v != r.end(); ++v) ok = vertex_rank[v] < num_vertices;
        return ok;
      },
      [](bool a, bool b) { return a && b; });
  HEXFLOW_ASSERT(ranks_in_range);
  if (stats) *stats = SelectionStats{num_lanes, 0, 0, 0};
  std::vector<std::uint8_t> selected(n, 0);
  if (num_lanes == 1 || num_vertices == 0) {
    const auto [num_tets, max_accepted] = tets_and_accept_bound(sorted);
    const std::size_t capacity[] = {max_accepted};
    detail::AcceptedCells cells(num_vertices, num_tets, sorted, {}, capacity);
    for (std::size_t h = 0; h < n; ++h) {
      const auto hh = static_cast<index_t>(h);
      if (cells.sunk_by_owner(hh) || cells.conflicts(hh)) continue;
      cells.accept(hh, 0);
      selected[h] = 1;
    }
    if (stats) stats->lanes = 1;
    return selected;
  }

  // Lanes: pieces of the mesh, each decided in order by one thread; they wait on each other only
  // where they meet, and only for an earlier candidate incompatible with the one at hand.
  const detail::LanePartition lp = detail::partition_into_lanes(num_vertices, sorted, vertex_rank, num_lanes);
  if (stats) {
    for (std::uint8_t s : lp.shared) stats->shared_vertices += s;
    stats->boundary_candidates = lp.boundary_candidates;
    stats->shared_list_entries = lp.at_shared.size();
  }
  const std::size_t max_accepted = detail::accept_bound(n, lp.num_tets, lp.min_core);
  std::vector<std::size_t> capacity(num_lanes);
  for (std::size_t p = 0; p < num_lanes; ++p) capacity[p] = std::min(max_accepted, lp.lane_size[p]);
  detail::AcceptedCells cells(num_vertices, lp.num_tets, sorted, lp.shared, capacity);
  // What each lane has published: every one of its candidates before `next` is decided. On lines
  // of their own, read by the other lanes.
  struct alignas(64) Published {
    std::atomic<index_t> next{0};
  };
  const std::unique_ptr<Published[]> published(new Published[num_lanes]);
  // A lane's mailbox: the `next` that a lane waiting on it needs. A lane stores into its published
  // line only when someone needs it (and now and then): a store into a line that another core
  // spins on costs a transfer between the cores each time.
  const std::unique_ptr<Published[]> wanted(new Published[num_lanes]);
  // A lane's own state, kept between its runs (another thread may take the next run up).
  struct alignas(64) Cursor {
    std::size_t h = 0;              // where the next run starts
    std::size_t since_publish = 0;
    index_t published = 0;          // this lane's `next` as last stored
    std::vector<index_t> seen;      // the other lanes' `next` as last read
    std::vector<index_t> accepted;  // in order
  };
  std::vector<Cursor> cursors(num_lanes);
  for (Cursor& c : cursors) c.seen.assign(num_lanes, 0);
  auto publish = [&](std::size_t p, Cursor& cur, std::size_t next) {
    cur.published = static_cast<index_t>(next);
    published[p].next.store(cur.published, std::memory_order_release);
  };

  // Whether every earlier candidate of another lane that is incompatible with boundary candidate h
  // of lane p is decided; if not (after spinning a while, or at once when no thread runs that
  // lane), which lane it waits on. Such a candidate shares a vertex with h, and a vertex two lanes
  // meet at is shared, so the lists of h's shared corners hold them all.
  auto earlier_decided = [&](std::size_t p, index_t h, Cursor& cur, const LaneContext& ctx, std::size_t& blocker) {
    const Candidate& c = sorted[h];
    for (index_t v : corners_of(c)) {
      if (!lp.shared[v]) continue;
      const auto at = lp.candidates_at(v);
      const auto upto = static_cast<std::size_t>(std::lower_bound(at.begin(), at.end(), h) - at.begin());
      index_t lowest_seen = kInvalid;  // every other lane's candidates before it are decided
      for (std::size_t q = 0; q < num_lanes; ++q)
        if (q != p) lowest_seen = std::min(lowest_seen, cur.seen[q]);
      for (std::size_t j = upto; j-- > 0;) {
        const index_t g = at[j];
        if (g < lowest_seen) break;
        const std::size_t q = lp.lane_of[g];
        if (q == p || g < cur.seen[q]) continue;
        if (!incompatible(c, sorted[g])) continue;
        for (index_t want = wanted[q].next.load(std::memory_order_relaxed); want < g + 1 && !wanted[q].next.compare_exchange_weak(want, g + 1, std::memory_order_relaxed);) {
        }
        for (int spins = 0;; ++spins) {
          cur.seen[q] = published[q].next.load(std::memory_order_acquire);
          if (g < cur.seen[q]) break;
          // Waited on in turn (for a candidate before h, so decided): answer at once, or both
          // lanes would spin their whole budget.
          if (wanted[p].next.load(std::memory_order_relaxed) > cur.published) publish(p, cur, h);
          if (spins >= kSpins || !ctx.running(q) || ctx.failed()) {
            blocker = q;
            return false;
          }
          hexflow::detail::pause_once();
        }
      }
    }
    return true;
  };
  auto run = [&](std::size_t p, const LaneContext& ctx) -> LaneStop {
    Cursor& cur = cursors[p];
    const std::uint64_t* mine = lp.members.data() + p * lp.words;
    auto decide = [&](index_t h) {
      if (cells.sunk_by_owner(h) || cells.conflicts(h)) return;
      cells.accept(h, p);
      cur.accepted.push_back(h);
    };
    // Three cursors over the lane's candidates: the one decided, and two ahead of it for the
    // prefetches (a lane reads about 1 in num_lanes candidates, too sparse for the hardware's
    // prefetcher: without them its 2-thread time is ~12% longer on a T').
    BitCursor at(mine, lp.words, cur.h), lines(mine, lp.words, cur.h), owners(mine, lp.words, cur.h);
    for (std::size_t k = 0; k < kAheadLines; ++k)
      if (const std::size_t a = lines.next(); a != BitCursor::kEnd) prefetch_lines(sorted[a]);
    for (std::size_t k = 0; k < kAheadOwners; ++k)
      if (const std::size_t a = owners.next(); a != BitCursor::kEnd) cells.prefetch_owners(static_cast<index_t>(a));
    for (std::size_t h; (h = at.next()) != BitCursor::kEnd;) {
      if (const std::size_t a = lines.next(); a != BitCursor::kEnd) prefetch_lines(sorted[a]);
      if (const std::size_t a = owners.next(); a != BitCursor::kEnd) cells.prefetch_owners(static_cast<index_t>(a));
      const auto hh = static_cast<index_t>(h);
      if (!(lp.boundary[h / 64] >> (h & 63) & 1)) {
        decide(hh);
        if (++cur.since_publish == kPublishEvery) {
          publish(p, cur, h + 1);
          cur.since_publish = 0;
        }
        continue;
      }
      // Sunk by an accepted owner: out whatever the other lanes do (that cell precedes h).
      if (!cells.sunk_by_owner(hh)) {
        std::size_t blocker = 0;
        if (!earlier_decided(p, hh, cur, ctx, blocker)) {
          cur.h = h;
          publish(p, cur, h);
          return {false, blocker};
        }
        decide(hh);
      }
      // A waiting lane waits for a boundary candidate: right after one, see whether it is here.
      if (wanted[p].next.load(std::memory_order_relaxed) > cur.published) {
        publish(p, cur, h + 1);
        cur.since_publish = 0;
      }
    }
    cur.h = n;
    publish(p, cur, n);
    return {true, 0};
  };
  run_lanes(num_lanes, run);
  oneapi::tbb::parallel_for(std::size_t{0}, num_lanes, [&](std::size_t p) {
    for (index_t h : cursors[p].accepted) selected[h] = 1;
  });
  return selected;
}

}  // namespace hexflow::kernels
