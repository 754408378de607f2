/// A tet mesh renumbered at random, for tests of structures that must not depend on the input's
/// numbering: the grid's vertex ids shuffled (with `isolated` unused vertices among them),
/// its tets shuffled, each tet's corners rotated by an even permutation (the orientation
/// stays), and about a fraction 1 - keep of the tets dropped (which makes borders).
#pragma once
#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "hexflow/engine/tet_mesh.h"

namespace hexflow::test {

inline TetMesh shuffled_mesh(const TetMesh& grid, unsigned seed, double keep = 1.0, index_t isolated = 0) {
  std::mt19937 rng(seed);
  std::vector<index_t> perm(grid.points.size() + isolated);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  TetMesh m;
  m.points.assign(perm.size(), Vec3(9, 9, 9));  // the isolated ones stay here
  for (std::size_t v = 0; v < grid.points.size(); ++v) m.points[perm[v]] = grid.points[v];
  std::uniform_real_distribution<double> u(0, 1);
  for (Tet t : grid.tets) {
    if (u(rng) > keep) continue;
    for (index_t& v : t) v = perm[v];
    const int r = int(rng() % 3);  // cyclic rotation of the last three: even permutation
    for (int k = 0; k < r; ++k) t = {t[0], t[2], t[3], t[1]};
    m.tets.push_back(t);
  }
  std::shuffle(m.tets.begin(), m.tets.end(), rng);
  return m;
}

}  // namespace hexflow::test
