#include "morton_copy.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
}  // namespace

MortonCopy morton_copy(const TetMesh& mesh, const TetAdjacency& adj) {
  MortonRenumbering r = renumber_along_morton(mesh);
  MortonCopy c;
  c.mesh = std::move(r.mesh);
  c.input_vertex = std::move(r.old_vertex);
  c.input_tet = std::move(r.old_tet);
  const std::size_t nt = mesh.tets.size();
  c.adj.opposite.resize(4 * nt);
  c.adj.num_border_facets = adj.num_border_facets;
  c.adj.num_nonmanifold_facets = adj.num_nonmanifold_facets;
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap), [&](const Range& rr) {
    for (std::size_t t = rr.begin(); t != rr.end(); ++t) {
      const TetId from = c.input_tet[t];
      for (unsigned k = 0; k < 4; ++k) {
        const FacetId f = adj.opposite[facet_of(from, k)];
        c.adj.opposite[facet_of(static_cast<TetId>(t), k)] =
            f == kBorder || f == kNonManifold ? f : facet_of(r.new_tet[tet_of(f)], local_of(f));
      }
    }
  });
  return c;
}

}  // namespace hexflow::kernels::detail
