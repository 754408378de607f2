#include "hexflow/engine/surface_mesh.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "detail/edge_keys.h"
#include "detail/union_find.h"
#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/parallel.h"

namespace hexflow {

using Range = oneapi::tbb::blocked_range<std::size_t>;

BoundarySurface extract_boundary(const TetMesh& mesh, const TetAdjacency& adjacency) {
  BoundarySurface out;
  std::vector<VertId> local(mesh.points.size(), kInvalid);
  const std::size_t nf = adjacency.opposite.size();
  out.surface.tris.reserve(adjacency.num_border_facets);
  // One linear pass in facet order: deterministic numbering of triangles and vertices.
  for (std::size_t f = 0; f < nf; ++f) {
    if (adjacency.opposite[f] != kBorder) continue;
    const Tet& t = mesh.tets[tet_of(static_cast<FacetId>(f))];
    const auto& fv = kTetFacetVerts[local_of(static_cast<FacetId>(f))];
    Tri tri;
    for (int k = 0; k < 3; ++k) {
      const VertId v = t[fv[k]];
      if (local[v] == kInvalid) {
        local[v] = static_cast<VertId>(out.volume_vertex.size());
        out.volume_vertex.push_back(v);
      }
      tri[k] = local[v];
    }
    out.surface.tris.push_back(tri);
  }
  out.surface.points.resize(out.volume_vertex.size());
  oneapi::tbb::parallel_for(Range(0, out.volume_vertex.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) out.surface.points[i] = mesh.points[out.volume_vertex[i]];
  });
  return out;
}

bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double cross = (b - a).cross(c - a).norm();
  return cross <= 8 * std::numeric_limits<double>::epsilon() * (b - a).norm() * (c - a).norm();
}

namespace {

// A directed half-edge of triangle `tri`, keyed by its undirected edge.
struct HalfEdge {
  std::uint64_t key;
  index_t tri;
  bool forward;  // true if it runs from the smaller to the larger vertex id
  bool operator<(const HalfEdge& o) const { return key < o.key || (key == o.key && tri < o.tri); }
};

std::vector<HalfEdge> sorted_half_edges(const TriSurface& s) {
  std::vector<HalfEdge> he(3 * s.tris.size());
  oneapi::tbb::parallel_for(Range(0, s.tris.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t)
      for (int k = 0; k < 3; ++k) {
        const index_t a = s.tris[t][k], b = s.tris[t][(k + 1) % 3];
        he[3 * t + k] = {detail::edge_key(a, b), static_cast<index_t>(t), a < b};
      }
  });
  oneapi::tbb::parallel_sort(he.begin(), he.end());
  return he;
}

bool is_degenerate(const TriSurface& s, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  return is_degenerate_triangle(s.points[t[0]], s.points[t[1]], s.points[t[2]]);
}

// Per vertex, whether its incident triangles do not form a single edge-connected fan.
std::vector<std::uint8_t> nonmanifold_vertices(const TriSurface& s) {
  const std::size_t nv = s.points.size();
  std::vector<index_t> start(nv + 1, 0);
  for (const Tri& t : s.tris)
    for (index_t v : t) ++start[v + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<index_t> corner(start.back());
  std::vector<index_t> cursor(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < s.tris.size(); ++t)
    for (index_t v : s.tris[t]) corner[cursor[v]++] = static_cast<index_t>(t);

  std::vector<std::uint8_t> pinched(nv, 0);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainQuery), [&](const Range& r) {
   for (std::size_t v = r.begin(); v != r.end(); ++v) {
    const index_t b = start[v], e = start[v + 1];
    if (e - b <= 1) continue;
    // Corners around v are linked when their triangles share an edge (v, w).
    std::vector<std::pair<index_t, index_t>> other;  // (w, local corner)
    for (index_t i = b; i < e; ++i)
      for (index_t w : s.tris[corner[i]])
        if (w != v) other.emplace_back(w, i - b);
    std::sort(other.begin(), other.end());
    detail::UnionFind uf(e - b);
    for (std::size_t k = 1; k < other.size(); ++k)
      if (other[k].first == other[k - 1].first) uf.unite(other[k].second, other[k - 1].second);
    pinched[v] = uf.num_sets() > 1;
   }
  });
  return pinched;
}

std::array<index_t, 2> edge_vertices(std::uint64_t key) { return {detail::edge_key_lo(key), detail::edge_key_hi(key)}; }

}  // namespace

SurfaceCheck check_surface(const TriSurface& s) {
  SurfaceCheck c;
  const auto he = sorted_half_edges(s);
  detail::UnionFind components(s.tris.size());
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    ++c.num_edges;
    const std::size_t run = j - i;
    auto note = [&](std::size_t& count, std::array<index_t, 2>& first) {
      if (count++ == 0) first = edge_vertices(he[i].key);
    };
    if (run == 1) note(c.border_edges, c.first_border_edge);
    else if (run > 2) note(c.nonmanifold_edges, c.first_nonmanifold_edge);
    else if (he[i].forward == he[i + 1].forward) note(c.misoriented_edges, c.first_misoriented_edge);
    for (std::size_t k = i + 1; k < j; ++k) components.unite(he[i].tri, he[k].tri);
    i = j;
  }
  c.components = components.num_sets();
  const std::vector<std::uint8_t> pinched = nonmanifold_vertices(s);
  c.nonmanifold_vertices = static_cast<std::size_t>(std::count(pinched.begin(), pinched.end(), std::uint8_t{1}));
  if (c.nonmanifold_vertices)
    c.first_nonmanifold_vertex = static_cast<index_t>(std::find(pinched.begin(), pinched.end(), std::uint8_t{1}) - pinched.begin());

  std::vector<std::uint8_t> degenerate(s.tris.size());
  oneapi::tbb::parallel_for(Range(0, s.tris.size(), kGrainCheap), [&](const Range& r) {
    for (std::size_t t = r.begin(); t != r.end(); ++t) degenerate[t] = is_degenerate(s, s.tris[t]);
  });
  c.degenerate_triangles = static_cast<std::size_t>(std::count(degenerate.begin(), degenerate.end(), std::uint8_t{1}));
  if (c.degenerate_triangles)
    c.first_degenerate_triangle = static_cast<index_t>(std::find(degenerate.begin(), degenerate.end(), std::uint8_t{1}) - degenerate.begin());
  // (sorted vertex triple, triangle id): the larger id of each equal pair is a duplicate.
  std::vector<std::pair<std::array<index_t, 3>, index_t>> sorted(s.tris.size());
  for (std::size_t t = 0; t < s.tris.size(); ++t) {
    sorted[t] = {s.tris[t], static_cast<index_t>(t)};
    std::sort(sorted[t].first.begin(), sorted[t].first.end());
  }
  oneapi::tbb::parallel_sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) {
      ++c.duplicate_triangles;
      c.first_duplicate_triangle = std::min(c.first_duplicate_triangle, sorted[i].second);
    }

  std::vector<std::uint8_t> used(s.points.size(), 0);
  for (const Tri& t : s.tris)
    for (index_t v : t) used[v] = 1;
  c.unreferenced_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), std::uint8_t{0}));

  c.signed_volume = enclosed_volume(s);
  c.area = surface_area(s);
  return c;
}

std::string SurfaceCheck::first_problem() const {
  auto n = [](std::size_t k, const char* what) { return std::to_string(k) + " " + what; };
  auto edge = [](const std::array<index_t, 2>& e) {
    return ", the first between vertices " + std::to_string(e[0]) + " and " + std::to_string(e[1]) + " (0-based)";
  };
  if (border_edges) return n(border_edges, "border edges (the surface is open)") + edge(first_border_edge);
  if (nonmanifold_edges) return n(nonmanifold_edges, "non-manifold edges (shared by 3 or more triangles)") + edge(first_nonmanifold_edge);
  if (nonmanifold_vertices)
    return n(nonmanifold_vertices, "non-manifold vertices (pinched), the first vertex ") + std::to_string(first_nonmanifold_vertex) + " (0-based)";
  if (misoriented_edges)
    return n(misoriented_edges, "edges where neighbouring triangles disagree on orientation") + edge(first_misoriented_edge);
  if (degenerate_triangles)
    return n(degenerate_triangles, "degenerate (zero-area) triangles, the first triangle ") + std::to_string(first_degenerate_triangle) + " (0-based)";
  if (duplicate_triangles)
    return n(duplicate_triangles, "duplicate triangles, the first triangle ") + std::to_string(first_duplicate_triangle) + " (0-based)";
  return {};
}

void flip_orientation(TriSurface& surface) {
  for (Tri& t : surface.tris) std::swap(t[1], t[2]);
}

std::array<index_t, 2> first_coincident_vertices(const TriSurface& s) {
  std::vector<std::uint8_t> used(s.points.size(), 0);
  for (const Tri& t : s.tris)
    for (index_t v : t)
      if (v < used.size()) used[v] = 1;
  std::vector<index_t> ids;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) ids.push_back(static_cast<index_t>(v));
  // A total order (position, then id): the same pair at any thread count.
  auto before = [&](index_t a, index_t b) {
    const Vec3 &p = s.points[a], &q = s.points[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  oneapi::tbb::parallel_sort(ids.begin(), ids.end(), before);
  for (std::size_t k = 1; k < ids.size(); ++k)
    if (s.points[ids[k - 1]] == s.points[ids[k]]) return {ids[k - 1], ids[k]};
  return {kInvalid, kInvalid};
}

double average_edge_length(const TriSurface& surface) {
  std::vector<std::uint64_t> keys(3 * surface.tris.size());
  for (std::size_t t = 0; t < surface.tris.size(); ++t)
    for (int k = 0; k < 3; ++k) keys[3 * t + k] = detail::edge_key(surface.tris[t][k], surface.tris[t][(k + 1) % 3]);
  oneapi::tbb::parallel_sort(keys.begin(), keys.end());
  return detail::mean_unique_edge_length(keys, surface.points);
}

double enclosed_volume(const TriSurface& s) {
  if (s.tris.empty()) return 0;
  // Cones from the bounding box's centre, not the origin: far from the origin (a part at 1e6
  // from it) each origin cone is ~1e18 and their sum lost a volume of 2 in the rounding (it came
  // out negative). A closed surface encloses the same volume from any apex.
  const BoundingBox box = bounding_box(s.points);
  const Vec3 c = 0.5 * (box.min + box.max);
  return deterministic_sum(s.tris.size(), 0.0, [&](std::size_t t) {
    const Tri& f = s.tris[t];
    return (s.points[f[0]] - c).dot((s.points[f[1]] - c).cross(s.points[f[2]] - c)) / 6.0;
  });
}

double surface_area(const TriSurface& s) {
  return deterministic_sum(s.tris.size(), 0.0, [&](std::size_t t) {
    const Tri& f = s.tris[t];
    return triangle_area_vector(s.points[f[0]], s.points[f[1]], s.points[f[2]]).norm();
  });
}

}  // namespace hexflow
