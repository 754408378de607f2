#include "hexflow/datasets/structured_grid.h"

#include <oneapi/tbb/parallel_for.h>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"

namespace hexflow::datasets {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
using Corner = std::array<std::uint8_t, 4>;

// Corners of a cube in VTK hex order; Kuhn's 6 tets are the monotone paths 0 -> 6 along the axes.
constexpr Corner kKuhn[6] = {{0, 1, 2, 6}, {0, 1, 5, 6}, {0, 3, 2, 6}, {0, 3, 7, 6}, {0, 4, 5, 6}, {0, 4, 7, 6}};
// 5-tet split: four corner tets around a central one; the two parities mirror the diagonals so
// that neighbouring cubes agree on every shared face.
constexpr Corner kFiveEven[5] = {{1, 3, 4, 6}, {0, 1, 3, 4}, {2, 3, 1, 6}, {5, 1, 4, 6}, {7, 3, 6, 4}};
constexpr Corner kFiveOdd[5] = {{0, 2, 5, 7}, {1, 0, 2, 5}, {3, 0, 7, 2}, {4, 0, 5, 7}, {6, 2, 7, 5}};

struct Grid {
  index_t nx, ny, nz;
  VertId vertex(index_t i, index_t j, index_t k) const { return i + (nx + 1) * (j + (ny + 1) * k); }
  std::array<VertId, 8> cube(index_t i, index_t j, index_t k) const {
    return {vertex(i, j, k),         vertex(i + 1, j, k),         vertex(i + 1, j + 1, k),
            vertex(i, j + 1, k),     vertex(i, j, k + 1),         vertex(i + 1, j, k + 1),
            vertex(i + 1, j + 1, k + 1), vertex(i, j + 1, k + 1)};
  }
};

std::vector<Vec3> grid_points(const Grid& g, double h, const Vec3& origin) {
  const std::size_t n = std::size_t{g.nx + 1} * (g.ny + 1) * (g.nz + 1);
  std::vector<Vec3> pts(n);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const std::size_t i = v % (g.nx + 1), j = (v / (g.nx + 1)) % (g.ny + 1), k = v / (std::size_t{g.nx + 1} * (g.ny + 1));
      pts[v] = origin + h * Vec3(double(i), double(j), double(k));
    }
  });
  return pts;
}

void check_size(index_t nx, index_t ny, index_t nz, std::size_t per_cube) {
  const std::size_t verts = std::size_t{nx + 1} * (ny + 1) * (nz + 1);
  if (nx == 0 || ny == 0 || nz == 0) throw UsageError("structured grid: every dimension must be at least 1");
  if (verts > kMaxEntities || std::size_t{nx} * ny * nz * per_cube > kMaxTets)
    throw UsageError("structured grid: too many cells for 32-bit ids");
}
}  // namespace

TetMesh make_structured_grid(index_t nx, index_t ny, index_t nz, double h, const Vec3& origin, CubeSplit split) {
  const std::size_t per_cube = split == CubeSplit::Kuhn6 ? 6 : 5;
  check_size(nx, ny, nz, per_cube);
  const Grid g{nx, ny, nz};
  TetMesh m;
  m.points = grid_points(g, h, origin);
  const std::size_t ncubes = std::size_t{nx} * ny * nz;
  m.tets.resize(ncubes * per_cube);
  oneapi::tbb::parallel_for(Range(0, ncubes, kGrainCheap / 8), [&](const Range& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      const auto i = static_cast<index_t>(c % nx), j = static_cast<index_t>((c / nx) % ny),
                 k = static_cast<index_t>(c / (std::size_t{nx} * ny));
      const auto v = g.cube(i, j, k);
      const Corner* pattern = split == CubeSplit::Kuhn6 ? kKuhn : ((i + j + k) % 2 ? kFiveOdd : kFiveEven);
      for (std::size_t t = 0; t < per_cube; ++t) {
        Tet tet = {v[pattern[t][0]], v[pattern[t][1]], v[pattern[t][2]], v[pattern[t][3]]};
        if (tet_volume(m.points[tet[0]], m.points[tet[1]], m.points[tet[2]], m.points[tet[3]]) < 0)
          std::swap(tet[2], tet[3]);
        m.tets[c * per_cube + t] = tet;
      }
    }
  });
  return m;
}

HexDomMesh make_hex_grid(index_t nx, index_t ny, index_t nz, double h, const Vec3& origin) {
  check_size(nx, ny, nz, 1);
  const Grid g{nx, ny, nz};
  HexDomMesh m;
  m.points = grid_points(g, h, origin);
  const std::size_t ncubes = std::size_t{nx} * ny * nz;
  m.hexes.resize(ncubes);
  oneapi::tbb::parallel_for(Range(0, ncubes, kGrainCheap), [&](const Range& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      m.hexes[c] = g.cube(static_cast<index_t>(c % nx), static_cast<index_t>((c / nx) % ny),
                          static_cast<index_t>(c / (std::size_t{nx} * ny)));
  });
  return m;
}

}  // namespace hexflow::datasets
