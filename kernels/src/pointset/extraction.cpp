#include "hexflow/kernels/pointset/extraction.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/parallel_scan.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <limits>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/pointset/spatial_hash.h"

namespace hexflow::kernels {

namespace {

using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr double kMinParamVolume = 1e-12;  // 6 x parametric volume below which a tet is flat

// The images of a tet's corners under the map of one of its vertices.
struct TetMap {
  std::array<Vec3, 4> corner;
  double det = 0;  // 6 x signed parametric volume
};

class Extractor {
 public:
  Extractor(const TetMesh& mesh, const TetAdjacency& adj, const MeshEdges& edges,
            const Parameterization& p, const ExtractionParams& params)
      : mesh_(mesh), adj_(adj), edges_(edges), p_(p), params_(params) {}

  // Candidates of tet t: calls emit(position, flags) in lattice order; returns a status.
  enum class Status { Ok, Degenerate, Oversized };
  template <class Emit>
  Status run(std::size_t t, Emit&& emit) const {
    const TetMap map = choose_map(t);
    if (!(map.det > kMinParamVolume)) return Status::Degenerate;
    const auto& u = map.corner;
    Eigen::Matrix3d jac;
    jac << u[1] - u[0], u[2] - u[0], u[3] - u[0];
    const Eigen::Matrix3d inv = jac.inverse();
    // Heights of the corners over their opposite faces: lambda_m * height_m is a distance.
    std::array<double, 4> height;
    for (int m = 0; m < 4; ++m) {
      const auto& f = kTetFacetVerts[static_cast<std::size_t>(m)];
      const double area2 = (u[f[1]] - u[f[0]]).cross(u[f[2]] - u[f[0]]).norm();
      height[static_cast<std::size_t>(m)] = map.det / area2;
    }
    const double tol = params_.face_tolerance;
    Vec3 lo = u[0], hi = u[0];
    for (const Vec3& c : u) {
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    std::array<std::int64_t, 3> a, b;
    double cells = 1;
    for (int d = 0; d < 3; ++d) {
      a[d] = static_cast<std::int64_t>(std::ceil(lo[d] - tol));
      b[d] = static_cast<std::int64_t>(std::floor(hi[d] + tol));
      cells *= static_cast<double>(std::max<std::int64_t>(0, b[d] - a[d] + 1));
    }
    if (cells > static_cast<double>(params_.max_points_per_tet)) return Status::Oversized;
    const Tet& tet = mesh_.tets[t];
    std::uint8_t border = 0;
    for (unsigned lf = 0; lf < 4; ++lf)
      if (adj_.opposite[facet_of(static_cast<TetId>(t), lf)] == kBorder) border |= static_cast<std::uint8_t>(1u << lf);
    const std::uint8_t regular = p_.singular_facets[t] == 0 ? kPointRegular : 0;
    for (std::int64_t x = a[0]; x <= b[0]; ++x)
      for (std::int64_t y = a[1]; y <= b[1]; ++y)
        for (std::int64_t z = a[2]; z <= b[2]; ++z) {
          const Vec3 q(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
          const Vec3 mu = inv * (q - u[0]);
          std::array<double, 4> lambda = {1 - mu.sum(), mu[0], mu[1], mu[2]};
          bool inside = true;
          for (std::size_t m = 0; m < 4 && inside; ++m) inside = lambda[m] * height[m] >= -tol;
          if (!inside) continue;
          // Near a boundary facet: snap onto it (the boundary is an iso-surface of u).
          std::uint8_t flags = regular;
          for (std::size_t m = 0; m < 4; ++m)
            if ((border >> m & 1) && lambda[m] * height[m] <= tol) {
              lambda[m] = 0;
              flags |= kPointOnBoundary;
            }
          const double sum = lambda[0] + lambda[1] + lambda[2] + lambda[3];
          Vec3 pos = Vec3::Zero();
          for (std::size_t m = 0; m < 4; ++m) pos += (lambda[m] / sum) * mesh_.points[tet[m]];
          emit(pos, flags);
        }
    return Status::Ok;
  }

  bool singular(std::size_t t) const { return p_.singular_facets[t] != 0; }

 private:
  // Regular tets: every vertex's map gives the same lattice, take vertex 0. Singular tets:
  // the map of largest signed parametric volume (a negative one is folded).
  TetMap choose_map(std::size_t t) const {
    TetMap best = map_of(t, 0);
    if (!singular(t)) return best;
    for (int o = 1; o < 4; ++o) {
      TetMap m = map_of(t, o);
      if (m.det > best.det) best = m;
    }
    return best;
  }

  TetMap map_of(std::size_t t, int o) const {
    const Tet& c = mesh_.tets[t];
    const VertId vo = c[static_cast<std::size_t>(o)];
    TetMap m;
    for (int k = 0; k < 4; ++k) {
      const VertId v = c[static_cast<std::size_t>(k)];
      if (k == o) {
        m.corner[static_cast<std::size_t>(k)] = p_.u[vo];
        continue;
      }
      const EdgeId e = edges_.tet_edge[6 * t + std::size_t{kTetLocalEdge[o][k]}];
      const CubeRotation r = rotation_from(edges_, p_.transport.rotation, e, vo);
      const IVec3& te = p_.translation[e];
      Vec3 tov(te[0], te[1], te[2]);
      if (edges_.edges[e][0] != vo) tov = -r.apply(tov);  // t_ov = -R_ov t_vo
      m.corner[static_cast<std::size_t>(k)] = r.apply(p_.u[v]) + tov;
    }
    const auto& u = m.corner;
    m.det = (u[1] - u[0]).dot((u[2] - u[0]).cross(u[3] - u[0]));
    return m;
  }

  const TetMesh& mesh_;
  const TetAdjacency& adj_;
  const MeshEdges& edges_;
  const Parameterization& p_;
  const ExtractionParams& params_;
};

}  // namespace

PointSet extract_points(const TetMesh& mesh, const TetAdjacency& adjacency, const MeshEdges& edges,
                        const Parameterization& param, double mean_edge_length, const ExtractionParams& params) {
  const std::size_t nt = mesh.tets.size();
  HEXFLOW_ASSERT(param.singular_facets.size() == nt && param.u.size() == mesh.points.size());
  HEXFLOW_ASSERT(edges.tet_edge.size() == 6 * nt);
  const Extractor ex(mesh, adjacency, edges, param, params);
  PointSet out;

  // Pass 1: candidates per tet; pass 2 writes them at their prefix offsets.
  std::vector<std::uint32_t> count(nt);
  std::vector<std::uint8_t> status(nt);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap / 8), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      std::uint32_t k = 0;
      status[t] = static_cast<std::uint8_t>(ex.run(t, [&](const Vec3&, std::uint8_t) { ++k; }));
      count[t] = k;
    }
  });
  std::vector<std::size_t> offset(nt + 1);
  const std::size_t total = oneapi::tbb::parallel_scan(
      Range(0, nt, kGrainCheap), std::size_t{0},
      [&](const Range& r, std::size_t sum, bool final_pass) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
          if (final_pass) offset[t] = sum;
          sum += count[t];
        }
        return sum;
      },
      [](std::size_t a, std::size_t b) { return a + b; });
  offset[nt] = total;
  checked_index(total, "lattice point candidates");
  std::vector<Vec3> pos(total);
  std::vector<std::uint8_t> flags(total);
  oneapi::tbb::parallel_for(Range(0, nt, kGrainCheap / 8), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) {
      std::size_t k = offset[t];
      ex.run(t, [&](const Vec3& x, std::uint8_t f) {
        pos[k] = x;
        flags[k++] = f;
      });
    }
  });
  out.candidates = total;
  for (std::size_t t = 0; t < nt; ++t) {
    out.singular_tets += ex.singular(t) ? 1 : 0;
    out.degenerate_tets += status[t] == static_cast<std::uint8_t>(Extractor::Status::Degenerate) ? 1 : 0;
    out.oversized_tets += status[t] == static_cast<std::uint8_t>(Extractor::Status::Oversized) ? 1 : 0;
  }

  // One tolerance, relative to the shortest local edge length (the mean edge of the smallest tet
  // that produced a candidate): copies of a lattice point differ by rounding only and always
  // merge, while no two distinct points of even the finest region are ever merged.
  const double shortest = oneapi::tbb::parallel_reduce(
      Range(0, nt, kGrainCheap), std::numeric_limits<double>::infinity(),
      [&](const Range& r, double m) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) {
          if (count[t] == 0) continue;
          const Tet& c = mesh.tets[t];
          double len = 0;
          for (const auto& [a, b] : kTetEdges) len += (mesh.points[c[a]] - mesh.points[c[b]]).norm();
          m = std::min(m, len / 6);
        }
        return m;
      },
      [](double a, double b) { return std::min(a, b); });  // min is exact: any order gives the same
  const double tol = params.merge_tolerance * (shortest > 0 && std::isfinite(shortest) ? shortest : mean_edge_length);
  out.merge_tolerance = tol;
  const Deduplication dedup = deduplicate_points(pos, tol);
  // Flags of a kept point: the union over its cluster (order-independent atomic OR).
  std::vector<std::uint8_t> merged(total, 0);
  oneapi::tbb::parallel_for(Range(0, total, kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      std::atomic_ref<std::uint8_t>(merged[dedup.representative[i]]).fetch_or(flags[i], std::memory_order_relaxed);
  });
  const std::size_t nk = dedup.kept.size();
  out.points.resize(nk);
  out.flags.resize(nk);
  out.source_tet.resize(nk);
  oneapi::tbb::parallel_for(Range(0, nk, kGrainCheap), [&](const Range& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const std::uint32_t c = dedup.kept[k];
      out.points[k] = pos[c];
      out.flags[k] = merged[c];
      // The candidate's tet: the last tet whose offset is <= c.
      out.source_tet[k] = static_cast<TetId>(std::upper_bound(offset.begin(), offset.end(), std::size_t{c}) -
                                             offset.begin() - 1);
    }
  });
  for (std::size_t k = 0; k < nk; ++k) {
    out.boundary_points += (out.flags[k] & kPointOnBoundary) ? 1 : 0;
    out.singular_only_points += (out.flags[k] & kPointRegular) ? 0 : 1;
  }
  return out;
}

}  // namespace hexflow::kernels
