#include "hexflow/engine/tet_adjacency.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>

#include "detail/tet_counting.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {
// A facet within the bucket of its smallest vertex: (middle, largest vertex) then its id.
// Sorting a bucket groups equal triangles, and the id makes every key unique, so the order
// (and therefore the result) is the same at any thread count.
struct FacetKey {
  std::uint64_t tail;
  FacetId f;
  bool operator<(const FacetKey& o) const { return tail < o.tail || (tail == o.tail && f < o.f); }
};

// Parity of the permutation sorting the facet's outward vertex order: two tets glued properly
// see their common triangle with opposite orientations, hence opposite parities.
bool facet_parity(const Tet& t, unsigned lf) {
  const index_t a = t[kTetFacetVerts[lf][0]], b = t[kTetFacetVerts[lf][1]], c = t[kTetFacetVerts[lf][2]];
  return ((a > b) + (a > c) + (b > c)) % 2;
}

std::array<index_t, 3> sorted_facet(const Tet& t, unsigned lf) {
  std::array<index_t, 3> v = {t[kTetFacetVerts[lf][0]], t[kTetFacetVerts[lf][1]], t[kTetFacetVerts[lf][2]]};
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  if (v[1] > v[2]) std::swap(v[1], v[2]);
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  return v;
}
}  // namespace

TetAdjacency build_tet_adjacency(const TetMesh& mesh) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t nt = mesh.tets.size(), nv = mesh.points.size();
  HEXFLOW_ASSERT(nt <= kMaxTets);
  const std::size_t nf = 4 * nt;
  TetAdjacency adj;
  adj.opposite.resize(nf);
  if (nt == 0) return adj;

  // Facets bucketed by their smallest vertex (a counting sort: ~24 facets a bucket), then each
  // bucket sorted in cache. One global sort of the 4 n keys instead took twice as long.
  std::vector<std::atomic<index_t>> cursor(nv + 1);
  detail::for_each_tet_checked(mesh, [&](const Tet& tet) {
    for (unsigned lf = 0; lf < 4; ++lf) cursor[sorted_facet(tet, lf)[0]].fetch_add(1, std::memory_order_relaxed);
  });
  std::vector<std::size_t> ptr(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    ptr[v + 1] = ptr[v] + cursor[v].load(std::memory_order_relaxed);
    cursor[v].store(static_cast<index_t>(ptr[v]), std::memory_order_relaxed);
  }
  // Not value-initialized: the scatter writes every key, touching the pages in parallel.
  const auto keys = std::make_unique_for_overwrite<FacetKey[]>(nf);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (unsigned lf = 0; lf < 4; ++lf) {
        const auto v = sorted_facet(mesh.tets[t], lf);
        const index_t at = cursor[v[0]].fetch_add(1, std::memory_order_relaxed);
        keys[at] = {(std::uint64_t{v[1]} << 32) | v[2], static_cast<FacetId>(4 * t + lf)};
      }
  });

  auto parity = [&](FacetId f) { return facet_parity(mesh.tets[tet_of(f)], local_of(f)); };
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      FacetKey* first = keys.get() + ptr[v];
      FacetKey* last = keys.get() + ptr[v + 1];
      std::sort(first, last);
      for (auto i = first; i != last;) {
        auto j = i + 1;
        while (j != last && j->tail == i->tail) ++j;
        if (j - i == 1) {
          adj.opposite[i->f] = kBorder;
        } else if (j - i == 2 && parity(i->f) != parity((i + 1)->f)) {
          adj.opposite[i->f] = (i + 1)->f;
          adj.opposite[(i + 1)->f] = i->f;
        } else {  // three or more tets, or two on the same side (folded over / duplicated)
          for (auto k = i; k != j; ++k) adj.opposite[k->f] = kNonManifold;
        }
        i = j;
      }
    }
  });
  adj.num_border_facets =
      deterministic_sum(nf, std::size_t{0}, [&](std::size_t f) -> std::size_t { return adj.opposite[f] == kBorder; });
  adj.num_nonmanifold_facets = deterministic_sum(
      nf, std::size_t{0}, [&](std::size_t f) -> std::size_t { return adj.opposite[f] == kNonManifold; });
  return adj;
}

}  // namespace hexflow
