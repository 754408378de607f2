/// Exact surfaces of orthogonal polyhedra (unions of axis-aligned boxes on a grid): box, L-block,
/// box with a square through hole. Faces are planar, so volume and area are exact.
#pragma once
#include <functional>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::datasets {

/// A solid made of the cells (i,j,k) of the grid of breakpoints xs x ys x zs for which
/// `inside(i,j,k)` holds. Each cell is split into squares of edge at most h on its faces.
/// The boundary must be a 2-manifold (no two cells touching along an edge only).
struct OrthogonalSolid {
  std::vector<double> xs, ys, zs;  ///< strictly increasing breakpoints
  std::function<bool(std::size_t, std::size_t, std::size_t)> inside;
};

/// Outward-oriented closed triangle surface of the solid, two triangles per boundary square.
TriSurface orthogonal_solid_surface(const OrthogonalSolid& solid, double h);

}  // namespace hexflow::datasets
