// The face pass of the mesh check. Faces are matched by sorting their vertex sets (a total
// order, so the result does not depend on the thread count); the tolerated non-conformity is a
// quad left unmatched whose two halves (along one diagonal) are unmatched triangles of the
// other side.
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>

#include "check/check_detail.h"

namespace hexflow::kernels::detail {

namespace {

constexpr std::size_t kNoMatch = std::numeric_limits<std::size_t>::max();

// Written out: std::array's == went through a memcmp call per comparison (a tenth of the check).
bool same_key(const std::array<index_t, 4>& a, const std::array<index_t, 4>& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
}

bool key_less(const FaceRecord& a, const FaceRecord& b) {
  for (int k = 0; k < 4; ++k)
    if (a.key[k] != b.key[k]) return a.key[k] < b.key[k];
  if (a.cell != b.cell) return a.cell < b.cell;
  return a.local < b.local;
}

// Parity of the permutation sorting (p, q, r): +1 even, -1 odd. Rotations keep it, so two
// triangles on the same vertices face each other exactly when their parities differ.
int tri_sign(index_t p, index_t q, index_t r) {
  const int inversions = (p > q) + (p > r) + (q > r);
  return inversions % 2 == 0 ? 1 : -1;
}

std::array<index_t, 3> sorted3(index_t a, index_t b, index_t c) {
  std::array<index_t, 3> k = {a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

std::uint64_t pair_key(index_t a, index_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}

// A set of vertex pairs as one bit per hash (16 to 32 bits per pair): membership tests with
// no false negatives, built in parallel (an OR is order-free: the same bits at any thread count).
class PairFilter {
 public:
  template <class Fill>
  PairFilter(std::size_t count, Fill&& fill) {
    shift_ = 64 - 6;  // at least one word
    while ((std::size_t{1} << (64 - shift_)) < 16 * std::max<std::size_t>(count, 1)) --shift_;
    words_ = std::vector<std::atomic<std::uint64_t>>(std::size_t{1} << (64 - shift_ - 6));
    fill([&](std::uint64_t key) {
      const std::uint64_t h = hash(key);
      words_[h >> 6].fetch_or(std::uint64_t{1} << (h & 63), std::memory_order_relaxed);
    });
  }
  bool operator()(std::uint64_t key) const {
    const std::uint64_t h = hash(key);
    return (words_[h >> 6].load(std::memory_order_relaxed) >> (h & 63)) & 1;
  }

 private:
  std::uint64_t hash(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull) >> shift_; }
  int shift_;
  std::vector<std::atomic<std::uint64_t>> words_;
};

std::string pair_name(std::uint64_t k) {
  return std::to_string(k >> 32) + "-" + std::to_string(k & 0xffffffffu);
}

class FacePass {
 public:
  FacePass(const CellIndex& cells, const std::vector<std::uint8_t>& bad, Tallies& tallies, MeshCheckResult& result)
      : cells_(cells), bad_(bad), tallies_(tallies), result_(result) {}

  void run() {
    build_records();
    match();
    pair_quads_with_triangles();
    check_boundary_closure();
    check_diagonals();
  }

 private:
  // Vertex ids of a face in its outward cyclic order.
  std::array<index_t, 4> cyclic(const FaceRecord& r) const {
    std::size_t index = 0;
    const CellType type = cells_.type_of(r.cell, index);
    const auto v = cells_.verts(r.cell);
    const CellFace& f = cell_info(type).faces[r.local];
    std::array<index_t, 4> c = {kInvalid, kInvalid, kInvalid, kInvalid};
    for (int k = 0; k < f.size; ++k) c[k] = v[f.v[k]];
    return c;
  }
  std::string face_name(std::size_t rec) const {
    const FaceRecord& r = recs_[rec];
    const auto c = cyclic(r);
    std::string s = r.size == 3 ? "triangle " : "quad ";
    for (int k = 0; k < r.size; ++k) s += (k ? "-" : "") + std::to_string(c[k]);
    return s + " of " + cells_.name(r.cell);
  }
  void describe(Violation v, const std::string& text) {
    result_.violations[static_cast<std::size_t>(v)].first = text;
  }

  void build_records() {
    std::array<std::size_t, 5> begin{};
    for (std::size_t t = 0; t < 4; ++t) {
      const CellType type = kAllCellTypes[t];
      begin[t + 1] = begin[t] + cells_.mesh.num_cells(type) * cell_info(type).faces.size();
    }
    recs_.resize(begin[4]);
    for (std::size_t t = 0; t < 4; ++t) {
      const CellType type = kAllCellTypes[t];
      const auto faces = cell_info(type).faces;
      const std::size_t first_cell = cells_.begin[t];
      oneapi::tbb::parallel_for(std::size_t{0}, cells_.mesh.num_cells(type), [&, t](std::size_t i) {
        const std::size_t cell = first_cell + i;
        const auto v = cells_.verts(cell);
        for (std::size_t f = 0; f < faces.size(); ++f) {
          FaceRecord& r = recs_[begin[t] + i * faces.size() + f];
          r.cell = static_cast<std::uint32_t>(cell);
          r.local = static_cast<std::uint8_t>(f);
          r.key = {kInvalid, kInvalid, kInvalid, kInvalid};
          r.size = bad_[cell] ? 0 : faces[f].size;  // faces of malformed cells are left out
          if (bad_[cell]) continue;
          for (int k = 0; k < faces[f].size; ++k) r.key[k] = v[faces[f].v[k]];
          std::sort(r.key.begin(), r.key.begin() + faces[f].size);
        }
      });
    }
    oneapi::tbb::parallel_sort(recs_.begin(), recs_.end(), key_less);
    while (!recs_.empty() && recs_.back().size == 0) recs_.pop_back();  // padded keys sort last
  }

  bool face_each_other(std::size_t a, std::size_t b) const {
    const auto ca = cyclic(recs_[a]), cb = cyclic(recs_[b]);
    if (recs_[a].size == 3) return tri_sign(ca[0], ca[1], ca[2]) != tri_sign(cb[0], cb[1], cb[2]);
    // Quads: b must run through a's vertices backwards.
    int k = 0;
    while (cb[k] != ca[0]) ++k;
    for (int s = 1; s < 4; ++s)
      if (cb[(k + s) % 4] != ca[4 - s]) return false;
    return true;
  }

  void match() {
    for (std::size_t i = 0; i < recs_.size();) {
      std::size_t j = i + 1;
      while (j < recs_.size() && same_key(recs_[j].key, recs_[i].key)) ++j;
      const std::size_t n = j - i;
      if (n == 1) {
        (recs_[i].size == 3 ? open_tris_ : open_quads_).push_back(i);
      } else if (n == 2) {
        ++result_.interior_faces;
        if (!face_each_other(i, i + 1)) {
          Tally& t = tally(tallies_, Violation::FaceMismatch);
          if (!t.any())
            describe(Violation::FaceMismatch, face_name(i) + " and " + cells_.name(recs_[i + 1].cell) +
                                                  (recs_[i].size == 3 ? ": both on the same side"
                                                                      : ": on the same side or in crossed order"));
          t.hit(i);
        }
      } else {
        Tally& t = tally(tallies_, Violation::OverusedFace);
        if (!t.any()) describe(Violation::OverusedFace, face_name(i) + ": shared by " + std::to_string(n) + " cells");
        t.hit(i);
      }
      i = j;
    }
  }

  // The unmatched triangle with this vertex set, or kNoMatch.
  std::size_t find_open_tri(index_t a, index_t b, index_t c) const {
    const auto k3 = sorted3(a, b, c);
    const std::array<index_t, 4> key = {k3[0], k3[1], k3[2], kInvalid};
    auto it = std::lower_bound(open_tris_.begin(), open_tris_.end(), key,
                               [&](std::size_t r, const std::array<index_t, 4>& k) { return recs_[r].key < k; });
    return it != open_tris_.end() && same_key(recs_[*it].key, key) ? *it : kNoMatch;
  }

  void pair_quads_with_triangles() {
    // Per quad, in parallel: its two halves among the open triangles (0 = no pairing, 2 = the
    // halves exist but face the same way).
    struct Halves {
      std::size_t t0 = kNoMatch, t1 = kNoMatch;
      bool wrong_side = false;
      int diagonal = -1;
    };
    std::vector<Halves> halves(open_quads_.size());
    oneapi::tbb::parallel_for(std::size_t{0}, open_quads_.size(), [&](std::size_t q) {
      const auto c = cyclic(recs_[open_quads_[q]]);
      const int kHalves[2][2][3] = {{{0, 1, 2}, {0, 2, 3}}, {{0, 1, 3}, {1, 2, 3}}};
      for (int d = 0; d < 2; ++d) {
        const auto& h0 = kHalves[d][0];
        const auto& h1 = kHalves[d][1];
        const std::size_t t0 = find_open_tri(c[h0[0]], c[h0[1]], c[h0[2]]);
        const std::size_t t1 = find_open_tri(c[h1[0]], c[h1[1]], c[h1[2]]);
        if (t0 == kNoMatch || t1 == kNoMatch) continue;
        auto faces_half = [&](std::size_t t, const int* h) {
          const auto ct = cyclic(recs_[t]);
          return tri_sign(ct[0], ct[1], ct[2]) != tri_sign(c[h[0]], c[h[1]], c[h[2]]);
        };
        halves[q] = {t0, t1, !(faces_half(t0, h0) && faces_half(t1, h1)), d};
        break;
      }
    });
    claimed_.assign(recs_.size(), 0);
    realized_diag_.assign(recs_.size(), -1);
    for (std::size_t q = 0; q < open_quads_.size(); ++q) {
      const Halves& h = halves[q];
      if (h.t0 == kNoMatch) continue;
      if (h.wrong_side) {
        Tally& t = tally(tallies_, Violation::FaceMismatch);
        if (!t.any()) describe(Violation::FaceMismatch, face_name(open_quads_[q]) + ": its two triangles " +
                                                            "face the same way as the quad");
        t.hit(open_quads_[q]);
      }
      for (std::size_t tri : {h.t0, h.t1}) {
        if (claimed_[tri]) {
          Tally& t = tally(tallies_, Violation::UnmatchedQuadHalf);
          if (!t.any()) describe(Violation::UnmatchedQuadHalf, face_name(tri) + ": half of two quads, the other being " +
                                                                   face_name(open_quads_[q]));
          t.hit(open_quads_[q]);
        }
        claimed_[tri] = 1;
      }
      claimed_[open_quads_[q]] = 1;
      realized_diag_[open_quads_[q]] = static_cast<std::int8_t>(h.diagonal);
      ++result_.quad_triangle_pairs;
    }
  }

  void check_boundary_closure() {
    struct Edge {
      std::uint64_t pair;
      std::uint32_t face;
      std::uint8_t forward;
    };
    std::vector<std::size_t> boundary;
    for (const auto* list : {&open_tris_, &open_quads_})
      for (std::size_t r : *list)
        if (!claimed_[r]) boundary.push_back(r);
    std::sort(boundary.begin(), boundary.end());
    std::vector<Edge> edges;
    for (std::size_t r : boundary) {
      const auto c = cyclic(recs_[r]);
      const int n = recs_[r].size;
      (n == 3 ? result_.boundary_triangles : result_.boundary_quads)++;
      for (int k = 0; k < n; ++k) {
        const index_t u = c[k], v = c[(k + 1) % n];
        edges.push_back({pair_key(u, v), static_cast<std::uint32_t>(r), static_cast<std::uint8_t>(u < v)});
      }
    }
    oneapi::tbb::parallel_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
      if (a.pair != b.pair) return a.pair < b.pair;
      if (a.forward != b.forward) return a.forward < b.forward;
      return a.face < b.face;
    });
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i + 1;
      while (j < edges.size() && edges[j].pair == edges[i].pair) ++j;
      const bool closed = j - i == 2 && edges[i].forward != edges[i + 1].forward;
      if (!closed) {
        Tally& t = tally(tallies_, Violation::OpenBoundary);
        if (!t.any())
          describe(Violation::OpenBoundary,
                   "boundary edge " + pair_name(edges[i].pair) + " of " + face_name(edges[i].face) + ": " +
                       (j - i == 2 ? "both boundary faces run it the same way"
                                   : "on " + std::to_string(j - i) + " boundary faces instead of 2"));
        t.hit(i);
      }
      i = j;
    }
  }

  // Rules 2-4 of the compatibility test (docs 9.2) on the final cells. A quad against two
  // triangles has one diagonal in the mesh, the triangles' shared edge; a quad against a quad or
  // on the boundary has both in its surface.
  void check_diagonals() {
    struct Pair {
      std::uint64_t pair;
      std::uint32_t face;  // index into recs_
      std::uint8_t realized;  // diagonals only: is it an edge of the mesh's surface at this quad
    };
    std::vector<std::uint32_t> quads;
    for (std::size_t r = 0; r < recs_.size(); ++r)
      if (recs_[r].size == 4) quads.push_back(static_cast<std::uint32_t>(r));
    std::vector<Pair> diags(2 * quads.size()), quad_edges;
    oneapi::tbb::parallel_for(std::size_t{0}, quads.size(), [&](std::size_t q) {
      const std::uint32_t r = quads[q];
      const auto c = cyclic(recs_[r]);
      for (int d = 0; d < 2; ++d) {
        const bool realized = realized_diag_[r] < 0 || realized_diag_[r] == d;
        diags[2 * q + d] = {pair_key(c[d], c[d + 2]), r, static_cast<std::uint8_t>(realized)};
      }
    });
    auto by_pair = [](const Pair& a, const Pair& b) { return a.pair != b.pair ? a.pair < b.pair : a.face < b.face; };
    oneapi::tbb::parallel_sort(diags.begin(), diags.end(), by_pair);
    // Almost no edge is a quad's diagonal: a one-hash bit filter of the diagonals (no false
    // negatives, ~2% false positives: most diagonals are in two records) spares the binary
    // search of the others, and keeps the quads' edges to the few that can be one. Searching
    // all of them (~25 cache misses each in 18 M diagonals at 10 M tets) was most of the check.
    const PairFilter is_diag(diags.size(), [&](auto&& add) {
      oneapi::tbb::parallel_for(std::size_t{0}, diags.size(), [&](std::size_t i) { add(diags[i].pair); });
    });
    std::vector<std::uint8_t> maybe(quads.size());  // per quad: its edges that may be diagonals
    oneapi::tbb::parallel_for(std::size_t{0}, quads.size(), [&](std::size_t q) {
      const auto c = cyclic(recs_[quads[q]]);
      for (int k = 0; k < 4; ++k)
        if (is_diag(pair_key(c[k], c[(k + 1) % 4]))) maybe[q] |= static_cast<std::uint8_t>(1u << k);
    });
    for (std::size_t q = 0; q < quads.size(); ++q) {
      if (!maybe[q]) continue;
      const auto c = cyclic(recs_[quads[q]]);
      for (int k = 0; k < 4; ++k)
        if (maybe[q] >> k & 1) quad_edges.push_back({pair_key(c[k], c[(k + 1) % 4]), quads[q], 0});
    }
    oneapi::tbb::parallel_sort(quad_edges.begin(), quad_edges.end(), by_pair);
    auto range = [](const std::vector<Pair>& v, std::uint64_t key) {
      auto lo = std::lower_bound(v.begin(), v.end(), key, [](const Pair& p, std::uint64_t k) { return p.pair < k; });
      auto hi = lo;
      while (hi != v.end() && hi->pair == key) ++hi;
      return std::pair(lo, hi);
    };
    // Rules 3 and 4: quads of two cells sharing three vertices, or two that are opposite in one
    // of them. Either way the shared vertices include a diagonal of a quad, which the other quad
    // holds as an edge or as a diagonal.
    std::vector<std::uint32_t> contact(diags.size(), kInvalid);
    oneapi::tbb::parallel_for(std::size_t{0}, diags.size(), [&](std::size_t i) {
      const FaceRecord& q1 = recs_[diags[i].face];
      const std::uint64_t key = diags[i].pair;
      auto consider = [&](auto lo, auto hi) {
        for (auto it = lo; it != hi; ++it) {
          const FaceRecord& q2 = recs_[it->face];
          if (q2.cell == q1.cell || same_key(q2.key, q1.key)) continue;
          contact[i] = std::min(contact[i], it->face);
        }
      };
      // diags[i]'s own run of equal diagonals lies around it: no search.
      std::size_t lo = i, hi = i + 1;
      while (lo > 0 && diags[lo - 1].pair == key) --lo;
      while (hi < diags.size() && diags[hi].pair == key) ++hi;
      consider(diags.begin() + static_cast<std::ptrdiff_t>(lo), diags.begin() + static_cast<std::ptrdiff_t>(hi));
      if (!quad_edges.empty()) {
        const auto [elo, ehi] = range(quad_edges, key);
        consider(elo, ehi);
      }
    });
    for (std::size_t i = 0; i < diags.size(); ++i) {
      if (contact[i] == kInvalid) continue;
      Tally& t = tally(tallies_, Violation::CrossedQuads);
      if (!t.any())
        describe(Violation::CrossedQuads, face_name(diags[i].face) + " and " + face_name(contact[i]) +
                                              ": both hold " + pair_name(diags[i].pair) +
                                              ", a diagonal of the first");
      t.hit(i);
    }
    // Rule 2: an edge of a hex, prism or pyramid lying on another cell's quad diagonal.
    const std::size_t non_tets = cells_.begin[3];
    std::vector<std::uint32_t> hits(non_tets, kInvalid);
    oneapi::tbb::parallel_for(std::size_t{0}, non_tets, [&](std::size_t cell) {
      if (bad_[cell]) return;
      std::size_t index = 0;
      const CellType type = cells_.type_of(cell, index);
      const auto v = cells_.verts(cell);
      for (const auto& e : cell_info(type).edges) {
        const std::uint64_t key = pair_key(v[e[0]], v[e[1]]);
        if (!is_diag(key)) continue;
        const auto [lo, hi] = range(diags, key);
        for (auto it = lo; it != hi; ++it)
          if (it->realized && recs_[it->face].cell != cell) {
            hits[cell] = static_cast<std::uint32_t>(it - diags.begin());
            return;
          }
      }
    });
    for (std::size_t cell = 0; cell < non_tets; ++cell) {
      if (hits[cell] == kInvalid) continue;
      Tally& t = tally(tallies_, Violation::EdgeOnDiagonal);
      const Pair& d = diags[hits[cell]];
      if (!t.any())
        describe(Violation::EdgeOnDiagonal, "edge " + pair_name(d.pair) + " of " + cells_.name(cell) +
                                                " is a diagonal of " + face_name(d.face));
      t.hit(cell);
    }
  }

  const CellIndex& cells_;
  const std::vector<std::uint8_t>& bad_;
  Tallies& tallies_;
  MeshCheckResult& result_;
  std::vector<FaceRecord> recs_;
  std::vector<std::size_t> open_tris_, open_quads_;  // unmatched faces, ascending
  std::vector<std::uint8_t> claimed_;                // per record: paired as quad + two halves
  std::vector<std::int8_t> realized_diag_;           // per record: 0 (c0-c2) or 1 (c1-c3) if paired, else -1
};

}  // namespace

void check_faces(const CellIndex& cells, const std::vector<std::uint8_t>& bad_cell, Tallies& tallies,
                 MeshCheckResult& result) {
  FacePass(cells, bad_cell, tallies, result).run();
}

}  // namespace hexflow::kernels::detail
