/// T': TetGen's constrained Delaunay tetrahedralization of P with the remeshed border as the
/// constraint (paper 3.1; algorithms.md 7). No quality refinement: the points stay the PGP's.
#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels {

struct TPrimeParams {
  double h = 0;  ///< point spacing; <= 0: the average edge length of the border
  /// Interior points closer than this (x h) to the border are removed: they would make flat
  /// tets against it.
  double min_boundary_distance = 0.25;
};

struct TPrimeResult {
  /// Positively oriented tets (flat slivers of co-spherical grid points are kept: the
  /// recombination merges them). Vertices: the kept input points in input order, then TetGen's
  /// Steiner points.
  TetMesh mesh;
  std::vector<index_t> source_point;  ///< per mesh vertex: its index in `points`, kInvalid for Steiner points
  std::size_t border_vertices = 0;    ///< points used by the border triangles
  std::size_t interior_points = 0;    ///< other points kept (inside, far enough from the border)
  std::size_t removed_interior = 0;   ///< inside but closer than min_boundary_distance to the border
  std::size_t removed_outside = 0;    ///< not inside the border (dropped)
  std::size_t steiner_points = 0;     ///< points TetGen added to recover the border
  std::size_t unused_points = 0;      ///< kept points in no tet (TetGen skips exact duplicates)
  std::size_t flat_tets = 0;          ///< exactly flat tets (orient3d == 0)
  std::string switches;               ///< the TetGen switches used
  double tetgen_seconds = 0;          ///< wall time of the TetGen run alone (profile, not result)
};

/// Tetrahedralizes the solid bounded by `border` (triangles over `points`; closed, manifold,
/// outward, free of self-intersections, as remesh_boundary returns it) keeping every other point
/// of `points` that lies inside, at least min_boundary_distance x h from the border, as a
/// vertex. TetGen is asked for nothing that moves or adds points ("pYMO0JQ": PLC, keep the
/// border, no facet/vertex merging, no optimization, no jettison, quiet). Throws GeometryError for
/// a bad border or when TetGen rejects it.
TPrimeResult constrained_delaunay(std::span<const Vec3> points, std::span<const Tri> border,
                                  const TPrimeParams& params = {});

}  // namespace hexflow::kernels
