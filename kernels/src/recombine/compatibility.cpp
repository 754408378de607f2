// C(H1, H2) of paper Sec. 3.2.4: the four incompatibility rules (docs Sec. 9.2).
// Every rule is decided on the corners the two cells share, found once: the selection calls this
// for every pair of candidates that meet, millions of times.
#include <algorithm>
#include <bit>

#include "hexflow/engine/bits.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"
#include "detail/cell_shape.h"

namespace hexflow::kernels {

namespace {

// Per cell type, bit masks over corner positions, derived from the cell tables.
struct CornerTables {
  std::array<std::uint8_t, 8> edge_nbrs{};                 // corners joined to corner i by an edge
  int num_quads = 0;
  std::array<std::uint8_t, 6> quad{};                      // a quad's 4 corners
  std::array<std::array<std::uint8_t, 2>, 6> diag{};       // its diagonals v0-v2 (bit 0), v1-v3 (bit 1)
  std::array<std::array<std::int8_t, 8>, 8> diag_of{};     // (i, j) -> 2 q + bit when i-j is a quad diagonal, else -1
  std::array<std::uint8_t, 8> quad_nbrs{};                 // corners on a common quad with corner i
};

CornerTables derive(CellType type) {
  CornerTables t;
  for (auto& row : t.diag_of) row.fill(-1);
  for (const auto& e : cell_info(type).edges) {
    t.edge_nbrs[e[0]] = static_cast<std::uint8_t>(t.edge_nbrs[e[0]] | (1u << e[1]));
    t.edge_nbrs[e[1]] = static_cast<std::uint8_t>(t.edge_nbrs[e[1]] | (1u << e[0]));
  }
  const auto qf = quad_faces(type);
  t.num_quads = static_cast<int>(qf.size());
  for (std::size_t q = 0; q < qf.size(); ++q) {
    const auto& f = qf[q];
    t.quad[q] = static_cast<std::uint8_t>((1u << f[0]) | (1u << f[1]) | (1u << f[2]) | (1u << f[3]));
    for (const auto i : f) t.quad_nbrs[i] = static_cast<std::uint8_t>(t.quad_nbrs[i] | (t.quad[q] & ~(1u << i)));
    t.diag[q] = {static_cast<std::uint8_t>((1u << f[0]) | (1u << f[2])), static_cast<std::uint8_t>((1u << f[1]) | (1u << f[3]))};
    for (int b = 0; b < 2; ++b) {
      const auto i = f[static_cast<std::size_t>(b)], j = f[static_cast<std::size_t>(b + 2)];
      t.diag_of[i][j] = t.diag_of[j][i] = static_cast<std::int8_t>(2 * q + static_cast<std::size_t>(b));
    }
  }
  return t;
}

const CornerTables& tables(CellType type) {
  // A tet has edges and no quads (a default table would call every corner pair a diagonal).
  static const std::array<CornerTables, 4> all = {derive(CellType::Tet), derive(CellType::Hex), derive(CellType::Prism),
                                                  derive(CellType::Pyramid)};
  return all[static_cast<std::size_t>(type)];
}

// kInvalid is no tet: a candidate may be given without its tet ids (then rule 1 cannot see it).
bool has_tet(const Candidate& c, TetId t) {
  return t != kInvalid && std::binary_search(c.tets.begin(), c.tets.begin() + c.num_tets, t);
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

// Whether corner pair (i, j) of `c` is one of the face diagonals it carries.
template <class C>
bool carries_diagonal(const C& c, const CornerTables& t, int i, int j) {
  const int d = t.diag_of[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return d >= 0 && ((c.diagonals[static_cast<std::size_t>(d >> 1)] >> (d & 1)) & 1u);
}

// The positions in `to`'s corners of the corners in `mask` (positions in `from`'s), as a mask.
std::uint32_t map_mask(std::uint32_t mask, const std::array<std::int8_t, 8>& from_to) {
  std::uint32_t out = 0;
  for (; mask != 0; mask &= mask - 1) out |= 1u << from_to[static_cast<std::size_t>(std::countr_zero(mask))];
  return out;
}

// The corners two cells share, as positions in each (corner ids within a cell are distinct).
struct SharedCorners {
  std::array<std::int8_t, 8> ab{}, ba{};  // position in the other cell; valid where shared
  std::uint32_t sa = 0;                   // a's shared corners
  int count = 0;
};

template <class A, class B>
SharedCorners shared_corners(const A& a, const B& b) {
  const int na = std::min(num_corners(a.type), 8), nb = std::min(num_corners(b.type), 8);  // (min: for the compiler)
  // All 64 comparisons without branches (the compiler vectorises them), then a walk over the
  // few matches; the padding past a cell's size is masked off (it may hold anything).
  std::array<std::uint32_t, 8> eq;  // eq[i]: bit j when a's corner i is b's corner j
  for (std::size_t i = 0; i < 8; ++i) {
    std::uint32_t m = 0;
    for (std::size_t j = 0; j < 8; ++j) m |= static_cast<std::uint32_t>(a.corners[i] == b.corners[j]) << j;
    eq[i] = m;
  }
  const std::uint32_t b_mask = (1u << nb) - 1;
  SharedCorners s;
  for (int i = 0; i < na; ++i) {
    const std::uint32_t m = eq[static_cast<std::size_t>(i)] & b_mask;
    if (m == 0) continue;
    const int j = std::countr_zero(m);  // corner ids within a cell are distinct: one match at most
    s.ab[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(j);
    s.ba[static_cast<std::size_t>(j)] = static_cast<std::int8_t>(i);
    s.sa |= 1u << i;
  }
  s.count = popcount32(s.sa);
  return s;
}

// Rules 2-4, on the corners, type and diagonals of the two cells.
template <class A, class B>
bool diagonal_or_quad_conflict(const A& a, const B& b, const SharedCorners& s) {
  const auto& ab = s.ab;
  const auto& ba = s.ba;
  const std::uint32_t sa = s.sa;
  const CornerTables &ta = tables(a.type), &tb = tables(b.type);
  if (s.count == 2) {
    // Most pairs that get here (session 25's profile), decided on the one shared pair (i, j), (bi, bj):
    // rule 2 as below; rules 3 and 4 when the pair is a diagonal of a quad of one cell and lies on
    // a quad of the other (two corners of a quad are either its edge or its diagonal).
    const int i = std::countr_zero(sa), j = std::countr_zero(sa & (sa - 1));
    const int bi = ab[static_cast<std::size_t>(i)], bj = ab[static_cast<std::size_t>(j)];
    const auto ui = static_cast<std::size_t>(i), ubi = static_cast<std::size_t>(bi);
    if (((ta.edge_nbrs[ui] >> j) & 1u) && carries_diagonal(b, tb, bi, bj)) return true;
    if (((tb.edge_nbrs[ubi] >> bj) & 1u) && carries_diagonal(a, ta, i, j)) return true;
    const bool on_quad_a = (ta.quad_nbrs[ui] >> j) & 1u, on_quad_b = (tb.quad_nbrs[ubi] >> bj) & 1u;
    return (on_quad_b && ta.diag_of[ui][static_cast<std::size_t>(j)] >= 0) ||
           (on_quad_a && tb.diag_of[ubi][static_cast<std::size_t>(bj)] >= 0);
  }
  // Rule 2: an edge of one cell is a face diagonal of the other; both its ends are shared.
  for (std::uint32_t m = sa; m != 0; m &= m - 1) {
    const int i = std::countr_zero(m);
    for (std::uint32_t n = m & (m - 1); n != 0; n &= n - 1) {
      const int j = std::countr_zero(n);
      const int bi = ab[static_cast<std::size_t>(i)], bj = ab[static_cast<std::size_t>(j)];
      if (((ta.edge_nbrs[static_cast<std::size_t>(i)] >> j) & 1u) && carries_diagonal(b, tb, bi, bj)) return true;
      if (((tb.edge_nbrs[static_cast<std::size_t>(bi)] >> bj) & 1u) && carries_diagonal(a, ta, i, j)) return true;
    }
  }
  // Rules 3 and 4: two quads sharing two diagonally opposite vertices (of either quad), or three.
  for (int qa = 0; qa < ta.num_quads; ++qa) {
    const std::uint32_t in_a = ta.quad[static_cast<std::size_t>(qa)] & sa;  // qa's shared corners
    if (popcount32(in_a) < 2) continue;
    const std::uint32_t in_a_b = map_mask(in_a, ab);  // the same, as positions in b
    for (int qb = 0; qb < tb.num_quads; ++qb) {
      const std::uint32_t both_b = tb.quad[static_cast<std::size_t>(qb)] & in_a_b;
      const int k = popcount32(both_b);
      if (k == 3) return true;
      if (k != 2) continue;
      const auto& db = tb.diag[static_cast<std::size_t>(qb)];
      if (both_b == db[0] || both_b == db[1]) return true;
      const std::uint32_t both_a = map_mask(both_b, ba);
      const auto& da = ta.diag[static_cast<std::size_t>(qa)];
      if (both_a == da[0] || both_a == da[1]) return true;
    }
  }
  return false;
}

}  // namespace

bool incompatible(const Candidate& a, const Candidate& b) {
  const SharedCorners s = shared_corners(a, b);
  // Every rule needs two shared corners at least (a shared tet or sliver four, a diagonal or a
  // quad contact two); most pairs that meet at all meet at one corner only.
  if (s.count < 2) return false;
  if (s.count >= 4 && share_tet(a, b)) return true;
  return diagonal_or_quad_conflict(a, b, s);
}

bool detail::incompatible_shapes(const detail::CellShape& a, const detail::CellShape& b) {
  const SharedCorners s = shared_corners(a, b);
  return s.count >= 2 && diagonal_or_quad_conflict(a, b, s);
}

}  // namespace hexflow::kernels
