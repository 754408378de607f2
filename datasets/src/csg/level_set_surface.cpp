// CSG part -> OpenVDB narrow-band level set -> volumeToMesh -> a clean, canonical, checked
// triangle surface. The only translation unit of hexflow that includes OpenVDB.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <memory>
#include <numeric>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "csg/parts.h"
#include "csg/surface_cleanup.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/self_intersection.h"

namespace hexflow::datasets {

namespace {

using openvdb::FloatGrid;
using openvdb::FloatTree;
using LeafT = FloatTree::LeafNodeType;
constexpr int kLeafDim = static_cast<int>(LeafT::DIM);  // 8
/// Narrow-band half width in voxels (OpenVDB's default for level sets).
constexpr double kHalfWidth = 3.0;
/// Vertex jitter, in voxels (see jitter()).
constexpr double kJitter = 1e-6;
/// Isovalues tried in turn, in voxels, when a surface fails its checks.
constexpr std::array<double, 7> kIsoTries = {0, 0.02, -0.02, 0.05, -0.05, 0.1, -0.1};
/// Slivers of the adaptive meshes (see remove_slivers): edges below a twentieth of a voxel,
/// angles above 160 degrees.
constexpr double kNeedleEdge = 0.05;
constexpr double kCapAngle = 160;

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

/// Samples the part's distance on every voxel within the narrow band. Voxel (i,j,k) is at
/// world (i,j,k) * voxel. Blocks of 8^3 voxels whose centre is farther from the surface than
/// the band plus the block's half diagonal are skipped (the distance is 1-Lipschitz); the
/// signed flood fill then gives the skipped regions their inside/outside value.
FloatGrid::Ptr sample_level_set(const csg::Sdf& sdf, const BoundingBox& bounds, double voxel) {
  const double band = kHalfWidth * voxel;
  const Vec3 margin = Vec3::Constant(band + 2 * voxel);
  std::array<int, 3> b0{}, nb{};
  for (int d = 0; d < 3; ++d) {
    const int i0 = static_cast<int>(std::floor((bounds.min[d] - margin[d]) / voxel));
    const int i1 = static_cast<int>(std::ceil((bounds.max[d] + margin[d]) / voxel));
    b0[d] = floor_div(i0, kLeafDim);
    nb[d] = floor_div(i1, kLeafDim) - b0[d] + 1;
  }
  const std::size_t num_blocks = std::size_t(nb[0]) * std::size_t(nb[1]) * std::size_t(nb[2]);
  const double skip = band + std::sqrt(3.0) * 0.5 * (kLeafDim - 1) * voxel;
  const float fband = static_cast<float>(band);

  std::vector<std::unique_ptr<LeafT>> leaves(num_blocks);
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, num_blocks, 8), [&](const auto& r) {
    for (std::size_t b = r.begin(); b != r.end(); ++b) {
      const int bx = static_cast<int>(b % std::size_t(nb[0]));
      const int by = static_cast<int>((b / std::size_t(nb[0])) % std::size_t(nb[1]));
      const int bz = static_cast<int>(b / (std::size_t(nb[0]) * std::size_t(nb[1])));
      const openvdb::Coord origin((b0[0] + bx) * kLeafDim, (b0[1] + by) * kLeafDim, (b0[2] + bz) * kLeafDim);
      const Vec3 corner(origin.x() * voxel, origin.y() * voxel, origin.z() * voxel);
      const Vec3 centre = corner + Vec3::Constant(0.5 * (kLeafDim - 1) * voxel);
      if (std::abs(sdf.eval(centre)) >= skip) continue;
      auto leaf = std::make_unique<LeafT>(origin, fband, false);
      bool any_active = false;
      for (int i = 0; i < kLeafDim; ++i)
        for (int j = 0; j < kLeafDim; ++j)
          for (int k = 0; k < kLeafDim; ++k) {
            const double d = sdf.eval(corner + voxel * Vec3(i, j, k));
            const auto offset = static_cast<openvdb::Index>((i << 6) | (j << 3) | k);
            if (std::abs(d) < band) {
              leaf->setValueOn(offset, static_cast<float>(d));
              any_active = true;
            } else {
              leaf->setValueOff(offset, d < 0 ? -fband : fband);
            }
          }
      if (any_active) leaves[b] = std::move(leaf);
    }
  });

  FloatGrid::Ptr grid = FloatGrid::create(fband);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  for (auto& leaf : leaves)
    if (leaf) grid->tree().addLeaf(leaf.release());
  openvdb::tools::signedFloodFill(grid->tree());
  return grid;
}

/// Lexicographic order of positions.
bool position_less(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

/// Merges exactly coincident points, drops triangles with a repeated vertex, orients outward
/// (one global flip if the enclosed volume is negative) and puts vertices and triangles in a
/// canonical order that depends only on the geometry: each triangle starts at its
/// lexicographically smallest vertex (orientation kept), triangles are sorted by their vertex
/// positions, vertices are numbered by first use.
TriSurface canonical_surface(std::vector<Vec3> points, std::vector<Tri> tris, CsgSurface& stats) {
  const std::size_t n = points.size();
  std::vector<index_t> order(n);
  std::iota(order.begin(), order.end(), index_t{0});
  oneapi::tbb::parallel_sort(order.begin(), order.end(), [&](index_t a, index_t b) {
    if (points[a] != points[b]) return position_less(points[a], points[b]);
    return a < b;
  });
  // rank[v]: position rank of v's point (coincident points share a rank).
  std::vector<index_t> rank(n);
  index_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && points[order[i]] != points[order[i - 1]]) ++next;
    rank[order[i]] = next;
  }
  stats.welded_vertices = n - (n ? std::size_t(next) + 1 : 0);
  std::vector<Vec3> by_rank(n ? std::size_t(next) + 1 : 0);
  for (std::size_t v = 0; v < n; ++v) by_rank[rank[v]] = points[v];

  std::vector<Tri> ranked;
  ranked.reserve(tris.size());
  for (const Tri& t : tris) {
    Tri r{rank[t[0]], rank[t[1]], rank[t[2]]};
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2]) {
      ++stats.dropped_triangles;
      continue;
    }
    const int m = r[0] < r[1] ? (r[0] < r[2] ? 0 : 2) : (r[1] < r[2] ? 1 : 2);
    std::rotate(r.begin(), r.begin() + m, r.end());
    ranked.push_back(r);
  }
  oneapi::tbb::parallel_sort(ranked.begin(), ranked.end());

  TriSurface s;
  std::vector<index_t> renumber(by_rank.size(), kInvalid);
  s.tris.reserve(ranked.size());
  for (const Tri& r : ranked) {
    Tri t{};
    for (int c = 0; c < 3; ++c) {
      if (renumber[r[c]] == kInvalid) {
        renumber[r[c]] = static_cast<index_t>(s.points.size());
        s.points.push_back(by_rank[r[c]]);
      }
      t[c] = renumber[r[c]];
    }
    s.tris.push_back(t);
  }
  if (enclosed_volume(s) < 0) flip_orientation(s);
  return s;
}

/// One volumeToMesh run at `isovalue`, quads split along their shorter diagonal.
TriSurface mesh_level_set(const FloatGrid& grid, double isovalue, double adaptivity, CsgSurface& stats) {
  std::vector<openvdb::Vec3s> vpoints;
  std::vector<openvdb::Vec3I> vtris;
  std::vector<openvdb::Vec4I> vquads;
  openvdb::tools::volumeToMesh(grid, vpoints, vtris, vquads, isovalue, adaptivity);
  stats.quads = vquads.size();
  stats.vdb_triangles = vtris.size();
  std::vector<Vec3> points(vpoints.size());
  for (std::size_t i = 0; i < vpoints.size(); ++i) points[i] = Vec3(vpoints[i].x(), vpoints[i].y(), vpoints[i].z());
  std::vector<Tri> tris;
  tris.reserve(vtris.size() + 2 * vquads.size());
  for (const auto& t : vtris) tris.push_back({t[0], t[1], t[2]});
  for (const auto& q : vquads) {
    const index_t a = q[0], b = q[1], c = q[2], d = q[3];
    if ((points[a] - points[c]).squaredNorm() <= (points[b] - points[d]).squaredNorm()) {
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    } else {
      tris.push_back({a, b, d});
      tris.push_back({b, c, d});
    }
  }
  return canonical_surface(std::move(points), std::move(tris), stats);
}

/// splitmix64: a fixed pseudo-random sequence (no state, no std::random engine differences).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Moves every vertex by a deterministic offset of at most `amplitude` per coordinate (a
/// function of its canonical index). Volume-to-mesh puts many vertices exactly on the planes
/// and circles of the CSG faces; TetGen 1.5's symbolic perturbation then asserts on some of
/// these exactly cospherical/coplanar sets (insphere_s, checkfac4split), aborting the process.
void jitter(TriSurface& s, double amplitude) {
  for (std::size_t v = 0; v < s.points.size(); ++v)
    for (int d = 0; d < 3; ++d) {
      const double u = double(mix(3 * v + std::uint64_t(d)) >> 11) * 0x1.0p-53;  // [0, 1)
      s.points[v][d] += amplitude * (2 * u - 1);
    }
}

/// "" if the surface bounds one solid, else what is wrong.
std::string surface_problem(const TriSurface& s) {
  const SurfaceCheck c = check_surface(s);
  if (!c.is_closed_solid_boundary()) return c.first_problem();
  if (c.unreferenced_vertices) return std::to_string(c.unreferenced_vertices) + " unreferenced vertices";
  if (c.components != 1) return std::to_string(c.components) + " components";
  if (!(c.signed_volume > 0)) return "non-positive volume";
  const SelfIntersections si = find_self_intersections(s);
  if (si.count) return std::to_string(si.count) + " self-intersecting triangle pairs";
  return {};
}

const csg::PartDefinition& part_or_throw(std::string_view name) {
  const csg::PartDefinition* part = csg::find_part(name);
  if (!part) throw UsageError("unknown CSG part '" + std::string(name) + "'");
  return *part;
}

}  // namespace

const std::vector<CsgPartInfo>& csg_parts() {
  static const std::vector<CsgPartInfo> infos = [] {
    std::vector<CsgPartInfo> v;
    for (const auto& p : csg::part_definitions()) v.push_back(p.info);
    return v;
  }();
  return infos;
}

const CsgPartInfo* find_csg_part(std::string_view name) {
  const csg::PartDefinition* p = csg::find_part(name);
  return p ? &p->info : nullptr;
}

CsgSurface make_csg_surface(std::string_view name, double size) {
  const csg::PartDefinition& part = part_or_throw(name);
  const double h = size > 0 ? size : part.info.default_size;
  CsgSurface out;
  out.voxel = part.info.voxel_for(h);
  // Sizes coarser than the finest voxel that keeps the features: merge flat regions into larger
  // polygons instead of coarsening the voxels (else TetGen's tets follow the fine boundary).
  out.adaptivity = std::min(part.info.max_adaptivity, 0.5 * (h / out.voxel - 1));
  const FloatGrid::Ptr grid = sample_level_set(*part.sdf_at(out.voxel), part.bounds, out.voxel);
  std::string problems;
  for (double iso : kIsoTries) {
    ++out.attempts;
    CsgSurface stats;
    TriSurface s = mesh_level_set(*grid, iso * out.voxel, out.adaptivity, stats);
    if (out.adaptivity > 0) {
      // Only the adaptive meshes have slivers worth the name (at adaptivity 0 the thinnest angle
      // is above a degree), and the fine sizes keep their surfaces unchanged.
      const csg::SliverCleanup c = csg::remove_slivers(s, kNeedleEdge * out.voxel, kCapAngle);
      stats.collapsed_edges = c.collapsed_edges;
      stats.flipped_edges = c.flipped_edges;
      CsgSurface ignored;
      s = canonical_surface(std::move(s.points), std::move(s.tris), ignored);
    }
    jitter(s, kJitter * out.voxel);
    const std::string problem = surface_problem(s);
    if (problem.empty()) {
      out.surface = std::move(s);
      out.isovalue = iso * out.voxel;
      out.quads = stats.quads;
      out.vdb_triangles = stats.vdb_triangles;
      out.dropped_triangles = stats.dropped_triangles;
      out.welded_vertices = stats.welded_vertices;
      out.collapsed_edges = stats.collapsed_edges;
      out.flipped_edges = stats.flipped_edges;
      return out;
    }
    problems += (problems.empty() ? "" : "; ") + ("isovalue " + std::to_string(iso) + " voxel: " + problem);
  }
  throw InternalError("volume-to-mesh of '" + std::string(name) + "' at voxel " + std::to_string(out.voxel) +
                          " gives no valid surface (" + problems + "); try another --size",
                      std::source_location::current());
}

double integrate_csg_volume(std::string_view name, double cell, double voxel) {
  const csg::PartDefinition& part = part_or_throw(name);
  const csg::Sdf& sdf = *part.sdf_at(voxel);
  HEXFLOW_ASSERT(cell > 0);
  const Vec3 lo = part.bounds.min - Vec3::Constant(cell);
  std::array<std::size_t, 3> n{};
  for (int d = 0; d < 3; ++d)
    n[d] = static_cast<std::size_t>(std::ceil((part.bounds.max[d] + cell - lo[d]) / cell));
  // One term per (x, y) column: the column's cells are summed serially, columns in a fixed tree.
  const double column_sum = deterministic_sum(n[0] * n[1], 0.0, [&](std::size_t c) {
    const double x = lo.x() + (double(c % n[0]) + 0.5) * cell, y = lo.y() + (double(c / n[0]) + 0.5) * cell;
    double s = 0;
    for (std::size_t k = 0; k < n[2]; ++k) {
      const double d = sdf.eval(Vec3(x, y, lo.z() + (double(k) + 0.5) * cell));
      s += std::clamp(0.5 - d / cell, 0.0, 1.0);
    }
    return s;
  });
  return column_sum * cell * cell * cell;
}

}  // namespace hexflow::datasets
