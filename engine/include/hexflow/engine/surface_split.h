/// Longest-edge bisection of a closed surface down to a target edge length.
#pragma once
#include <cstddef>
#include <optional>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow {

/// Splits the surface's longest edge above `max_edge` at its midpoint, then flips edges around
/// the new vertex to the Delaunay triangulation of its plane wherever two triangles lie in one
/// plane (within an input triangle, across coplanar ones; never across a crease), until no edge
/// is above max_edge: the split edges end at 0.5-1 x max_edge (flips and edges never split can
/// be shorter). The solid stays the same up to the midpoints' rounding (new vertices lie on the
/// old edges, flips stay within a plane). A CAD
/// export's long thin triangles (a 24-gon cylinder's 3 x 0.26 strips: 5 degrees) come out with
/// angles of 19 degrees and more, so that TetGen can keep the surface as it is (its own splits of
/// long edges, at rounded midpoints, left touching boundary triangles: kernels/tetgen).
/// Without an edge above max_edge the input comes back as it is. Serial and in a fixed order: the
/// same surface at any thread count. Returns nothing where more
/// than `max_triangles` triangles would be needed, or the input is not a closed manifold (an
/// edge without exactly two triangles).
std::optional<TriSurface> split_long_edges(const TriSurface& surface, double max_edge, std::size_t max_triangles);

}  // namespace hexflow
