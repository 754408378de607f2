// C(H1, H2) of paper Sec. 3.2.4: the four incompatibility rules (docs Sec. 9.2).
#include <algorithm>

#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::kernels {

namespace {

bool has_tet(const Candidate& c, TetId t) {
  return std::binary_search(c.tets.begin(), c.tets.begin() + c.num_tets, t);
}

// Rule 1. Face slivers are optional members: the same flat tet between two cubes is found by
// both, and it must not make them exclude each other; it only conflicts with a core tet.
bool share_tet(const Candidate& a, const Candidate& b) {
  for (int i = 0; i < a.num_tets; ++i)
    if (has_tet(b, a.tets[static_cast<std::size_t>(i)])) return true;
  for (TetId s : a.slivers)
    if (s != kInvalid && has_tet(b, s)) return true;
  for (TetId s : b.slivers)
    if (s != kInvalid && has_tet(a, s)) return true;
  return false;
}

bool same_pair(index_t a, index_t b, index_t c, index_t d) { return (a == c && b == d) || (a == d && b == c); }

// Rule 2: an edge of `a` is one of the face diagonals of `b`.
bool edge_is_diagonal(const Candidate& a, const Candidate& b) {
  const auto qb = quad_faces(b.type);
  for (const auto& e : cell_info(a.type).edges) {
    const index_t u = a.corners[e[0]], v = a.corners[e[1]];
    for (std::size_t q = 0; q < qb.size(); ++q) {
      const auto& f = qb[q];
      if ((b.diagonals[q] & 1) && same_pair(u, v, b.corners[f[0]], b.corners[f[2]])) return true;
      if ((b.diagonals[q] & 2) && same_pair(u, v, b.corners[f[1]], b.corners[f[3]])) return true;
    }
  }
  return false;
}

// Rules 3 and 4: two quads sharing two diagonally opposite vertices, or three vertices.
bool bad_quad_contact(const Candidate& a, const Candidate& b) {
  const auto qa = quad_faces(a.type), qb = quad_faces(b.type);
  for (const auto& fa : qa)
    for (const auto& fb : qb) {
      int shared = 0;
      std::array<int, 2> pa{}, pb{};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (a.corners[fa[static_cast<std::size_t>(i)]] == b.corners[fb[static_cast<std::size_t>(j)]]) {
            if (shared < 2) {
              pa[static_cast<std::size_t>(shared)] = i;
              pb[static_cast<std::size_t>(shared)] = j;
            }
            ++shared;
          }
      if (shared == 3) return true;
      if (shared == 2 && ((pa[1] - pa[0]) % 2 == 0 || (pb[1] - pb[0]) % 2 == 0)) return true;
    }
  return false;
}

}  // namespace

bool incompatible(const Candidate& a, const Candidate& b) {
  // Every rule needs two shared corners at least (a shared tet or sliver four, a diagonal or a
  // quad contact two); most pairs that meet at all meet at one corner only.
  const int na = num_corners(a.type), nb = num_corners(b.type);
  int shared = 0;
  for (int i = 0; i < na; ++i)
    for (int j = 0; j < nb; ++j) shared += a.corners[static_cast<std::size_t>(i)] == b.corners[static_cast<std::size_t>(j)] ? 1 : 0;
  if (shared < 2) return false;
  return share_tet(a, b) || edge_is_diagonal(a, b) || edge_is_diagonal(b, a) || bad_quad_contact(a, b);
}

}  // namespace hexflow::kernels
