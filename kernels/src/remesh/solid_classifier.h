/// detail: distance to a closed surface and inside/outside, by closest point + pseudonormals.
#pragma once
#include <array>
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
  /// query(p).inside; no closest-point query outside the bounding box or in a far cell.
  bool inside(const Vec3& p) const;
  /// True when p is at least `min_distance` (and more than 0) from the surface by its far cell alone, with
  /// its side in `is_inside`; false when only query(p) can tell.
  bool far_side(const Vec3& p, double min_distance, bool& is_inside) const;
  double distance(const Vec3& p) const { return std::sqrt(tree_.closest_point(p).sq_dist); }
  const TriangleBvh& tree() const { return tree_; }
  const BoundingBox& bounds() const { return tree_.bounds(); }

 private:
  const TriSurface* surface_;
  TriangleBvh tree_;
  std::vector<Vec3> face_normal_;    ///< unit, per triangle
  std::vector<Vec3> edge_normal_;    ///< 3 per triangle (edge k = corners k, k+1): sum of both faces
  std::vector<Vec3> vertex_normal_;  ///< angle-weighted, per vertex

  // A grid over the bounding box. A cell whose centre is farther from the surface than the
  // cell's half diagonal lies on one side, every point of it at least `clearance` away: the
  // Delaunay circumcentres of the restricted Delaunay and the interior points of T' mostly
  // fall in such cells, where the far closest-point queries cost the most.
  struct Cell {
    double clearance = 0;  ///< > 0: every point of the cell is at least this far from the surface
    bool inside = false;
  };
  void build_cells(std::size_t num_tris);
  const Cell* cell_of(const Vec3& p) const;  ///< nullptr outside the bounding box
  Vec3 cell_origin_ = Vec3::Zero();
  double cell_size_ = 0;
  std::array<std::size_t, 3> cell_dims_{0, 0, 0};
  std::vector<Cell> cells_;
};

}  // namespace hexflow::kernels::detail
