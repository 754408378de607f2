/// Exact curved primitives as faceted surfaces: polygonal cylinders whose volume and area have
/// closed forms (the polygon's), so tests can compare to 1e-9.
#pragma once
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::datasets {

struct CylinderSpec {
  double radius = 1;
  double height = 2;
  double inner_radius = 0;  ///< > 0 makes a tube (a coaxial hole through the cylinder)
};

/// Closed outward surface of the cylinder (axis z, base at z = 0) with about h-long edges: the
/// circles are regular polygons with a multiple of 4 sides, the caps are rings of triangles.
TriSurface cylinder_surface(const CylinderSpec& spec, double h);

/// Exact volume and area of that faceted cylinder (depends on the polygon's side count).
struct FacetedMeasures {
  double volume;
  double area;
};
FacetedMeasures cylinder_measures(const CylinderSpec& spec, double h);

}  // namespace hexflow::datasets
