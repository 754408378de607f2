/// detail: the Delaunay tetrahedralization of many points as slabs triangulated in parallel and
/// merged exactly (the restricted Delaunay triangulation's serial part, once per round).
#pragma once
#include <cstddef>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/tet_adjacency.h"

namespace hexflow::kernels::detail {

struct SlabDelaunay {
  std::vector<Tet> tets;   ///< positively oriented, over point indices
  TetAdjacency adjacency;  ///< of `tets`
  std::size_t slabs = 1;   ///< 1: one TetGen run of all the points
  std::size_t merged_points = 0;  ///< points of the slabs' unproven tets, triangulated again together
  /// Why the slabs were given up for one run of all the points (a slab's or U's run failed,
  /// U too large, the merge's check); null when they were not.
  const char* fallback = nullptr;
};

/// The Delaunay tetrahedralization of `points`, which must be in general position (the
/// refinement's jittered seeds): then it is unique, and this returns the same tets as one
/// TetGen run (in another order).
///
/// The points are cut into `slabs` slabs of equal count along the longest axis of their box,
/// and each slab is triangulated by TetGen in parallel. A slab's tet is a tet of the whole
/// triangulation when no point of another slab lies in its circumsphere, and a slab's hull
/// facet is one of the whole hull when no other slab's point lies beyond it (floating-point
/// tests with a margin: a doubtful case counts as a conflict). Every tet of the whole
/// triangulation that is not proven this way has all its vertices among the vertices of the
/// slabs' conflicting tets and facets (the union of the circumballs around a vertex covers
/// every empty ball through it), so one more TetGen run of those points U holds it; of that
/// run's tets, those of the region the proven tets leave uncovered are taken (a flood fill from
/// the proven tets' open facets, never crossing one). The result is checked (manifold, every
/// point used, a boundary of one sphere: F = 2 V - 4); where the check or a slab run fails, or
/// U is more than half the points, one run of all the points is returned instead.
///
/// The last `shared` points join every slab; where there are any, they must enclose the others
/// (every other point strictly inside their hull: the refinement's far corners). They make the
/// hull theirs: without them the hull facets over a flat face of jittered seeds join points
/// across the whole face, and every slab's hull there would be in conflict.
SlabDelaunay slab_delaunay(const std::vector<Vec3>& points, std::size_t slabs, std::size_t shared = 0);

/// The slab count for n points: one per thread, at least 8192 points each, 16 at most; 1 where
/// TetGen runs cannot overlap (tetgen_runs_concurrently). The tets do not depend on it, only
/// their order.
std::size_t delaunay_slabs(std::size_t n);

}  // namespace hexflow::kernels::detail
