#include "morton_copy.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

std::vector<index_t> inverse(const std::vector<index_t>& order) {
  std::vector<index_t> rank(order.size());
  oneapi::tbb::parallel_for(Range(0, order.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) rank[order[i]] = static_cast<index_t>(i);
  });
  return rank;
}
}  // namespace

MortonCopy morton_copy(const TetMesh& mesh, const TetAdjacency& adj) {
  MortonCopy c;
  const std::size_t nv = mesh.points.size(), nt = mesh.tets.size();
  const MortonCoder code(bounding_box(mesh.points));
  std::vector<std::uint64_t> key(nv);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) key[i] = code(mesh.points[i]);
  });
  c.input_vertex = order_by_key(key);
  const std::vector<index_t> vertex_rank = inverse(c.input_vertex);
  key.assign(nt, 0);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tet& q = mesh.tets[t];
      key[t] = code((mesh.points[q[0]] + mesh.points[q[1]] + mesh.points[q[2]] + mesh.points[q[3]]) * 0.25);
    }
  });
  c.input_tet = order_by_key(key);
  const std::vector<index_t> tet_rank = inverse(c.input_tet);
  std::vector<std::uint64_t>().swap(key);

  c.mesh.points.resize(nv);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) c.mesh.points[i] = mesh.points[c.input_vertex[i]];
  });
  c.mesh.tets.resize(nt);
  c.adj.opposite.resize(4 * nt);
  c.adj.num_border_facets = adj.num_border_facets;
  c.adj.num_nonmanifold_facets = adj.num_nonmanifold_facets;
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const TetId from = c.input_tet[t];
      for (unsigned k = 0; k < 4; ++k) {
        c.mesh.tets[t][k] = vertex_rank[mesh.tets[from][k]];
        const FacetId f = adj.opposite[facet_of(from, k)];
        c.adj.opposite[facet_of(static_cast<TetId>(t), k)] =
            f == kBorder || f == kNonManifold ? f : facet_of(tet_rank[tet_of(f)], local_of(f));
      }
    }
  });
  return c;
}

}  // namespace hexflow::kernels::detail
