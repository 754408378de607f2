#include "hexflow/engine/tet_adjacency.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

namespace {
// A facet as two 64-bit words: (smallest, middle vertex) then (largest vertex, facet id).
// Sorting them groups equal triangles, and the facet id makes every key unique, so the sorted
// order (and therefore the result) is the same at any thread count.
struct FacetKey {
  std::uint64_t hi, lo;
  bool operator<(const FacetKey& o) const { return hi < o.hi || (hi == o.hi && lo < o.lo); }
  bool same_triangle(const FacetKey& o) const { return hi == o.hi && (lo >> 32) == (o.lo >> 32); }
  FacetId facet() const { return static_cast<FacetId>(lo & 0xffffffffu); }
};

// Parity of the permutation sorting the facet's outward vertex order: two tets glued properly
// see their common triangle with opposite orientations, hence opposite parities.
bool facet_parity(const Tet& t, unsigned lf) {
  const index_t a = t[kTetFacetVerts[lf][0]], b = t[kTetFacetVerts[lf][1]], c = t[kTetFacetVerts[lf][2]];
  return ((a > b) + (a > c) + (b > c)) % 2;
}

FacetKey make_key(const Tet& t, unsigned lf, FacetId f) {
  std::array<index_t, 3> v = {t[kTetFacetVerts[lf][0]], t[kTetFacetVerts[lf][1]], t[kTetFacetVerts[lf][2]]};
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  if (v[1] > v[2]) std::swap(v[1], v[2]);
  if (v[0] > v[1]) std::swap(v[0], v[1]);
  return {(std::uint64_t{v[0]} << 32) | v[1], (std::uint64_t{v[2]} << 32) | f};
}
}  // namespace

TetAdjacency build_tet_adjacency(const TetMesh& mesh) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t nt = mesh.tets.size();
  HEXFLOW_ASSERT(nt <= kMaxTets);
  const std::size_t nf = 4 * nt;

  std::vector<FacetKey> keys(nf);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (unsigned lf = 0; lf < 4; ++lf)
        keys[4 * t + lf] = make_key(mesh.tets[t], lf, static_cast<FacetId>(4 * t + lf));
  });
  oneapi::tbb::parallel_sort(keys.begin(), keys.end());

  TetAdjacency adj;
  adj.opposite.resize(nf);
  auto parity = [&](FacetId f) { return facet_parity(mesh.tets[tet_of(f)], local_of(f)); };
  // Each run of equal triangles is handled by the task that owns its first key.
  oneapi::tbb::parallel_for(Range(0, nf, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (i > 0 && keys[i].same_triangle(keys[i - 1])) continue;
      std::size_t j = i + 1;
      while (j < nf && keys[j].same_triangle(keys[i])) ++j;
      const std::size_t run = j - i;
      if (run == 1) {
        adj.opposite[keys[i].facet()] = kBorder;
      } else if (run == 2 && parity(keys[i].facet()) != parity(keys[i + 1].facet())) {
        adj.opposite[keys[i].facet()] = keys[i + 1].facet();
        adj.opposite[keys[i + 1].facet()] = keys[i].facet();
      } else {  // three or more tets, or two on the same side (folded over / duplicated)
        for (std::size_t k = i; k < j; ++k) adj.opposite[keys[k].facet()] = kNonManifold;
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
