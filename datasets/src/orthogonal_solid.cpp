#include "hexflow/datasets/orthogonal_solid.h"

#include <cmath>
#include <unordered_map>

#include "hexflow/engine/errors.h"

namespace hexflow::datasets {

namespace {
// Breakpoints refined so that no interval is longer than h; `owner[r]` maps a refined interval
// back to the original cell index.
struct Axis {
  std::vector<double> at;
  std::vector<std::size_t> owner;
};

Axis refine(const std::vector<double>& xs, double h) {
  if (xs.size() < 2) throw UsageError("orthogonal solid: each axis needs at least two breakpoints");
  Axis a;
  a.at.push_back(xs[0]);
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    const double len = xs[i + 1] - xs[i];
    if (!(len > 0)) throw UsageError("orthogonal solid: breakpoints must increase");
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(len / h - 1e-9)));
    for (std::size_t s = 1; s <= n; ++s) {
      // The last sub-point is the exact breakpoint, so faces land exactly where asked.
      a.at.push_back(s == n ? xs[i + 1] : xs[i] + len * double(s) / double(n));
      a.owner.push_back(i);
    }
  }
  return a;
}
}  // namespace

TriSurface orthogonal_solid_surface(const OrthogonalSolid& solid, double h) {
  if (!(h > 0) || !std::isfinite(h)) throw UsageError("orthogonal solid: the size must be positive");
  const Axis ax[3] = {refine(solid.xs, h), refine(solid.ys, h), refine(solid.zs, h)};
  const std::size_t n[3] = {ax[0].owner.size(), ax[1].owner.size(), ax[2].owner.size()};
  if (double(n[0]) * double(n[1]) * double(n[2]) > 2e8) throw UsageError("orthogonal solid: size too small");

  auto in = [&](long i, long j, long k) {
    if (i < 0 || j < 0 || k < 0 || i >= long(n[0]) || j >= long(n[1]) || k >= long(n[2])) return false;
    return solid.inside(ax[0].owner[i], ax[1].owner[j], ax[2].owner[k]);
  };

  TriSurface s;
  std::unordered_map<std::uint64_t, index_t> ids;  // refined grid node -> surface vertex
  auto vertex = [&](std::size_t i, std::size_t j, std::size_t k) {
    const std::uint64_t key = (std::uint64_t(i) * (n[1] + 1) + j) * (n[2] + 1) + k;
    auto [it, fresh] = ids.try_emplace(key, static_cast<index_t>(s.points.size()));
    if (fresh) s.points.emplace_back(ax[0].at[i], ax[1].at[j], ax[2].at[k]);
    return it->second;
  };
  auto quad = [&](index_t a, index_t b, index_t c, index_t d) {
    s.tris.push_back({a, b, c});
    s.tris.push_back({a, c, d});
  };

  // For each axis d, the faces between cell c and cell c + e_d; quads listed counter-clockwise
  // seen along +e_d, reversed when the solid lies on the + side.
  for (int d = 0; d < 3; ++d) {
    const int u = (d + 1) % 3, v = (d + 2) % 3;
    for (std::size_t a = 0; a <= n[d]; ++a)
      for (std::size_t b = 0; b < n[u]; ++b)
        for (std::size_t c = 0; c < n[v]; ++c) {
          long lo[3], hi[3];
          lo[d] = long(a) - 1, hi[d] = long(a);
          lo[u] = hi[u] = long(b);
          lo[v] = hi[v] = long(c);
          const bool in_lo = in(lo[0], lo[1], lo[2]), in_hi = in(hi[0], hi[1], hi[2]);
          if (in_lo == in_hi) continue;
          std::size_t p[4][3];
          const std::size_t corners[4][2] = {{b, c}, {b + 1, c}, {b + 1, c + 1}, {b, c + 1}};
          for (int q = 0; q < 4; ++q) {
            p[q][d] = a;
            p[q][u] = corners[q][0];
            p[q][v] = corners[q][1];
          }
          index_t id[4];
          for (int q = 0; q < 4; ++q) id[q] = vertex(p[q][0], p[q][1], p[q][2]);
          if (in_lo) quad(id[0], id[1], id[2], id[3]);
          else quad(id[0], id[3], id[2], id[1]);
        }
  }
  return s;
}

}  // namespace hexflow::datasets
