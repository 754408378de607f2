#include "hexflow/graph/default_size.h"

#include <cmath>

namespace hexflow::graph {

double estimate_surface_tets(double volume, double area, double h) {
  // Tets of a regular edge h fill the volume with V / (h^3 / (6 sqrt 2)) of them.
  return kTetsPerRegularTet * 6 * std::sqrt(2.0) * volume / (h * h * h) + kBoundaryTetsPerArea * area / (h * h);
}

SurfaceDefaultSize coarse_surface_default_size(const TriSurface& surface, double max_tets) {
  SurfaceDefaultSize d;
  if (surface.tris.empty()) return d;
  d.average_edge = average_edge_length(surface);
  const double volume = enclosed_volume(surface);
  const double area = surface_area(surface);
  if (!(volume > 0 && area > 0) || !std::isfinite(volume / area)) return d;
  d.thickness = volume / area;
  // The average edge stands up to twice the thickness: scans have 0.11-0.5 x (the shared
  // models), the catalog's small primitives up to 1.4 x, CAD exports 4-10 x (the shared
  // cylinder, a 12-triangle box 7 x). The default the average gives (the mean edge of TetGen's
  // tets, ~0.55 x the average) is ~1.1 x the thickness there, the switch halves it.
  if (!(d.average_edge > kCoarseEdgePerThickness * d.thickness)) return d;
  d.size = 0.5 * d.thickness;
  if (max_tets > 0 && estimate_surface_tets(volume, area, d.size) > max_tets) {
    // The estimate falls with h: bisect (in log scale) for the size that meets the budget.
    double lo = d.size, hi = d.average_edge;
    if (estimate_surface_tets(volume, area, hi) > max_tets) {
      d.size = hi;  // not even the surface's own edges: the default below stands
    } else {
      for (int it = 0; it < 60; ++it) {
        const double mid = std::sqrt(lo * hi);
        (estimate_surface_tets(volume, area, mid) > max_tets ? lo : hi) = mid;
      }
      d.size = hi;
    }
    d.tet_budget_bound = true;
  }
  // Never coarser than the surface's own default; and where the budget leaves not even a
  // quarter hex through the part (a needle 1.5e6 long and 1 thick: 12 x its thickness), no size
  // resolves it: the surface's own default stands, and the run says what fails.
  if (d.size >= d.average_edge || d.size > kMaxSizePerThickness * d.thickness)
    d = SurfaceDefaultSize{0, d.average_edge, d.thickness, false};
  return d;
}

}  // namespace hexflow::graph
