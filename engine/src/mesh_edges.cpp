#include "hexflow/engine/mesh_edges.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <numeric>
#include <type_traits>

#include "detail/edge_buckets.h"
#include "detail/tet_counting.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

using Range = oneapi::tbb::blocked_range<std::size_t>;

namespace detail {

namespace {
// A tet edge in the bucket of its smaller end: the larger end alone, or with the slot 6 t + e
// it came from below it, so that the sort also tells each slot its edge.
template <bool kSlots>
using BucketKey = std::conditional_t<kSlots, std::uint64_t, VertId>;

template <bool kSlots>
BucketKey<kSlots> bucket_key(VertId hi, std::size_t slot) {
  if constexpr (kSlots)
    return std::uint64_t{hi} << 32 | slot;
  else
    return hi;
}
template <bool kSlots>
VertId hi_of(BucketKey<kSlots> k) {
  if constexpr (kSlots)
    return static_cast<VertId>(k >> 32);
  else
    return k;
}

template <bool kSlots>
EdgeBuckets bucket_edges(const TetMesh& mesh, NoInitVector<EdgeId>* tet_edge) {
  const std::size_t nt = mesh.tets.size(), nv = mesh.points.size();
  EdgeBuckets out;
  out.lo_ptr.assign(nv + 1, 0);
  if constexpr (kSlots) {
    HEXFLOW_ASSERT(6 * nt < kInvalid);  // slots fit the key's low 32 bits
    tet_edge->resize(6 * nt);
  }
  if (nt == 0) return out;
  std::vector<std::size_t> ptr(nv + 1, 0);
  detail::for_each_tet_checked(mesh, [&](const Tet& tet) {
    for (const auto& e : kTetEdges)
      std::atomic_ref<std::size_t>(ptr[std::min(tet[e[0]], tet[e[1]]) + 1]).fetch_add(1, std::memory_order_relaxed);
  });
  for (std::size_t v = 0; v < nv; ++v) ptr[v + 1] += ptr[v];
  std::vector<std::size_t> cursor(ptr.begin(), ptr.end() - 1);
  // Not value-initialized: the scatter below writes every key, and so touches the pages in parallel.
  const auto keys = std::make_unique_for_overwrite<BucketKey<kSlots>[]>(ptr[nv]);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (std::size_t k = 0; k < 6; ++k) {
        const VertId a = mesh.tets[t][kTetEdges[k][0]], b = mesh.tets[t][kTetEdges[k][1]];
        const std::size_t at = std::atomic_ref<std::size_t>(cursor[std::min(a, b)]).fetch_add(1, std::memory_order_relaxed);
        keys[at] = bucket_key<kSlots>(std::max(a, b), 6 * t + k);
      }
  });
  // Each bucket sorted, its distinct ends moved to its front (their count lands in
  // lo_ptr[v + 1]); a slot first gets its edge's rank within the bucket.
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      BucketKey<kSlots>* first = keys.get() + ptr[v];
      BucketKey<kSlots>* last = keys.get() + ptr[v + 1];
      std::sort(first, last);
      index_t unique = 0;
      for (const BucketKey<kSlots>* i = first; i != last; ++i) {
        const BucketKey<kSlots> key = *i;  // read before the front may overwrite it
        const VertId hi = hi_of<kSlots>(key);
        if (unique == 0 || hi_of<kSlots>(first[unique - 1]) != hi) first[unique++] = bucket_key<kSlots>(hi, 0);
        if constexpr (kSlots) (*tet_edge)[key & 0xffffffffu] = unique - 1;
      }
      out.lo_ptr[v + 1] = unique;
    }
  });
  std::size_t total = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    total += out.lo_ptr[v + 1];
    HEXFLOW_ASSERT(total < kInvalid);  // edge ids are 32-bit
    out.lo_ptr[v + 1] = static_cast<index_t>(total);
  }
  out.hi.resize(total);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v)
      for (index_t u = 0; u != out.lo_ptr[v + 1] - out.lo_ptr[v]; ++u) out.hi[out.lo_ptr[v] + u] = hi_of<kSlots>(keys[ptr[v] + u]);
  });
  if constexpr (kSlots)  // ranks -> ids
    oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t)
        for (std::size_t k = 0; k < 6; ++k)
          (*tet_edge)[6 * t + k] += out.lo_ptr[std::min(mesh.tets[t][kTetEdges[k][0]], mesh.tets[t][kTetEdges[k][1]])];
    });
  return out;
}
}  // namespace

EdgeBuckets unique_edges_by_lo(const TetMesh& mesh, NoInitVector<EdgeId>* tet_edge) {
  return tet_edge ? bucket_edges<true>(mesh, tet_edge) : bucket_edges<false>(mesh, nullptr);
}

double mean_edge_length(const EdgeBuckets& e, const std::vector<Vec3>& points) {
  return mean_length_by_lo(e.lo_ptr, points, [&](index_t k) { return e.hi[k]; });
}

}  // namespace detail

MeshEdges build_mesh_edges(const TetMesh& mesh) {
  MeshEdges m;
  detail::EdgeBuckets b = detail::unique_edges_by_lo(mesh, &m.tet_edge);
  m.edges.resize(b.hi.size());
  oneapi::tbb::parallel_for(Range(0, mesh.points.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v)
      for (index_t e = b.lo_ptr[v]; e != b.lo_ptr[v + 1]; ++e) m.edges[e] = {static_cast<VertId>(v), b.hi[e]};
  });
  m.lo_ptr = std::move(b.lo_ptr);
  // Vertex -> edges, ids increasing: first the edges (u, v) with u < v, whose ids all come
  // before lo_ptr[v], then v's own bucket. The first part is scattered with atomic cursors
  // and sorted per vertex (a few entries), so the lists do not depend on the thread count.
  const std::size_t nv = mesh.points.size();
  std::vector<index_t> hi_count(nv, 0);
  oneapi::tbb::parallel_for(Range(0, m.edges.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t e = r.begin(); e != r.end(); ++e)
      std::atomic_ref<index_t>(hi_count[m.edges[e][1]]).fetch_add(1, std::memory_order_relaxed);
  });
  m.vertex_ptr.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) m.vertex_ptr[v + 1] = m.vertex_ptr[v] + hi_count[v] + (m.lo_ptr[v + 1] - m.lo_ptr[v]);
  std::vector<std::size_t> cursor(m.vertex_ptr.begin(), m.vertex_ptr.end() - 1);
  m.vertex_edge.resize(2 * m.edges.size());
  oneapi::tbb::parallel_for(Range(0, m.edges.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t e = r.begin(); e != r.end(); ++e)
      m.vertex_edge[std::atomic_ref<std::size_t>(cursor[m.edges[e][1]]).fetch_add(1, std::memory_order_relaxed)] =
          static_cast<EdgeId>(e);
  });
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const auto first = m.vertex_edge.begin() + static_cast<std::ptrdiff_t>(m.vertex_ptr[v]);
      const auto mid = first + hi_count[v];
      std::sort(first, mid);
      std::iota(mid, m.vertex_edge.begin() + static_cast<std::ptrdiff_t>(m.vertex_ptr[v + 1]), m.lo_ptr[v]);
    }
  });
  return m;
}

double mean_edge_length(const MeshEdges& edges, std::span<const Vec3> points) {
  // Summed as detail::mean_edge_length: bitwise the same as average_edge_length(mesh).
  return detail::mean_length_by_lo(edges.lo_ptr, points, [&](index_t k) { return edges.edges[k][1]; });
}

}  // namespace hexflow
