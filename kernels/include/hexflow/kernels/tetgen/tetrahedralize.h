/// Tetrahedralization of a closed surface with TetGen (the paper's "tet input" stage).
#pragma once
#include <cstddef>
#include <string>

#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow::kernels {

struct TetrahedralizeParams {
  /// Target tet edge length; <= 0 means the surface's average edge length, capped by
  /// `max_default_edge` where that is > 0.
  double target_edge = 0;
  /// An upper bound on the default target edge (the hex size a pipeline will ask for: tets much
  /// larger than it cannot carry the parameterization); ignored when target_edge > 0.
  double max_default_edge = 0;
  /// TetGen's radius-edge ratio bound (the -q switch); <= 0 disables quality refinement.
  double radius_edge_ratio = 1.414;
  /// Allow Steiner points on the surface (needed when target_edge is much finer than the
  /// surface); the points stay on the input triangles, so the enclosed volume is unchanged.
  bool split_boundary = true;
  /// Refuse (ResourceError) before TetGen runs when the volume bound asks for more tets than
  /// this (0: no budget; 400 million, what 32-bit ids allow, is refused always).
  double max_tets = 0;
};

struct TetrahedralizeResult {
  TetMesh mesh;                      ///< positively oriented tets
  double target_edge = 0;            ///< the edge of the volume bound of the run kept
  std::size_t input_vertices = 0;
  std::size_t steiner_points = 0;    ///< vertices added (by TetGen, and by the split surface)
  /// The bound on steiner_points passed to TetGen (its -S switch; 0: none, without quality
  /// refinement). Reaching it means the quality refinement was cut short (see tetrahedralize.cpp).
  std::size_t steiner_cap = 0;
  std::string switches;              ///< the TetGen switch string of the run kept
  /// The quality refinement was asked for but dropped: its meshes (at the volume bound and at 0.9
  /// and 0.8 of it) all had a boundary that no later stage takes, zero-area or touching
  /// triangles where TetGen split long input edges (see tetrahedralize.cpp). The mesh kept has
  /// no radius-edge bound.
  bool quality_dropped = false;
  /// TetGen ran on the surface split down to the target edge (split_long_edges: the input was
  /// coarser than it), not on the input's triangles.
  bool split_surface = false;
  /// Why TetGen was rerun (the first refused boundary's problem); empty if its first run was kept.
  std::string retry_reason;
};

/// Tetrahedralizes the solid bounded by `surface`. Throws GeometryError if the surface is not a
/// closed, manifold, consistently oriented, positive-volume boundary (SurfaceCheck), or if
/// TetGen rejects it (self-intersections, features too small) or even its unrefined mesh has an
/// invalid boundary; ResourceError above params.max_tets; InternalError if TetGen fails.
TetrahedralizeResult tetrahedralize_surface(const TriSurface& surface, const TetrahedralizeParams& params);

}  // namespace hexflow::kernels
