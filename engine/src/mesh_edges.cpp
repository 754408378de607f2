#include "hexflow/engine/mesh_edges.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <numeric>

#include "detail/edge_buckets.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

using Range = oneapi::tbb::blocked_range<std::size_t>;

EdgeId MeshEdges::find(VertId a, VertId b) const {
  if (a > b) std::swap(a, b);
  if (std::size_t{a} + 1 >= lo_ptr.size()) return kInvalid;
  const auto first = edges.begin() + lo_ptr[a], last = edges.begin() + lo_ptr[a + 1];
  const std::array<VertId, 2> key = {a, b};
  const auto it = std::lower_bound(first, last, key);
  return it != last && *it == key ? static_cast<EdgeId>(it - edges.begin()) : kInvalid;
}

namespace detail {

EdgeBuckets unique_edges_by_lo(const TetMesh& mesh) {
  const std::size_t nt = mesh.tets.size(), nv = mesh.points.size();
  EdgeBuckets out;
  out.lo_ptr.assign(nv + 1, 0);
  if (nt == 0) return out;
  std::vector<std::atomic<std::size_t>> cursor(nv + 1);
  std::atomic<bool> out_of_range{false};
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tet& tet = mesh.tets[t];
      if (std::max({tet[0], tet[1], tet[2], tet[3]}) >= nv) {
        out_of_range.store(true, std::memory_order_relaxed);
        continue;
      }
      for (const auto& e : kTetEdges)
        cursor[std::min(tet[e[0]], tet[e[1]])].fetch_add(1, std::memory_order_relaxed);
    }
  });
  HEXFLOW_ASSERT(!out_of_range.load());
  std::vector<std::size_t> ptr(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    ptr[v + 1] = ptr[v] + cursor[v].load(std::memory_order_relaxed);
    cursor[v].store(ptr[v], std::memory_order_relaxed);
  }
  std::vector<VertId> hi(ptr[nv]);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (const auto& e : kTetEdges) {
        const VertId a = mesh.tets[t][e[0]], b = mesh.tets[t][e[1]];
        hi[cursor[std::min(a, b)].fetch_add(1, std::memory_order_relaxed)] = std::max(a, b);
      }
  });
  // Each bucket sorted and made unique in place; its unique count lands in lo_ptr[v + 1].
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const auto first = hi.begin() + static_cast<std::ptrdiff_t>(ptr[v]);
      const auto last = hi.begin() + static_cast<std::ptrdiff_t>(ptr[v + 1]);
      std::sort(first, last);
      out.lo_ptr[v + 1] = static_cast<index_t>(std::unique(first, last) - first);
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
      std::copy_n(hi.begin() + static_cast<std::ptrdiff_t>(ptr[v]), out.lo_ptr[v + 1] - out.lo_ptr[v],
                  out.hi.begin() + out.lo_ptr[v]);
  });
  return out;
}

double mean_edge_length(const EdgeBuckets& e, const std::vector<Vec3>& points) {
  if (e.hi.empty()) return 0.0;
  const std::size_t nv = e.lo_ptr.size() - 1;
  // Per vertex, then the vertices in order: the sum's shape depends on the mesh alone.
  const double sum = deterministic_sum(nv, 0.0, [&](std::size_t v) {
    double s = 0;
    for (index_t k = e.lo_ptr[v]; k != e.lo_ptr[v + 1]; ++k) s += (points[v] - points[e.hi[k]]).norm();
    return s;
  });
  return sum / static_cast<double>(e.hi.size());
}

}  // namespace detail

MeshEdges build_mesh_edges(const TetMesh& mesh) {
  detail::EdgeBuckets b = detail::unique_edges_by_lo(mesh);
  MeshEdges m;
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
  if (edges.edges.empty()) return 0.0;
  // Grouped exactly as detail::mean_edge_length: bitwise the same as average_edge_length(mesh).
  const double sum = deterministic_sum(edges.lo_ptr.size() - 1, 0.0, [&](std::size_t v) {
    double s = 0;
    for (index_t k = edges.lo_ptr[v]; k != edges.lo_ptr[v + 1]; ++k) s += (points[v] - points[edges.edges[k][1]]).norm();
    return s;
  });
  return sum / static_cast<double>(edges.edges.size());
}

std::vector<EdgeId> tet_edge_ids(const TetMesh& mesh, const MeshEdges& edges) {
  std::vector<EdgeId> ids(6 * mesh.tets.size());
  oneapi::tbb::parallel_for(Range(0, mesh.tets.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (unsigned e = 0; e < 6; ++e)
        ids[6 * t + e] = edges.find(mesh.tets[t][kTetEdges[e][0]], mesh.tets[t][kTetEdges[e][1]]);
  });
  return ids;
}

}  // namespace hexflow
