#include "solid_classifier.h"

#include <algorithm>
#include <cmath>

#include "hexflow/engine/errors.h"

namespace hexflow::kernels::detail {

namespace {
double corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}
}  // namespace

SolidClassifier::SolidClassifier(const TriSurface& surface)
    : surface_(&surface), tree_(surface.points, surface.tris) {
  const std::size_t nt = surface.tris.size();
  face_normal_.resize(nt);
  vertex_normal_.assign(surface.points.size(), Vec3::Zero());
  for (std::size_t t = 0; t < nt; ++t) {
    const Tri& f = surface.tris[t];
    const Vec3 n = triangle_area_vector(surface.points[f[0]], surface.points[f[1]], surface.points[f[2]]);
    const double len = n.norm();
    face_normal_[t] = len > 0 ? Vec3(n / len) : Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      vertex_normal_[f[k]] += corner_angle(surface.points[f[k]], surface.points[f[(k + 1) % 3]],
                                           surface.points[f[(k + 2) % 3]]) * face_normal_[t];
  }
  // Edge pseudonormals: pair each directed edge (a,b) with its reverse (b,a) by sorting keys.
  struct Half {
    index_t lo, hi;
    index_t slot;  ///< 3 t + k
  };
  std::vector<Half> halves(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const index_t a = surface.tris[t][k], b = surface.tris[t][(k + 1) % 3];
      halves[3 * t + k] = {std::min(a, b), std::max(a, b), static_cast<index_t>(3 * t + k)};
    }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.slot < y.slot;
  });
  edge_normal_.assign(3 * nt, Vec3::Zero());
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i;
    Vec3 sum = Vec3::Zero();
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi)
      sum += face_normal_[halves[j++].slot / 3];
    for (std::size_t k = i; k < j; ++k) edge_normal_[halves[k].slot] = sum;
    i = j;
  }
}

bool SolidClassifier::inside(const Vec3& p) const {
  const BoundingBox& b = tree_.bounds();
  if ((p.array() < b.min.array()).any() || (p.array() > b.max.array()).any() || !p.allFinite()) return false;
  return query(p).inside;
}

SolidClassifier::Query SolidClassifier::query(const Vec3& p) const {
  const ClosestPoint c = tree_.closest_point(p);
  HEXFLOW_ASSERT(c.tri != kInvalid);
  const Tri& f = surface_->tris[c.tri];
  Vec3 n;
  switch (c.feature) {
    case TriFeature::Face: n = face_normal_[c.tri]; break;
    case TriFeature::Vertex0: n = vertex_normal_[f[0]]; break;
    case TriFeature::Vertex1: n = vertex_normal_[f[1]]; break;
    case TriFeature::Vertex2: n = vertex_normal_[f[2]]; break;
    case TriFeature::Edge01: n = edge_normal_[3 * c.tri + 0]; break;
    case TriFeature::Edge12: n = edge_normal_[3 * c.tri + 1]; break;
    default: n = edge_normal_[3 * c.tri + 2]; break;
  }
  // Beyond the bounding box the answer is known, and far away the closest triangle is no longer
  // resolved in floating point, so the pseudonormal could be the wrong one.
  const BoundingBox& b = tree_.bounds();
  const bool in_box = (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
  return {std::sqrt(c.sq_dist), c.point, in_box && (p - c.point).dot(n) < 0};
}

}  // namespace hexflow::kernels::detail
