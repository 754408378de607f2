/// detail: the two Hausdorff measures of Algorithm 1, kept across refinement rounds.
#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hexflow/engine/aabb_queries.h"
#include "hexflow/engine/geometry.h"

namespace hexflow::kernels::detail {

/// A border triangle by its vertex set (seed ids never change between rounds: seeds are only
/// appended), so a triangle found again in the next round is recognised.
struct TriKey {
  index_t a, b, c;  ///< sorted
  static TriKey of(const Tri& t);
  bool operator==(const TriKey&) const = default;
};
struct TriKeyHash {
  std::size_t operator()(const TriKey& k) const;
};

/// dT samples -> border. A round changes the border only near the seeds it added, so a sample
/// whose nearest border triangle survives keeps its distance as an upper bound (the triangle
/// is still there, so the new distance is at most the old one). Samples at or below epsilon
/// with a surviving triangle are not measured again; every other sample is measured exactly,
/// so the samples above epsilon, the ones the refinement inserts, always carry exact values.
class SampleToBorder {
 public:
  explicit SampleToBorder(const std::vector<Vec3>& samples) : samples_(samples) {}
  /// Brings every sample up to date with the border `tris`, `tree` being their BVH.
  void update(const std::vector<Tri>& tris, const TriangleBvh& tree, double epsilon);
  const std::vector<double>& bound() const { return bound_; }  ///< exact above epsilon
  double max() const;
  /// The exact max distance to the border `tris` of the last update (`tree` its BVH): the samples
  /// measured then are exact, and only a kept bound above their max can hide a larger value,
  /// so only those are measured again (a handful, against all samples for a fresh pass).
  double exact_max(const std::vector<Tri>& tris, const TriangleBvh& tree);

 private:
  const std::vector<Vec3>& samples_;
  std::vector<double> bound_;
  std::vector<TriKey> nearest_;
  std::vector<std::uint8_t> measured_;  ///< by the last update
  bool first_ = true;
};

/// Border -> dT, per border triangle: the samples of a triangle are measured against dT once,
/// when the triangle first appears (dT never changes), and forgotten when it disappears.
class BorderToSurface {
 public:
  struct Far {
    double dist;
    Vec3 foot;  ///< nearest point of dT
  };
  /// Measures the triangles of `tris` not seen before; drops the ones gone.
  void update(const std::vector<Vec3>& seeds, const std::vector<Tri>& tris, const TriangleBvh& surface, double epsilon);
  double max() const { return max_; }  ///< over the triangles' samples (corners excluded)
  /// Samples farther than epsilon, triangle by triangle in the order of the last `tris`.
  const std::vector<Far>& far() const { return far_; }

 private:
  struct Entry {
    double max = 0;
    std::vector<Far> far;
  };
  std::unordered_map<TriKey, Entry, TriKeyHash> entries_;
  std::vector<Far> far_;
  double max_ = 0;
};

}  // namespace hexflow::kernels::detail
