#include "hexflow/engine/mesh_edges.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>

#include "detail/edge_keys.h"
#include "hexflow/engine/cell_tables.h"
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

MeshEdges build_mesh_edges(const TetMesh& mesh) {
  std::vector<std::uint64_t> keys(6 * mesh.tets.size());
  oneapi::tbb::parallel_for(Range(0, mesh.tets.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (unsigned e = 0; e < 6; ++e)
        keys[6 * t + e] = detail::edge_key(mesh.tets[t][kTetEdges[e][0]], mesh.tets[t][kTetEdges[e][1]]);
  });
  oneapi::tbb::parallel_sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  MeshEdges m;
  m.edges.resize(keys.size());
  oneapi::tbb::parallel_for(Range(0, keys.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t e = r.begin(); e != r.end(); ++e) m.edges[e] = {detail::edge_key_lo(keys[e]), detail::edge_key_hi(keys[e])};
  });
  m.lo_ptr.assign(mesh.points.size() + 1, 0);
  for (const auto& e : m.edges) ++m.lo_ptr[e[0] + 1];
  for (std::size_t v = 0; v < mesh.points.size(); ++v) m.lo_ptr[v + 1] += m.lo_ptr[v];
  // Vertex -> edges: counting sort by endpoint keeps edge ids increasing within each vertex.
  m.vertex_ptr.assign(mesh.points.size() + 1, 0);
  for (const auto& e : m.edges) {
    ++m.vertex_ptr[e[0] + 1];
    ++m.vertex_ptr[e[1] + 1];
  }
  for (std::size_t v = 0; v < mesh.points.size(); ++v) m.vertex_ptr[v + 1] += m.vertex_ptr[v];
  m.vertex_edge.resize(2 * m.edges.size());
  std::vector<std::size_t> cursor(m.vertex_ptr.begin(), m.vertex_ptr.end() - 1);
  for (std::size_t e = 0; e < m.edges.size(); ++e) {
    m.vertex_edge[cursor[m.edges[e][0]]++] = static_cast<EdgeId>(e);
    m.vertex_edge[cursor[m.edges[e][1]]++] = static_cast<EdgeId>(e);
  }
  return m;
}

double mean_edge_length(const MeshEdges& edges, std::span<const Vec3> points) {
  if (edges.edges.empty()) return 0.0;
  const double sum = deterministic_sum(edges.edges.size(), 0.0, [&](std::size_t e) {
    return (points[edges.edges[e][0]] - points[edges.edges[e][1]]).norm();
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
