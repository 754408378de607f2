#include "grid_generator.h"

#include <algorithm>
#include <map>

#include "hexflow/engine/errors.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::test {

using kernels::Decomposition;

namespace {
using Pair = std::pair<index_t, index_t>;
Pair ordered(index_t a, index_t b) { return {std::min(a, b), std::max(a, b)}; }
std::array<index_t, 4> face_key(std::array<index_t, 4> v) {
  std::sort(v.begin(), v.end());
  return v;
}
}  // namespace

TetMesh make_random_decomposition_grid(const RandomGridOptions& o) {
  std::mt19937 rng(o.seed);
  const auto decs = kernels::enumerate_decompositions(CellType::Hex);
  const auto ideal = kernels::ideal_corners(CellType::Hex);
  const auto quads = kernels::quad_faces(CellType::Hex);
  const index_t n = o.n, m = n + 1;
  TetMesh mesh;
  std::uniform_real_distribution<double> jitter(-o.perturbation, o.perturbation);
  for (index_t k = 0; k < m; ++k)
    for (index_t j = 0; j < m; ++j)
      for (index_t i = 0; i < m; ++i)
        mesh.points.push_back(Vec3(i + jitter(rng), j + jitter(rng), k + jitter(rng)));
  std::map<std::array<index_t, 4>, Pair> diagonal;  // face -> the diagonal its first cube used
  std::bernoulli_distribution sliver(o.sliver_probability);
  for (index_t k = 0; k < n; ++k)
    for (index_t j = 0; j < n; ++j)
      for (index_t i = 0; i < n; ++i) {
        std::array<index_t, 8> id{};
        for (int l = 0; l < 8; ++l)
          id[static_cast<std::size_t>(l)] =
              (i + static_cast<index_t>(ideal[l][0])) + m * ((j + static_cast<index_t>(ideal[l][1])) + m * (k + static_cast<index_t>(ideal[l][2])));
        // Faces fixed by earlier cubes; with a sliver the required diagonal is the other one.
        std::vector<std::pair<std::size_t, Pair>> need;
        std::vector<std::array<index_t, 4>> glue;  // slivers, listed as the flat tet to add
        for (std::size_t q = 0; q < 6; ++q) {
          std::array<index_t, 4> f{};
          for (int c = 0; c < 4; ++c) f[static_cast<std::size_t>(c)] = id[quads[q][static_cast<std::size_t>(c)]];
          const auto it = diagonal.find(face_key(f));
          if (it == diagonal.end()) continue;
          Pair d = it->second;
          if (sliver(rng)) {
            // The flat tet (a,b,c,d) shows its a-c triangles on the side against which (a,b,c,d)
            // turns clockwise. f turns counter-clockwise seen from the earlier cube's side, so
            // list f backwards from an end of the earlier cube's diagonal: that side then sees
            // the earlier diagonal and this cube's side the other one, each the opposite way
            // round (a consistent combinatorial orientation of a flat tet).
            const bool earlier_02 = d == ordered(f[0], f[2]);
            glue.push_back(earlier_02 ? std::array<index_t, 4>{f[0], f[3], f[2], f[1]}
                                      : std::array<index_t, 4>{f[1], f[0], f[3], f[2]});
            d = earlier_02 ? ordered(f[1], f[3]) : ordered(f[0], f[2]);
          }
          need.push_back({q, d});
        }
        std::vector<std::size_t> fits;
        for (std::size_t d = 0; d < decs.size(); ++d) {
          bool ok = true;
          for (const auto& [q, want] : need) {
            const auto& v = quads[q];
            const Pair got = decs[d].diagonal[q] == 0 ? ordered(id[v[0]], id[v[2]]) : ordered(id[v[1]], id[v[3]]);
            ok = ok && got == want;
          }
          if (ok) fits.push_back(d);
        }
        HEXFLOW_ASSERT(!fits.empty());
        const Decomposition& dec = decs[fits[std::uniform_int_distribution<std::size_t>(0, fits.size() - 1)(rng)]];
        for (const auto& t : dec.tets) mesh.tets.push_back({id[t[0]], id[t[1]], id[t[2]], id[t[3]]});
        for (const auto& f : glue) mesh.tets.push_back({f[0], f[1], f[2], f[3]});
        for (std::size_t q = 0; q < 6; ++q) {
          const auto& v = quads[q];
          std::array<index_t, 4> f{};
          for (int c = 0; c < 4; ++c) f[static_cast<std::size_t>(c)] = id[v[static_cast<std::size_t>(c)]];
          const Pair d = dec.diagonal[q] == 0 ? ordered(id[v[0]], id[v[2]]) : ordered(id[v[1]], id[v[3]]);
          diagonal.emplace(face_key(f), d);
        }
      }
  return mesh;
}

TetMesh make_single_cell(int cell_type, std::size_t template_index, const std::uint8_t* sym,
                         const std::uint8_t* shuffle, double perturbation, std::mt19937& rng) {
  const auto type = static_cast<CellType>(cell_type);
  const auto& tp = kernels::templates(type).at(template_index);
  const auto ideal = kernels::ideal_corners(type);
  const std::size_t nc = ideal.size();
  TetMesh mesh;
  mesh.points.resize(nc);
  std::uniform_real_distribution<double> jitter(-perturbation, perturbation);
  for (std::size_t l = 0; l < nc; ++l)
    mesh.points[shuffle[l]] = Vec3(ideal[l][0] + jitter(rng), ideal[l][1] + jitter(rng), ideal[l][2] + jitter(rng));
  // A mirror symmetry reverses every tet; detect it on a regular tet and swap back.
  auto ideal_det = [&](const std::array<std::uint8_t, 4>& t) {
    auto p = [&](int k) { return Vec3(ideal[t[static_cast<std::size_t>(k)]][0], ideal[t[static_cast<std::size_t>(k)]][1], ideal[t[static_cast<std::size_t>(k)]][2]); };
    return (p(1) - p(0)).dot((p(2) - p(0)).cross(p(3) - p(0)));
  };
  bool mirror = false;
  for (std::size_t i = 0; i < tp.rep.tets.size(); ++i) {
    if (tp.flat[i]) continue;
    std::array<std::uint8_t, 4> t{};
    for (int k = 0; k < 4; ++k) t[static_cast<std::size_t>(k)] = sym[tp.rep.tets[i][static_cast<std::size_t>(k)]];
    mirror = ideal_det(t) < 0;
    break;
  }
  for (const auto& lt : tp.rep.tets) {
    std::array<std::uint8_t, 4> t{};
    for (int k = 0; k < 4; ++k) t[static_cast<std::size_t>(k)] = sym[lt[static_cast<std::size_t>(k)]];
    if (mirror) std::swap(t[2], t[3]);
    mesh.tets.push_back({shuffle[t[0]], shuffle[t[1]], shuffle[t[2]], shuffle[t[3]]});
  }
  return mesh;
}

}  // namespace hexflow::test
