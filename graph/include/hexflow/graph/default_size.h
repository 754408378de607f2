/// The default hex size of a surface input whose triangles are long against the solid they bound.
#pragma once
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::graph {

/// Tets TetGen makes per regular tet of its volume bound's edge that fits in the volume, measured
/// (a 2 x 1 x 1 box of 12 triangles at edges 0.083 and 0.17: 4.2 and 4.4; refinement grading
/// near the surface adds to it).
inline constexpr double kTetsPerRegularTet = 4.3;
/// Tets along the boundary per h^2 of its area at edge h: its split's triangles (edges mostly 0.65-1.3 h,
/// ~4.6 per h^2) with a tet or so each; what a thin part's tets are made of.
inline constexpr double kBoundaryTetsPerArea = 5;
/// The tets the default size of a coarse surface may ask for (about 15 s and 1 GB here).
inline constexpr double kCoarseSurfaceDefaultTets = 1e6;
/// A surface is coarse where its average edge exceeds this x its volume / area.
inline constexpr double kCoarseEdgePerThickness = 2;
/// The coarsest default of a coarse surface against its volume / area (a slab of thickness t:
/// t / 2, half a hex through it; a thin plate under the budget meshed so at 2.3 x).
inline constexpr double kMaxSizePerThickness = 4;

struct SurfaceDefaultSize {
  double size = 0;                ///< the hex size to use; 0: the surface's own edges make the default
  double average_edge = 0;        ///< of the surface's edges
  double thickness = 0;           ///< volume / area: r / 3 for a ball, t / 2 for a slab of thickness t
  bool tet_budget_bound = false;  ///< the size was raised to stay within max_tets
};

/// Tets TetGen makes for a solid of this volume and boundary area at target edge h.
double estimate_surface_tets(double volume, double area, double h);

/// A scan-like surface (every shared model: average edge 0.11-0.5 x volume / area; the catalog's
/// primitives up to 1.4 x) is meshed at its own edge length by default. A CAD export has a few
/// long, thin triangles (the shared cylinder: 4 x volume / area, one tet across it at that size,
/// and a mesh the check refuses): above kCoarseEdgePerThickness the default is half the volume /
/// area ratio (a slab of thickness t gets t / 4, four hexes through it; a 12-triangle cube of
/// side a gets a / 12), coarsened where the solid would need more than `max_tets` tets at it
/// (estimate_surface_tets), but never beyond kMaxSizePerThickness x volume / area (there the
/// surface's own default stands). Surfaces bounding no positive volume give 0 (their check
/// refuses them).
SurfaceDefaultSize coarse_surface_default_size(const TriSurface& surface, double max_tets = kCoarseSurfaceDefaultTets);

}  // namespace hexflow::graph
