#include "hexflow/engine/surface_flips.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow {

namespace {
std::uint64_t directed(index_t a, index_t b) { return (std::uint64_t{a} << 32) | b; }

bool degenerate(const std::vector<Vec3>& p, const Tri& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || is_degenerate_triangle(p[t[0]], p[t[1]], p[t[2]]);
}

// Rotation of t that puts its longest edge first: (a, b, c) with ab longest.
Tri longest_edge_first(const std::vector<Vec3>& p, const Tri& t) {
  int k = 0;
  double best = -1;
  for (int e = 0; e < 3; ++e) {
    const double len = (p[t[(e + 1) % 3]] - p[t[e]]).squaredNorm();
    if (len > best) best = len, k = e;
  }
  return {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
}

constexpr int kMaxPasses = 16;  // chains of collinear seeds need a few passes; bounded anyway
}  // namespace

std::size_t flip_degenerate_triangles(const std::vector<Vec3>& points, std::vector<Tri>& tris) {
  std::vector<index_t> work;
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (degenerate(points, tris[t])) work.push_back(static_cast<index_t>(t));
  if (work.empty()) return 0;

  std::unordered_map<std::uint64_t, index_t> edge_tri;  // directed edge -> its triangle
  edge_tri.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) edge_tri[directed(tris[t][k], tris[t][(k + 1) % 3])] = static_cast<index_t>(t);

  std::size_t flips = 0;
  for (int pass = 0; pass < kMaxPasses && !work.empty(); ++pass) {
    std::vector<index_t> next;
    for (index_t t : work) {
      const Tri& cur = tris[t];
      if (!degenerate(points, cur) || cur[0] == cur[1] || cur[1] == cur[2] || cur[0] == cur[2]) continue;
      const Tri abc = longest_edge_first(points, tris[t]);
      const index_t a = abc[0], b = abc[1], c = abc[2];
      const auto across = edge_tri.find(directed(b, a));
      if (across == edge_tri.end()) continue;  // open edge: not ours to fix
      const index_t n = across->second;
      const Tri& other = tris[n];
      index_t d = other[0];
      for (index_t v : other)
        if (v != a && v != b) d = v;
      if (d == c || edge_tri.count(directed(c, d)) || edge_tri.count(directed(d, c))) continue;
      for (const std::uint64_t e : {directed(a, b), directed(b, a)}) edge_tri.erase(e);
      tris[t] = {c, a, d};
      tris[n] = {b, c, d};
      edge_tri[directed(a, d)] = t;
      edge_tri[directed(d, c)] = t;
      edge_tri[directed(b, c)] = n;
      edge_tri[directed(c, d)] = n;
      ++flips;
      for (index_t u : {t, n})
        if (degenerate(points, tris[u])) next.push_back(u);
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    work = std::move(next);
  }
  return flips;
}

}  // namespace hexflow
