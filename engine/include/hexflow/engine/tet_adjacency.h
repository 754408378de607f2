/// Tet-facet adjacency: for each facet 4t+lf, the facet glued to it (or kBorder / kNonManifold).
#pragma once
#include <vector>

#include "hexflow/engine/index.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {

/// opposite[4t+lf] = 4t'+lf' of the neighbouring tet across facet lf of t, kBorder on the
/// boundary, kNonManifold where three or more tets share the triangle or where two share it
/// from the same side (a fold-over or a duplicated tet; tets must be consistently oriented).
/// 16 B per tet.
struct TetAdjacency {
  std::vector<FacetId> opposite;  ///< #T x 4
  std::size_t num_border_facets = 0;
  std::size_t num_nonmanifold_facets = 0;  ///< facets marked kNonManifold

  FacetId operator[](FacetId f) const { return opposite[f]; }
  bool is_border(FacetId f) const { return opposite[f] == kBorder; }
};

/// Builds the adjacency by bucketing the facets by their smallest vertex (a counting sort with
/// atomic cursors), sorting each bucket by (middle, largest vertex, facet id) and pairing equal
/// neighbours: deterministic (the keys are unique), no locks.
/// Precondition: tets have 4 distinct vertices < num_vertices().
TetAdjacency build_tet_adjacency(const TetMesh& mesh);

}  // namespace hexflow
