/// detail: the counting pass of the per-vertex bucket sorts (adjacency, edges): engine-internal.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::detail {

/// f(tet) for every tet, in parallel; throws InternalError if a tet names a vertex past the
/// points (the buckets are per vertex: such an index must not be written through). Meshes are
/// validated before, so this is a guard, not a diagnostic.
template <class F>
void for_each_tet_checked(const TetMesh& mesh, F&& f) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t nv = mesh.points.size();
  std::atomic<bool> out_of_range{false};
  oneapi::tbb::parallel_for(Range(0, mesh.tets.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      const Tet& tet = mesh.tets[t];
      if (std::max({tet[0], tet[1], tet[2], tet[3]}) >= nv) {
        out_of_range.store(true, std::memory_order_relaxed);
        continue;
      }
      f(tet);
    }
  });
  HEXFLOW_ASSERT(!out_of_range.load());
}

}  // namespace hexflow::detail
