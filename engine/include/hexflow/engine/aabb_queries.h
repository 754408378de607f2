/// TriangleBvh: closest-point queries on a triangle set (distances, projections, inside tests).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Which part of a triangle (a,b,c) a closest point lies on: its interior, a corner, or an edge.
enum class TriFeature : std::uint8_t { Face, Vertex0, Vertex1, Vertex2, Edge01, Edge12, Edge20 };

/// Closest point of p on triangle (a,b,c) and the feature it lies on (Voronoi regions of the
/// triangle; degenerate triangles fall back to their nearest corner or edge).
struct TrianglePoint {
  Vec3 point;
  TriFeature feature;
};
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct ClosestPoint {
  double sq_dist = std::numeric_limits<double>::infinity();
  Vec3 point = Vec3::Zero();
  index_t tri = kInvalid;  ///< kInvalid if the tree is empty (or nothing within the bound)
  TriFeature feature = TriFeature::Face;
};

/// Median-split bounding-volume tree over triangles (up to kLeafSize per leaf). Deterministic:
/// a query's answer depends only on the triangles, never on the thread that asks. Queries are
/// const and may run concurrently.
class TriangleBvh {
 public:
  static constexpr std::size_t kLeafSize = 4;

  TriangleBvh() = default;
  TriangleBvh(std::span<const Vec3> points, std::span<const Tri> tris);

  /// Nearest point of the triangles to p; ties go to the triangle met first in the fixed
  /// traversal order. Only triangles closer than sqrt(max_sq_dist) are considered.
  ClosestPoint closest_point(const Vec3& p,
                             double max_sq_dist = std::numeric_limits<double>::infinity()) const;
  std::size_t size() const { return corners_.size(); }
  bool empty() const { return corners_.empty(); }
  const BoundingBox& bounds() const;

 private:
  struct Node {
    BoundingBox box;
    std::uint32_t first = 0;  ///< leaf: first slot in order_; inner: left child (right = +1)
    std::uint32_t count = 0;  ///< triangles in a leaf, 0 for inner nodes
  };
  std::vector<Node> nodes_;
  std::vector<std::array<Vec3, 3>> corners_;  ///< triangle corners, in leaf order
  std::vector<index_t> order_;                ///< leaf slot -> triangle id
};

/// Squared distance from p to a box (0 inside).
double squared_distance(const BoundingBox& box, const Vec3& p);

}  // namespace hexflow
