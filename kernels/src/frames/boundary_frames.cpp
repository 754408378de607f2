#include "boundary_frames.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::kernels::detail {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;

struct Star {
  std::vector<std::size_t> ptr;  // vertex -> its border facets' area vectors
  std::vector<Vec3> area;
};

Star border_star(const TetMesh& mesh, const TetAdjacency& adj) {
  Star s;
  s.ptr.assign(mesh.points.size() + 1, 0);
  std::vector<FacetId> border;
  for (FacetId f = 0; f < adj.opposite.size(); ++f)
    if (adj.opposite[f] == kBorder) border.push_back(f);
  auto corners = [&](FacetId f) {
    const Tet& t = mesh.tets[tet_of(f)];
    const auto& lv = kTetFacetVerts[local_of(f)];
    return std::array<VertId, 3>{t[lv[0]], t[lv[1]], t[lv[2]]};
  };
  for (FacetId f : border)
    for (VertId v : corners(f)) ++s.ptr[v + 1];
  for (std::size_t v = 0; v < mesh.points.size(); ++v) s.ptr[v + 1] += s.ptr[v];
  s.area.resize(s.ptr.back());
  std::vector<std::size_t> cursor(s.ptr.begin(), s.ptr.end() - 1);
  for (FacetId f : border) {
    const auto c = corners(f);
    const Vec3 a = triangle_area_vector(mesh.points[c[0]], mesh.points[c[1]], mesh.points[c[2]]);
    for (VertId v : c) s.area[cursor[v]++] = a;
  }
  return s;
}

// The frame of a feature vertex: each normal votes for the axis of the representative frame
// it is closest to; the two heaviest axes (sign-aligned mean normals) fix the frame by
// Gram-Schmidt, so the dominant face is matched exactly and an orthogonal second one too.
bool feature_frame(std::span<const Vec3> areas, double feature_cos, Mat3& out) {
  SH9 zonal_sum = SH9::Zero();
  SH9 ez = SH9::Zero();
  ez[4] = std::sqrt(7.0 / 12);
  for (const Vec3& a : areas) zonal_sum += a.norm() * sh4_rotate(rotation_to_z(a.normalized()), ez);
  const Mat3 q0 = sh4_project(zonal_sum);
  Vec3 axis_sum[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (const Vec3& a : areas) {
    const Vec3 n = a.normalized();
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(q0.col(k).dot(n)) > std::abs(q0.col(best).dot(n))) best = k;
    if (std::abs(q0.col(best).dot(n)) > feature_cos) axis_sum[best] += (q0.col(best).dot(n) < 0 ? -1.0 : 1.0) * a;
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int x, int y) { return axis_sum[x].norm() > axis_sum[y].norm(); });
  if (axis_sum[order[1]].norm() == 0) return false;  // one axis only: a smooth point
  const Vec3 e1 = axis_sum[order[0]].normalized();
  const Vec3 e2 = (axis_sum[order[1]] - axis_sum[order[1]].dot(e1) * e1).normalized();
  out.col(0) = e1;
  out.col(1) = e2;
  out.col(2) = e1.cross(e2);
  return true;
}
}  // namespace

BoundaryFrames classify_boundary(const TetMesh& mesh, const TetAdjacency& adjacency, double feature_cos) {
  const std::size_t nv = mesh.points.size();
  BoundaryFrames b;
  b.kind.assign(nv, FrameVertexKind::Interior);
  b.normal.assign(nv, Vec3::Zero());
  b.locked.assign(nv, Mat3::Identity());
  const Star star = border_star(mesh, adjacency);

  std::vector<std::uint8_t> used(nv, 0);
  for (const Tet& t : mesh.tets)
    for (VertId v : t) used[v] = 1;

  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap / 16), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      if (!used[v]) {
        b.kind[v] = FrameVertexKind::Locked;  // isolated: nothing to align, keep it out of the solve
        continue;
      }
      const std::span<const Vec3> areas(star.area.data() + star.ptr[v], star.ptr[v + 1] - star.ptr[v]);
      if (areas.empty()) continue;
      Vec3 sum = Vec3::Zero();
      for (const Vec3& a : areas) sum += a;
      Mat3 frame;
      if (feature_frame(areas, feature_cos, frame)) {
        b.kind[v] = FrameVertexKind::Locked;
        b.locked[v] = frame;
      } else {
        b.kind[v] = FrameVertexKind::Normal;
        b.normal[v] = sum.norm() > 0 ? Vec3(sum.normalized()) : Vec3(areas[0].normalized());
      }
    }
  });
  return b;
}

}  // namespace hexflow::kernels::detail
