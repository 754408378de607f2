#include "solid_classifier.h"

#include <oneapi/tbb/parallel_for.h>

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
  build_cells(surface.tris.size());
}

void SolidClassifier::build_cells(std::size_t num_tris) {
  const BoundingBox& b = tree_.bounds();
  if (b.empty() || !(b.diagonal() > 0)) return;
  // About one cell per two triangles (4 k to 256 k cells): the grid costs a small fraction of
  // the tree, and its cells stay near the surface's own scale.
  const double target = std::clamp(0.5 * static_cast<double>(num_tris), 4096.0, 262144.0);
  const Vec3 ext = b.extent().cwiseMax(1e-9 * b.diagonal());
  cell_size_ = std::cbrt(ext.prod() / target);
  // A flat box would get a cell far thinner than its other sides: no cell count may exceed the
  // target's cube root by much along one axis.
  cell_size_ = std::max(cell_size_, ext.maxCoeff() / (4 * std::cbrt(target)));
  std::size_t total = 1;
  for (int d = 0; d < 3; ++d) {
    cell_dims_[d] = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(ext[d] / cell_size_)));
    total *= cell_dims_[d];
  }
  cell_origin_ = b.min;
  cells_.assign(total, Cell{});
  const double half_diagonal = 0.5 * std::sqrt(3.0) * cell_size_;
  // Rounding of the centre, of a point's cell index and of the distance: a few ulps of the
  // coordinates, which far from the origin exceed any fraction of a small part's diagonal.
  const double margin = 1e-9 * (b.diagonal() + b.min.cwiseAbs().cwiseMax(b.max.cwiseAbs()).maxCoeff());
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, total, 64),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t c = r.begin(); c != r.end(); ++c) {
                                const std::size_t i = c % cell_dims_[0], j = c / cell_dims_[0] % cell_dims_[1],
                                                  k = c / (cell_dims_[0] * cell_dims_[1]);
                                const Vec3 centre = cell_origin_ + cell_size_ * Vec3(double(i) + 0.5, double(j) + 0.5,
                                                                                     double(k) + 0.5);
                                const Query q = query(centre);
                                const double clearance = q.distance - half_diagonal - margin;
                                if (clearance > 0) cells_[c] = {clearance, q.inside};
                              }
                            });
}

const SolidClassifier::Cell* SolidClassifier::cell_of(const Vec3& p) const {
  if (cells_.empty()) return nullptr;
  const BoundingBox& b = tree_.bounds();
  if (!b.contains(p)) return nullptr;
  std::size_t idx[3];
  for (int d = 0; d < 3; ++d)
    idx[d] = std::min(cell_dims_[d] - 1, static_cast<std::size_t>(std::max(0.0, (p[d] - cell_origin_[d]) / cell_size_)));
  return &cells_[idx[0] + cell_dims_[0] * (idx[1] + cell_dims_[1] * idx[2])];
}

bool SolidClassifier::far_side(const Vec3& p, double min_distance, bool& is_inside) const {
  const Cell* c = cell_of(p);
  if (!c || !(c->clearance > 0) || !(c->clearance >= min_distance)) return false;
  is_inside = c->inside;
  return true;
}

bool SolidClassifier::inside(const Vec3& p) const {
  const BoundingBox& b = tree_.bounds();
  if ((p.array() < b.min.array()).any() || (p.array() > b.max.array()).any() || !p.allFinite()) return false;
  if (const Cell* c = cell_of(p); c && c->clearance > 0) return c->inside;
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
