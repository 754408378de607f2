// Labelled template matching (docs Sec. 8.4): from every tet, for every template and each of the
// ways to label the tet with the root's corners (24, less those a symmetry of the template
// relates: Template::root_labellings), walk the template's arcs through facet
// adjacency while extending an injective corner map; then validate, merge face slivers, score.
#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include "detail/quality.h"
#include "morton_copy.h"
#include "hexflow/engine/bits.h"
#include "hexflow/engine/progress.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/kernels/recombine/recombine.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::kernels {

namespace {

constexpr std::size_t kMatchGrain = 1024;  // tets per chunk (the sort makes the result independent of them)

// A reflection of each cell (a symmetry of negative determinant), to turn a mirrored match into
// a positively oriented corner order.
constexpr std::uint8_t kMirrorHex[8] = {1, 0, 3, 2, 5, 4, 7, 6};
constexpr std::uint8_t kMirrorPrism[8] = {0, 2, 1, 3, 5, 4, 6, 7};
constexpr std::uint8_t kMirrorPyramid[8] = {0, 3, 2, 1, 4, 5, 6, 7};
const std::uint8_t* mirror_of(CellType type) {
  return type == CellType::Hex ? kMirrorHex : type == CellType::Prism ? kMirrorPrism : kMirrorPyramid;
}

// Per corner of a cell (the pyramid's apex excepted: it has four edges), the corner and its three
// edge neighbours in right-handed order in the ideal cell: the tets whose positive volume makes
// the cell valid at that corner. Derived from the edge tables so they cannot disagree with them.
struct CornerTets {
  std::array<std::array<std::uint8_t, 4>, 8> t{};
  int n = 0;
};

CornerTets derive_corner_tets(CellType type) {
  CornerTets out;
  const auto ideal = ideal_corners(type);
  auto P = [&](int k) { return Vec3(ideal[k][0], ideal[k][1], ideal[k][2]); };
  for (int c = 0; c < num_corners(type); ++c) {
    std::array<std::uint8_t, 4> t{static_cast<std::uint8_t>(c), 0, 0, 0};
    int nb = 0;
    for (const auto& e : cell_info(type).edges) {
      const int other = e[0] == c ? e[1] : e[1] == c ? e[0] : -1;
      if (other >= 0 && nb < 3) t[static_cast<std::size_t>(1 + nb)] = static_cast<std::uint8_t>(other);
      nb += other >= 0 ? 1 : 0;
    }
    if (nb != 3) continue;
    if ((P(t[1]) - P(c)).dot((P(t[2]) - P(c)).cross(P(t[3]) - P(c))) < 0) std::swap(t[2], t[3]);
    out.t[static_cast<std::size_t>(out.n++)] = t;
  }
  return out;
}

const CornerTets& corner_tets(CellType type) {
  static const std::array<CornerTets, 4> tables = {CornerTets{}, derive_corner_tets(CellType::Hex),
                                                   derive_corner_tets(CellType::Prism), derive_corner_tets(CellType::Pyramid)};
  return tables[static_cast<std::size_t>(type)];
}

int local_index(const Tet& t, index_t v) {
  for (int k = 0; k < 4; ++k)
    if (t[static_cast<std::size_t>(k)] == v) return k;
  return -1;
}

// A quad corner the walk tests once its last label is known: (corner, its two face neighbours)
// and, where the three lie in the step's new tet, that tet's fourth label (else kNotInTet), so that
// the tet's precomputed corner mask answers instead of the geometry.
constexpr std::uint8_t kNotInTet = 0xff;
struct StepCorner {
  std::array<std::uint8_t, 3> c;
  std::uint8_t fourth;
};

// The template quad face that a final quad face of a match is (the mirror permutes faces), and
// whether the template's diagonal of it is, in the final face, v0-v2 (0) or v1-v3 (1).
struct FaceOfTemplate {
  std::uint8_t quad;
  std::uint8_t diagonal;
};

// A template as the matcher runs it: per root labelling the root-corner bits it needs, per step
// its corners.
struct Active {
  std::uint8_t tid;
  const Template* tp;
  std::vector<std::uint16_t> need;
  std::vector<std::vector<StepCorner>> step_corners;
  // Per root labelling, its walk's tree steps out of the root (the BFS's first, up to 4) as one
  // word to test against RootNeighbours::steps: per root facet f crossed, in bits 16f..16f+15,
  // the bits of that neighbour's corner mask (in the root's numbering) its corners need, plus
  // kStepValid and, where the tet reached is in a root role (canonical-root test), kStepAbove;
  // and per pair of steps whether their apices are one label or two (kApexPair), as injectivity
  // and the labels reached demand. They are tested for all labellings at once before any walk,
  // exactly as the walk tests them: a labelling passes iff (steps ^ want) & care is 0.
  std::vector<std::uint64_t> step_want, step_care;
  // Per orientation of the match (kept, mirrored) and final quad face: FaceOfTemplate.
  std::array<std::array<FaceOfTemplate, 6>, 2> faces{};
};

// The root's four neighbours (across its facets; kInvalid on the border), their apices, and their
// corner masks renumbered by the root: across facet lf the neighbour's vertices are the root's
// with the apex in place lf, so a bit 4a+d of that mask speaks of root places a and d. Every
// labelling of every template starts its walk with these neighbours, and most walks end there:
// testing those steps' corners for all labellings at once costs a few bit operations.
// `steps` packs per facet f, in bits 16f..16f+15, that mask, kStepValid when the neighbour exists
// and kStepAbove when its id is above the root's, and in the bits left free (a corner mask never
// sets bits 4a+a: 0, 5, 10, 15) whether two neighbours have the same apex: kApexPair.
constexpr std::uint64_t kStepValid = 1u << 0, kStepAbove = 1u << 5;
constexpr std::uint64_t kApexPair(std::size_t f, std::size_t g) {
  if (g < f) std::swap(f, g);
  // (f, f+1) in bit 10 of group f, (3, 0) in bit 10 of group 3, (0, 2) and (1, 3) in bit 15.
  const std::size_t group = g == f + 1 ? f : g == f + 3 ? 3 : f;
  return std::uint64_t{1} << (16 * group + (g == f + 2 ? 15 : 10));
}
struct RootNeighbours {
  std::array<TetId, 4> tet;
  std::array<index_t, 4> apex;
  std::uint64_t steps;
};

struct Matcher {
  const TetMesh& mesh;
  const TetAdjacency& adj;
  const RecombineParams& params;
  double max_dev;  // radians
  double cos_bound;   // sin(max_dev) plus slack: see corner_plausible
  double cos_bound2;  // its square
  std::vector<std::uint16_t> masks{};  // per tet, tet_corner_mask

  // Quad corners whose labels are all known (the root's before the walk, then each step's), against
  // the angle bound that finish() applies to every quad corner: a labelling with a corner off by
  // more cannot match, so its walk stops there. |angle - 90 deg| > max_dev <=> |cos| >
  // sin(max_dev); the slack keeps this on the safe side of finish()'s acos (it only drops what
  // finish() would reject; the mirror finish() may apply maps quad corners to quad corners).
  bool corner_plausible(index_t a, index_t b, index_t c) const {
    // Squared, without the square roots: the slack in cos_bound dwarfs the rounding difference,
    // as long as the fourth powers of the edges stay normal doubles (edges above ~1e-77).
    const Vec3& p = mesh.points[a];
    const Vec3 u = mesh.points[b] - p, v = mesh.points[c] - p;
    const double uu = u.squaredNorm(), vv = v.squaredNorm(), uv = u.dot(v);
    if (uu == 0 || vv == 0) return false;  // finish() counts a degenerate corner as the worst
    const double uuvv = uu * vv;
    if (!(uuvv >= std::numeric_limits<double>::min())) return !(std::abs(uv) > cos_bound * (std::sqrt(uu) * std::sqrt(vv)));
    return !(uv * uv > cos_bound2 * uuvv);
  }
  bool corners_plausible(const std::vector<StepCorner>& corners, const std::array<index_t, 8>& phi, TetId b) const {
    if (!(max_dev < std::numbers::pi / 2)) return true;
    for (const StepCorner& sc : corners) {
      if (sc.fourth != kNotInTet) {
        const Tet& bt = mesh.tets[b];
        const int a = local_index(bt, phi[sc.c[0]]), d = local_index(bt, phi[sc.fourth]);
        if (!((masks[b] >> (4 * a + d)) & 1u)) return false;
      } else if (!corner_plausible(phi[sc.c[0]], phi[sc.c[1]], phi[sc.c[2]])) {
        return false;
      }
    }
    return true;
  }
  // The 12 corners of one tet (vertex a between the two vertices other than d) that pass the
  // test above: bit 4a+d. A root's corners are tested once here instead of once per labelling
  // and template (they were half of the matching time).
  std::uint16_t tet_corner_mask(const Tet& t) const {
    if (!(max_dev < std::numbers::pi / 2)) return 0xffff;
    std::uint16_t m = 0;
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 4; ++d) {
        if (d == a) continue;
        int o[2], k = 0;
        for (int x = 0; x < 4; ++x)
          if (x != a && x != d) o[k++] = x;
        if (corner_plausible(t[static_cast<std::size_t>(a)], t[static_cast<std::size_t>(o[0])], t[static_cast<std::size_t>(o[1])]))
          m = static_cast<std::uint16_t>(m | (1u << (4 * a + d)));
      }
    return m;
  }

  // The tet across facet `lf` of `t`, or kInvalid on the border or a non-manifold facet.
  TetId across(TetId t, int lf, index_t* apex) const {
    const FacetId f = adj.opposite[facet_of(t, static_cast<unsigned>(lf))];
    if (f == kBorder || f == kNonManifold) return kInvalid;
    const TetId n = tet_of(f);
    *apex = mesh.tets[n][local_of(f)];
    return n;
  }

  RootNeighbours neighbours(TetId t) const {
    RootNeighbours r{};
    const Tet& rt = mesh.tets[t];
    r.steps = 0;
    for (std::size_t lf = 0; lf < 4; ++lf) {
      r.apex[lf] = kInvalid;
      r.tet[lf] = across(t, static_cast<int>(lf), &r.apex[lf]);
      if (r.tet[lf] == kInvalid) continue;
      const Tet& bt = mesh.tets[r.tet[lf]];
      std::array<int, 4> place{};  // root place -> the neighbour's local index
      for (std::size_t i = 0; i < 4; ++i) place[i] = local_index(bt, i == lf ? r.apex[lf] : rt[i]);
      // The neighbour across a facet holds its three vertices and the apex (the adjacency's
      // contract); a violation would make the masks below answer for the wrong corners.
      HEXFLOW_ASSERT(std::find(place.begin(), place.end(), -1) == place.end());
      const std::uint16_t bm = masks[r.tet[lf]];
      std::uint64_t word = kStepValid | (r.tet[lf] > t ? kStepAbove : 0);
      for (int a = 0; a < 4; ++a)
        for (int d = 0; d < 4; ++d)
          if (a != d && ((bm >> (4 * place[static_cast<std::size_t>(a)] + place[static_cast<std::size_t>(d)])) & 1u))
            word |= std::uint64_t{1} << (4 * a + d);
      r.steps |= word << (16 * lf);
    }
    for (std::size_t f = 0; f < 4; ++f)
      for (std::size_t g = f + 1; g < 4; ++g)
        if (r.tet[f] != kInvalid && r.tet[g] != kInvalid && r.apex[f] == r.apex[g]) r.steps |= kApexPair(f, g);
    return r;
  }

  void from_root(const Active& act, TetId root, const RootNeighbours& rn, std::vector<Candidate>& out) const {
    const Template& tp = *act.tp;
    const std::uint16_t root_mask = masks[root];
    const Tet& rt = mesh.tets[root];
    const std::size_t n = tp.rep.tets.size();
    const int nc = num_corners(tp.type);
    // The labellings whose root corners and steps out of the root pass (the walk below makes the
    // same tests again): a corner far from 90 degrees, the border, a neighbour in a root role
    // smaller than the root. Branch-free: most labellings of most roots fail here.
    HEXFLOW_ASSERT(tp.root_labellings.size() <= 32);
    std::uint32_t pass = 0;
    for (std::size_t li = 0; li < tp.root_labellings.size(); ++li) {
      const bool ok = (root_mask & act.need[li]) == act.need[li] && ((rn.steps ^ act.step_want[li]) & act.step_care[li]) == 0;
      pass |= static_cast<std::uint32_t>(ok) << li;
    }
    for (; pass != 0; pass &= pass - 1) {
      const auto li = static_cast<std::size_t>(std::countr_zero(pass));
      const LabelTet& perm = tp.root_labellings[li];
      std::array<index_t, 8> phi;
      phi.fill(kInvalid);
      std::array<TetId, 7> node{};
      node[0] = root;
      for (int k = 0; k < 4; ++k) phi[tp.rep.tets[0][static_cast<std::size_t>(k)]] = rt[perm[static_cast<std::size_t>(k)]];
      std::uint32_t glued = 0;  // bitfield over node facets 4*i+lf: set when the facet is inside H
      bool ok = true;
      for (std::size_t si = 0; si < tp.steps.size(); ++si) {
        const WalkStep& s = tp.steps[si];
        const TetId a = node[s.from];
        const int lf = local_index(mesh.tets[a], phi[s.opposite]);
        index_t apex = kInvalid;
        TetId b = kInvalid;
        if (s.from == 0 && lf >= 0) {
          b = rn.tet[static_cast<std::size_t>(lf)];
          apex = rn.apex[static_cast<std::size_t>(lf)];
        } else if (lf >= 0) {
          b = across(a, lf, &apex);
        }
        if (b == kInvalid) { ok = false; break; }
        if (s.tree) {
          if (std::find(node.begin(), node.begin() + s.to, b) != node.begin() + s.to) { ok = false; break; }
          // Canonical root: the primitive is found from its smallest tet in a root role.
          if (tp.root_orbit[s.to] && b < root) { ok = false; break; }
          if (phi[s.apex] == kInvalid) {
            // Injectivity: a new label must reach a vertex not yet in the image of phi.
            if (std::find(phi.begin(), phi.end(), apex) != phi.end()) { ok = false; break; }
            phi[s.apex] = apex;
            if (!corners_plausible(act.step_corners[si], phi, b)) { ok = false; break; }
          } else if (phi[s.apex] != apex) { ok = false; break; }
          node[s.to] = b;
        } else if (node[s.to] != b) { ok = false; break; }
        glued |= 1u << (4 * s.from + lf);
        glued |= 1u << (4 * s.to + local_index(mesh.tets[b], phi[s.apex]));
      }
      if (!ok) continue;
      // Every template arc is a glued facet pair, so H's free facets are exactly the boundary
      // triangles of the reference cell: 12 for the hex, 8 for the prism, 6 for the pyramid.
      const std::uint32_t all = (1u << (4 * n)) - 1;  // n <= 7 tets: 28 bits
      const int free_facets = popcount32(all & ~glued);
      if (free_facets != static_cast<int>(4 * n - 2 * tp.steps.size())) continue;
      Candidate c;
      if (finish(act, phi, node, nc, c)) out.push_back(c);
    }
  }

  bool finish(const Active& act, const std::array<index_t, 8>& phi, const std::array<TetId, 7>& node, int nc,
              Candidate& c) const {
    const Template& tp = *act.tp;
    const std::uint8_t tid = act.tid;
    const auto& P = mesh.points;
    const std::size_t n = tp.rep.tets.size();
    // Orientation: the regular template tets must all keep, or all flip, their ideal sign.
    int sign = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (tp.flat[i]) continue;
      const LabelTet& t = tp.rep.tets[i];
      const int s = orient3d(P[phi[t[0]]], P[phi[t[1]]], P[phi[t[2]]], P[phi[t[3]]]);
      if (s == 0 || (sign != 0 && s != sign)) return false;
      sign = s;
    }
    const std::uint8_t* mirror = mirror_of(tp.type);
    c.corners.fill(kInvalid);
    for (int k = 0; k < nc; ++k) c.corners[static_cast<std::size_t>(k)] = phi[sign > 0 ? k : mirror[k]];  // (Active::faces)
    // With an injective phi the tets' free facets are exactly the cell's boundary triangles; what
    // is left to check is the geometry: the corner order must enclose a positive volume close to
    // the tets' (a folded or badly warped cell fails this, the ideal-sign test above may not).
    double vol_tets = 0;
    for (std::size_t i = 0; i < n; ++i) vol_tets += mesh.volume(node[i]);
    const double vol_cell = cell_volume(tp.type, P, std::span<const index_t>(c.corners.data(), static_cast<std::size_t>(nc)));
    const double scale = std::abs(vol_tets) + std::abs(vol_cell);
    if (!(vol_tets > 0) || std::abs(vol_tets - vol_cell) > 0.05 * scale) return false;
    // Every corner must be positive (exactly), as the mesh check demands. The decomposition's
    // tets do not cover all corner tets: a prism twisted about its axis keeps its 3 tets and its
    // volume positive with a corner inverted, and loose angle bounds (--max-angle 60) let it in.
    const CornerTets& ct = corner_tets(tp.type);
    for (int k = 0; k < ct.n; ++k) {
      const auto& t = ct.t[static_cast<std::size_t>(k)];
      if (orient3d(P[c.corners[t[0]]], P[c.corners[t[1]]], P[c.corners[t[2]]], P[c.corners[t[3]]]) <= 0) return false;
    }
    c.type = tp.type;
    c.template_id = tid;
    c.num_tets = static_cast<std::uint8_t>(n);
    c.tets.fill(kInvalid);
    std::copy(node.begin(), node.begin() + static_cast<std::ptrdiff_t>(n), c.tets.begin());
    std::sort(c.tets.begin(), c.tets.begin() + static_cast<std::ptrdiff_t>(n));
    c.slivers.fill(kInvalid);
    c.diagonals.fill(0);
    c.error = 0;
    const auto qf = quad_faces(tp.type);
    for (std::size_t q = 0; q < qf.size(); ++q) {
      const auto& v = qf[q];
      std::array<index_t, 4> w{};
      for (int k = 0; k < 4; ++k) w[static_cast<std::size_t>(k)] = c.corners[v[static_cast<std::size_t>(k)]];
      const std::array<double, 4> angles = detail::quad_corner_angles(P[w[0]], P[w[1]], P[w[2]], P[w[3]]);
      if (detail::max_corner_deviation(angles) > max_dev) return false;
      const FaceOfTemplate& ft = act.faces[sign > 0 ? 0 : 1][q];
      const std::size_t tq = ft.quad;
      const int tdiag = ft.diagonal;
      // A quad folded along its diagonal by more than the angle threshold is no hex face: this
      // drops the folded 5-tet "hex" around the sliver of a 7-tet decomposition (docs Sec. 8.3).
      const double bend = detail::quad_bend(P[w[0]], P[w[1]], P[w[2]], P[w[3]], tdiag);
      if (bend > max_dev) return false;
      c.diagonals[q] = static_cast<std::uint8_t>(1u << tdiag);
      int final_diag = tdiag;
      // What lies outside the two halves of the face (kInvalid: the border of the mesh).
      std::array<TetId, 2> outside{};
      for (int h = 0; h < 2; ++h) {
        const QuadHalf& half = tp.quads[tq][static_cast<std::size_t>(h)];
        index_t apex = kInvalid;
        outside[static_cast<std::size_t>(h)] =
            across(node[half.node], local_index(mesh.tets[node[half.node]], phi[half.opposite]), &apex);
      }
      const TetId s = outside[0];
      if (params.merge_slivers && s != kInvalid && s == outside[1]) {
        // MergeSlivers: one tet outside H glued on both halves, spanning exactly the 4 corners.
        const Tet& st = mesh.tets[s];
        if (std::all_of(st.begin(), st.end(), [&](index_t x) { return std::find(w.begin(), w.end(), x) != w.end(); })) {
          c.slivers[q] = s;
          c.diagonals[q] = 3;
          final_diag = 1 - tdiag;  // once merged, the face shows the sliver's other diagonal
          for (int lf = 0, k = 0; lf < 4; ++lf) {  // the sliver's two far facets
            index_t apex = kInvalid;
            const TetId far = across(s, lf, &apex);
            if (far != kInvalid && std::find(node.begin(), node.begin() + static_cast<std::ptrdiff_t>(n), far) !=
                                       node.begin() + static_cast<std::ptrdiff_t>(n))
              continue;
            if (k < 2) outside[static_cast<std::size_t>(k++)] = far;
          }
        }
      }
      // A face half on the border and half inside would leave the border with a triangle that is
      // no cell's face: the boundary of the result would not be closed.
      if ((outside[0] == kInvalid) != (outside[1] == kInvalid)) return false;
      c.error += detail::quad_error(angles, final_diag == tdiag ? bend : detail::quad_bend(P[w[0]], P[w[1]], P[w[2]], P[w[3]], final_diag));
    }
    if (tp.type == CellType::Hex && !(hex_scaled_jacobian(P, c.corners) > params.min_scaled_jacobian)) return false;
    return true;
  }
};

// The place in the mesh root tet of one of the root's labels under a root labelling.
int root_place(const Template& tp, const LabelTet& perm, std::uint8_t label) {
  const LabelTet& r = tp.rep.tets[0];
  const auto k = static_cast<std::size_t>(std::find(r.begin(), r.end(), label) - r.begin());
  HEXFLOW_ASSERT(k < 4);
  return perm[k];
}

// Per root labelling of `tp`, the bits of Matcher::tet_corner_mask that its root corners need.
std::vector<std::uint16_t> root_corner_needs(const Template& tp) {
  std::vector<std::uint16_t> need;
  for (const LabelTet& perm : tp.root_labellings) {
    auto local = [&](std::uint8_t label) { return root_place(tp, perm, label); };
    std::uint16_t m = 0;
    for (const auto& c : tp.root_corners) {
      const int a = local(c[0]), b = local(c[1]), d = 6 - a - b - local(c[2]);
      m = static_cast<std::uint16_t>(m | (1u << (4 * a + d)));
    }
    need.push_back(m);
  }
  return need;
}

// Active::step_want and step_care of `tp`, whose steps' corners are `plans`.
void root_step_needs(const Template& tp, const std::vector<std::vector<StepCorner>>& plans, Active& act) {
  std::size_t num_root_steps = 0;
  while (num_root_steps < tp.steps.size() && tp.steps[num_root_steps].from == 0 && tp.steps[num_root_steps].tree)
    ++num_root_steps;
  HEXFLOW_ASSERT(num_root_steps >= 1 && num_root_steps <= 4);
  const LabelTet& r = tp.rep.tets[0];
  for (const LabelTet& perm : tp.root_labellings) {
    std::uint64_t word = 0, want_pairs = 0, care_pairs = 0;
    std::array<std::uint8_t, 4> facet{};
    for (std::size_t j = 0; j < num_root_steps; ++j) {
      const WalkStep& st = tp.steps[j];
      const auto opp = static_cast<std::size_t>(std::find(r.begin(), r.end(), st.opposite) - r.begin());
      const std::uint8_t lf = perm[opp];
      // A label's root place: the apex takes the place of the crossed facet's opposite vertex.
      auto place = [&](std::uint8_t label) { return label == st.apex ? static_cast<int>(lf) : root_place(tp, perm, label); };
      std::uint64_t m = kStepValid | (tp.root_orbit[st.to] != 0 ? kStepAbove : 0);
      for (const StepCorner& sc : plans[j])
        if (sc.fourth != kNotInTet) m |= std::uint64_t{1} << (4 * place(sc.c[0]) + place(sc.fourth));
      word |= m << (16 * lf);
      facet[j] = lf;
      // The apex reached is a label of no earlier tet but those of earlier root steps (a
      // neighbour across a facet never holds the root's fourth vertex): one label, one vertex.
      for (std::size_t k = 0; k < j; ++k) {
        HEXFLOW_ASSERT(facet[k] != lf);
        care_pairs |= kApexPair(facet[k], lf);
        if (tp.steps[k].apex == st.apex) want_pairs |= kApexPair(facet[k], lf);
      }
    }
    act.step_want.push_back(word | want_pairs);
    act.step_care.push_back(word | care_pairs);
  }
}

// Active::faces of `tp`: final corner k of a match is label k, or mirror[k] when the match
// is mirrored (finish()).
std::array<std::array<FaceOfTemplate, 6>, 2> faces_of_template(const Template& tp) {
  std::array<std::array<FaceOfTemplate, 6>, 2> out{};
  const std::uint8_t* mirror = mirror_of(tp.type);
  const auto qf = quad_faces(tp.type);
  for (int side = 0; side < 2; ++side) {
    auto label = [&](std::uint8_t k) { return side == 0 ? k : mirror[k]; };
    for (std::size_t q = 0; q < qf.size(); ++q) {
      const auto& v = qf[q];
      std::size_t tq = qf.size();
      for (std::size_t r = 0; r < qf.size(); ++r) {
        int hits = 0;
        for (int k = 0; k < 4; ++k)
          for (int j = 0; j < 4; ++j) hits += label(v[static_cast<std::size_t>(k)]) == qf[r][static_cast<std::size_t>(j)] ? 1 : 0;
        if (hits == 4) tq = r;
      }
      HEXFLOW_ASSERT(tq < qf.size());
      const auto& u = qf[tq];
      const std::uint8_t d0 = tp.rep.diagonal[tq] == 0 ? u[0] : u[1];
      const bool v0v2 = label(v[0]) == d0 || label(v[2]) == d0;
      out[static_cast<std::size_t>(side)][q] = {static_cast<std::uint8_t>(tq), static_cast<std::uint8_t>(v0v2 ? 0 : 1)};
    }
  }
  return out;
}

// Per step of `tp`, its corners, with the fourth label where the step's new tet holds the corner.
std::vector<std::vector<StepCorner>> step_corner_plans(const Template& tp) {
  std::vector<std::vector<StepCorner>> plans(tp.steps.size());
  for (std::size_t si = 0; si < tp.steps.size(); ++si) {
    const LabelTet& t = tp.rep.tets[tp.steps[si].to];
    for (const auto& c : tp.step_corners[si]) {
      StepCorner sc{c, kNotInTet};
      const auto in_t = [&](std::uint8_t l) { return std::find(t.begin(), t.end(), l) != t.end(); };
      if (in_t(c[0]) && in_t(c[1]) && in_t(c[2]))
        for (std::uint8_t l : t)
          if (l != c[0] && l != c[1] && l != c[2]) sc.fourth = l;
      plans[si].push_back(sc);
    }
  }
  return plans;
}

bool same_primitive(const Candidate& a, const Candidate& b) { return a.type == b.type && a.tets == b.tets; }

// Sorting key of deduplication: the primitive, then the best of its labellings.
bool dedup_less(const Candidate& a, const Candidate& b) {
  if (a.type != b.type) return a.type < b.type;
  if (a.tets != b.tets) return a.tets < b.tets;
  if (a.error != b.error) return a.error < b.error;
  return a.corners < b.corners;
}

}  // namespace


bool precedes(const Candidate& a, const Candidate& b) {
  // Type order hex < prism < pyramid (CellType numbers them 1, 2, 3). Then the error ascending:
  // Q(H) sums squared deviations, so the best-shaped candidate has the smallest value and must
  // be taken first. The tet tuple breaks ties, so this is a strict total order.
  if (a.type != b.type) return a.type < b.type;
  if (a.error != b.error) return a.error < b.error;
  return a.tets < b.tets;
}

CandidateList match_candidates(const TetMesh& mesh, const TetAdjacency& adj, const RecombineParams& params) {
  HEXFLOW_ASSERT(adj.opposite.size() == 4 * mesh.tets.size());
  const double max_dev = params.max_angle_deviation_deg * std::numbers::pi / 180.0;
  const double cos_bound = std::sin(max_dev) + 1e-9;
  // The matching runs on a Morton-numbered copy (1 M tets of TetGen's numbering: 15% faster);
  // its candidates are put back into the caller's numbering before anything compares them. A
  // mesh numbered so already (the pipeline's T') is read as it is: the copy would equal it.
  const bool ordered = is_morton_ordered(mesh);
  detail::MortonCopy copy = ordered ? detail::MortonCopy{} : detail::morton_copy(mesh, adj);
  const TetMesh& mm = ordered ? mesh : copy.mesh;
  Matcher m{mm, ordered ? adj : copy.adj, params, max_dev, cos_bound, cos_bound * cos_bound};
  m.masks.resize(mm.tets.size());
  oneapi::tbb::parallel_for(std::size_t{0}, mm.tets.size(), [&](std::size_t t) { m.masks[t] = m.tet_corner_mask(mm.tets[t]); });
  auto to_input = [&](Candidate& c) {
    if (ordered) return;
    for (int k = 0; k < num_corners(c.type); ++k) c.corners[static_cast<std::size_t>(k)] = copy.input_vertex[c.corners[static_cast<std::size_t>(k)]];
    for (int i = 0; i < c.num_tets; ++i) c.tets[static_cast<std::size_t>(i)] = copy.input_tet[c.tets[static_cast<std::size_t>(i)]];
    std::sort(c.tets.begin(), c.tets.begin() + c.num_tets);
    for (TetId& t : c.slivers)
      if (t != kInvalid) t = copy.input_tet[t];
  };
  std::vector<Active> active;
  auto enable = [&](CellType t, bool on) {
    if (!on) return;
    const auto& ts = templates(t);
    for (std::size_t i = 0; i < ts.size(); ++i) {
      Active a{static_cast<std::uint8_t>(i), &ts[i], root_corner_needs(ts[i]), step_corner_plans(ts[i]), {}, {}};
      root_step_needs(ts[i], a.step_corners, a);
      a.faces = faces_of_template(ts[i]);
      active.push_back(std::move(a));
    }
  };
  enable(CellType::Hex, params.hexes);
  enable(CellType::Prism, params.prisms);
  enable(CellType::Pyramid, params.pyramids);
  const std::size_t nt = mesh.tets.size();
  const std::size_t chunks = (nt + kMatchGrain - 1) / kMatchGrain;
  std::vector<std::vector<Candidate>> per_chunk(chunks);
  std::vector<std::array<std::size_t, 4>> at(chunks + 1);  // per chunk, then where its keys of each type start
  // Per thread, reused from chunk to chunk: one root's matches, and the chunk's, which then get
  // storage of their exact size (grown by doubling, it would touch twice the memory: fresh pages
  // cost more than the copy).
  struct Buffers {
    std::vector<Candidate> root, chunk;
  };
  oneapi::tbb::enumerable_thread_specific<Buffers> buffers;
  oneapi::tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ci) {
    progress_tick();  // thread-safe hook: lets a front end show that matching goes on
    Buffers& buf = buffers.local();
    std::vector<Candidate>& out = buf.chunk;
    std::vector<Candidate>& local = buf.root;
    out.clear();
    const std::size_t end = std::min(nt, (ci + 1) * kMatchGrain);
    for (std::size_t t = ci * kMatchGrain; t < end; ++t) {
      local.clear();
      const RootNeighbours rn = m.neighbours(static_cast<TetId>(t));
      for (const Active& a : active) m.from_root(a, static_cast<TetId>(t), rn, local);
      // A primitive is found once per root automorphism: keep one copy per root already here.
      std::sort(local.begin(), local.end(), dedup_less);
      local.erase(std::unique(local.begin(), local.end(), same_primitive), local.end());
      for (Candidate& c : local) to_input(c);
      out.insert(out.end(), local.begin(), local.end());
    }
    per_chunk[ci].assign(out.begin(), out.end());
    for (const Candidate& c : out) ++at[ci + 1][static_cast<std::size_t>(c.type)];
  });
  // The copy's memory goes before the sort's (at 10 M tets: ~400 MB of ~6 GB).
  copy = detail::MortonCopy{};
  std::vector<std::uint16_t>().swap(m.masks);
  // No copy of a primitive is left: all its matches start from its canonical root (the smallest
  // tet in a root role, the same tets for every labelling, as these differ by the template's
  // automorphisms), and that root's own list was deduplicated above (tested: every template in
  // every symmetry gives one candidate, and TetGen meshes give no repeated tet set). So one sort
  // by the total order precedes() is all that is left: it is strict, so the result does not
  // depend on the order the chunks are read in. The sort moves 16-B keys, not 104-B candidates,
  // one range per cell type (the first key of precedes()), then gathers the candidates.
  struct Key {
    double error;
    const Candidate* c;
  };
  std::array<std::size_t, 4> total{};
  for (std::size_t ty = 0; ty < 4; ++ty) {
    std::size_t sum = 0;
    for (std::size_t ci = 0; ci <= chunks; ++ci) {
      sum += at[ci][ty];
      at[ci][ty] = sum;
    }
    total[ty] = sum;
  }
  std::array<std::size_t, 5> type_begin{};
  for (std::size_t ty = 0; ty < 4; ++ty) type_begin[ty + 1] = type_begin[ty] + total[ty];
  std::vector<Key> keys(type_begin[4]);
  oneapi::tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ci) {
    std::array<std::size_t, 4> next{};
    for (std::size_t ty = 0; ty < 4; ++ty) next[ty] = type_begin[ty] + at[ci][ty];
    for (const Candidate& c : per_chunk[ci]) keys[next[static_cast<std::size_t>(c.type)]++] = {c.error, &c};
  });
  for (std::size_t ty = 0; ty < 4; ++ty)
    oneapi::tbb::parallel_sort(keys.begin() + static_cast<std::ptrdiff_t>(type_begin[ty]),
                               keys.begin() + static_cast<std::ptrdiff_t>(type_begin[ty + 1]), [](const Key& x, const Key& y) {
                                 if (x.error != y.error) return x.error < y.error;
                                 return x.c->tets < y.c->tets;
                               });
  CandidateList all(keys.size());
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, keys.size(), kGrainCheap),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i) all[i] = *keys[i].c;
                            });
  return all;
}

}  // namespace hexflow::kernels
