/// detail: distance to a closed surface and inside/outside, by closest point + pseudonormals.
#pragma once
#include <vector>

#include "hexflow/engine/aabb_queries.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::kernels::detail {

/// The sign of (p - q) . n, with q the closest surface point and n the angle-weighted
/// pseudonormal of the feature q lies on (face, edge or vertex), tells inside from outside for
/// any p of a closed, manifold, outward-oriented surface (Baerentzen & Aanaes 2005). Unlike ray
/// casting it has no special cases at edges and vertices.
class SolidClassifier {
 public:
  /// Precondition: `surface` is closed, manifold and outward oriented (checked by the caller).
  explicit SolidClassifier(const TriSurface& surface);

  struct Query {
    double distance;  ///< to the surface
    Vec3 point;       ///< closest surface point
    bool inside;      ///< strictly inside (points on the surface count as outside)
  };
  Query query(const Vec3& p) const;
  bool inside(const Vec3& p) const;  ///< query(p).inside, cheaper outside the bounding box
  double distance(const Vec3& p) const { return std::sqrt(tree_.closest_point(p).sq_dist); }
  const TriangleBvh& tree() const { return tree_; }
  const BoundingBox& bounds() const { return tree_.bounds(); }

 private:
  const TriSurface* surface_;
  TriangleBvh tree_;
  std::vector<Vec3> face_normal_;    ///< unit, per triangle
  std::vector<Vec3> edge_normal_;    ///< 3 per triangle (edge k = corners k, k+1): sum of both faces
  std::vector<Vec3> vertex_normal_;  ///< angle-weighted, per vertex
};

}  // namespace hexflow::kernels::detail
