#include "detail/selection_lanes.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/combinable.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>

#include "hexflow/engine/errors.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr std::size_t kMaxLanes = 64;
constexpr std::size_t kBuckets = 1024;     // rank intervals the lanes' cuts fall between
constexpr std::size_t kSamples = 16384;    // candidates sampled to place the cuts
constexpr std::size_t kChunkWords = 256;   // 16 k candidates per task of the list building
}  // namespace

LanePartition partition_into_lanes(index_t num_vertices, std::span<const Candidate> sorted,
                                   std::span<const index_t> vertex_rank, std::size_t num_lanes) {
  const std::size_t n = sorted.size(), nv = num_vertices, K = num_lanes;
  HEXFLOW_ASSERT(K >= 1 && K <= kMaxLanes && n < kInvalid && nv > 0);
  HEXFLOW_ASSERT(vertex_rank.empty() || vertex_rank.size() == nv);
  LanePartition lp;
  lp.num_lanes = K;
  // Each vertex's bucket: an interval of the rank (checked: a rank is a place among the vertices).
  std::vector<std::uint16_t> bucket(nv);
  oneapi::tbb::parallel_for(Range(0, nv, 16384), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const std::uint64_t rank = vertex_rank.empty() ? v : vertex_rank[v];
      HEXFLOW_ASSERT(rank < nv);
      bucket[v] = static_cast<std::uint16_t>(rank * kBuckets / nv);
    }
  });
  // The cuts: bucket intervals of about equal candidate counts, from a sample of the candidates'
  // keys (the smallest bucket of their corners: that of their corner of smallest rank).
  auto key_bucket = [&](const Candidate& c) {
    std::uint16_t b = bucket[c.corners[0]];
    for (int k = 1; k < num_corners(c.type); ++k) b = std::min(b, bucket[c.corners[static_cast<std::size_t>(k)]]);
    return b;
  };
  std::array<std::size_t, kBuckets> hist{};
  const std::size_t step = std::max<std::size_t>(1, n / kSamples);
  std::size_t samples = 0;
  for (std::size_t h = 0; h < n; h += step, ++samples) ++hist[key_bucket(sorted[h])];
  std::array<std::uint8_t, kBuckets> part_of_bucket{};
  for (std::size_t b = 0, p = 0, acc = 0; b < kBuckets; ++b) {
    part_of_bucket[b] = static_cast<std::uint8_t>(p);
    acc += hist[b];
    while (p + 1 < K && acc * K >= (p + 1) * samples) ++p;
  }
  // Each vertex's lane; a candidate's is its smallest corner's (the lanes are rank intervals in order).
  std::vector<std::uint8_t> part(nv);
  oneapi::tbb::parallel_for(Range(0, nv, 16384), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) part[v] = part_of_bucket[bucket[v]];
  });

  // Lanes, and the shared vertices: the corners of a crossing candidate outside its own lane.
  lp.words = (n + 63) / 64;
  lp.lane_of.resize(n);
  lp.members.resize(K * lp.words);
  lp.shared.assign(nv, 0);
  // Per thread: the candidates of each lane, and the tets named (this pass reads every candidate
  // anyway; another one would cost as much as this one).
  struct Counts {
    std::array<std::size_t, kMaxLanes> size{};
    TetRange tets;
  };
  oneapi::tbb::combinable<Counts> counts;
  oneapi::tbb::parallel_for(Range(0, lp.words, 16), [&](const Range& r) {
    Counts& cnt = counts.local();
    auto& size = cnt.size;
    std::array<std::uint64_t, kMaxLanes> bits;
    for (std::size_t w = r.begin(); w != r.end(); ++w) {
      std::fill_n(bits.begin(), K, 0);
      for (std::size_t h = 64 * w; h < std::min(n, 64 * w + 64); ++h) {
        const Candidate& c = sorted[h];
        const int nc = num_corners(c.type);
        for (int k = 0; k < nc; ++k) {  // the preconditions (recombine.h), where checks are cheap
          HEXFLOW_DEBUG_ASSERT(c.corners[static_cast<std::size_t>(k)] < nv);
          for (int j = 0; j < k; ++j) HEXFLOW_DEBUG_ASSERT(c.corners[static_cast<std::size_t>(j)] != c.corners[static_cast<std::size_t>(k)]);
        }
        std::uint8_t p = part[c.corners[0]];
        bool crossing = false;
        for (int k = 1; k < nc; ++k) {
          const std::uint8_t q = part[c.corners[static_cast<std::size_t>(k)]];
          crossing |= q != p;
          p = std::min(p, q);
        }
        lp.lane_of[h] = p;
        cnt.tets.add(c);
        bits[p] |= std::uint64_t{1} << (h & 63);
        ++size[p];
        if (!crossing) continue;
        for (int k = 0; k < nc; ++k) {
          const index_t v = c.corners[static_cast<std::size_t>(k)];
          if (part[v] != p) std::atomic_ref<std::uint8_t>(lp.shared[v]).store(1, std::memory_order_relaxed);
        }
      }
      for (std::size_t p = 0; p < K; ++p) lp.members[p * lp.words + w] = bits[p];
    }
  });
  lp.lane_size.assign(K, 0);
  TetRange tets;
  counts.combine_each([&](const Counts& c) {
    for (std::size_t p = 0; p < K; ++p) lp.lane_size[p] += c.size[p];
    tets.add(c.tets);
  });
  lp.num_tets = tets.num_tets;
  lp.min_core = tets.min_core;

  // The candidates at each shared vertex.
  lp.shared_id.resize(nv);
  std::size_t num_shared = 0;
  for (std::size_t v = 0; v < nv; ++v) lp.shared_id[v] = lp.shared[v] ? static_cast<index_t>(num_shared++) : kInvalid;
  lp.boundary.resize(lp.words);
  const std::size_t chunks = (lp.words + kChunkWords - 1) / kChunkWords;
  struct Entry {
    index_t shared_vertex, candidate;
  };
  std::vector<std::vector<Entry>> found(chunks);
  oneapi::tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ch) {
    for (std::size_t w = ch * kChunkWords; w < std::min(lp.words, (ch + 1) * kChunkWords); ++w) {
      std::uint64_t bits = 0;
      for (std::size_t h = 64 * w; h < std::min(n, 64 * w + 64); ++h) {
        const Candidate& c = sorted[h];
        for (int k = 0; k < num_corners(c.type); ++k) {
          const index_t v = c.corners[static_cast<std::size_t>(k)];
          if (!lp.shared[v]) continue;
          bits |= std::uint64_t{1} << (h & 63);
          found[ch].push_back({lp.shared_id[v], static_cast<index_t>(h)});
        }
      }
      lp.boundary[w] = bits;
    }
  });
  std::vector<std::size_t> start(num_shared + 1, 0);
  for (const auto& f : found)
    for (const Entry& e : f) ++start[e.shared_vertex + 1];
  for (std::size_t s = 0; s < num_shared; ++s) start[s + 1] += start[s];
  lp.at_shared.resize(start[num_shared]);
  // Chunks in order and each chunk's entries in order: every list comes out ascending.
  {
    std::vector<std::size_t> cursor(start.begin(), start.end() - 1);
    for (const auto& f : found)
      for (const Entry& e : f) lp.at_shared[cursor[e.shared_vertex]++] = e.candidate;
  }
  lp.at_shared_start = std::move(start);
  for (std::size_t w = 0; w < lp.words; ++w) lp.boundary_candidates += static_cast<std::size_t>(std::popcount(lp.boundary[w]));
  return lp;
}

}  // namespace hexflow::kernels::detail
