// detail: the parallel selection's lanes, pieces of the mesh each decided in order by one thread.
#pragma once
#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/no_init_allocator.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::kernels::detail {

/// The vertices are cut into `num_lanes` intervals of their rank along a space-filling curve,
/// balanced by candidate count; a candidate belongs to the lane of its corner of smallest rank.
/// Candidates of two lanes meet only at a shared vertex: one that a candidate of another lane
/// than the vertex's own has as a corner (a "crossing" candidate: corners in two intervals). Every
/// candidate at a vertex that is not shared belongs to that vertex's lane, so a candidate with no
/// shared corner depends on its own lane alone; one with a shared corner (a boundary candidate)
/// finds the other lanes' candidates there in `at_shared`.
struct LanePartition {
  std::size_t num_lanes = 1;
  std::vector<std::uint8_t> lane_of;            ///< per candidate
  NoInitVector<std::uint64_t> members;          ///< lane p's candidates: bits [p * words, (p + 1) * words)
  NoInitVector<std::uint64_t> boundary;         ///< candidates with a shared corner, as bits
  std::size_t words = 0;                        ///< 64-bit words per candidate bit set
  std::vector<std::size_t> lane_size;           ///< candidates per lane
  std::vector<std::uint8_t> shared;             ///< per vertex
  NoInitVector<index_t> shared_id;              ///< per vertex: its list in at_shared (shared ones)
  std::vector<std::size_t> at_shared_start;     ///< per shared vertex, then the end
  NoInitVector<index_t> at_shared;              ///< the candidates at each shared vertex, ascending
  std::size_t boundary_candidates = 0;
  std::size_t num_tets = 0;   ///< one past the largest tet id named (core tets and face slivers)
  std::size_t min_core = 8;   ///< the fewest distinct core tets of a candidate

  std::span<const index_t> candidates_at(index_t v) const {
    const index_t s = shared_id[v];
    return {at_shared.data() + at_shared_start[s], at_shared_start[s + 1] - at_shared_start[s]};
  }
};

/// The distinct core tet ids a candidate gives (a candidate without them is legal input).
inline std::size_t distinct_core_tets(const Candidate& c) {
  std::size_t core = 0;
  const auto& ts = c.tets;  // sorted: a repeated id is next to its copy
  for (std::size_t k = 0; k < c.num_tets; ++k) core += ts[k] != kInvalid && (k == 0 || ts[k] != ts[k - 1]) ? 1 : 0;
  return core;
}

/// The most cells the selection can accept: accepted cells share no core tet, so with at least
/// two each, at most num_tets / min_core of them.
inline std::size_t accept_bound(std::size_t num_candidates, std::size_t num_tets, std::size_t min_core) {
  return min_core >= 2 ? std::min(num_candidates, num_tets / min_core + 1) : num_candidates;
}

/// What the selection's tables are sized by, gathered over candidates: the tets they name (core
/// tets and face slivers) and the fewest distinct core tets of one of them.
struct TetRange {
  std::size_t num_tets = 0, min_core = 8;
  void add(const Candidate& c) {
    for (TetId t : c.tets) num_tets = t == kInvalid ? num_tets : std::max<std::size_t>(num_tets, std::size_t{t} + 1);
    for (TetId t : c.slivers) num_tets = t == kInvalid ? num_tets : std::max<std::size_t>(num_tets, std::size_t{t} + 1);
    min_core = std::min(min_core, distinct_core_tets(c));
  }
  void add(const TetRange& o) {
    num_tets = std::max(num_tets, o.num_tets);
    min_core = std::min(min_core, o.min_core);
  }
};

/// select_parallel with exactly `num_lanes` lanes (1: the candidates one after the other), however
/// many threads run them: select_parallel picks one lane per thread, tests pick their own.
std::vector<std::uint8_t> select_in_lanes(index_t num_vertices, std::span<const Candidate> sorted,
                                          std::span<const index_t> vertex_rank, std::size_t num_lanes,
                                          SelectionStats* stats);

/// `vertex_rank`: each vertex's place along a space-filling curve; empty when the vertex numbers
/// are such a place (a mesh numbered along one). Deterministic for a given lane count.
LanePartition partition_into_lanes(index_t num_vertices, std::span<const Candidate> sorted,
                                   std::span<const index_t> vertex_rank, std::size_t num_lanes);

}  // namespace hexflow::kernels::detail
