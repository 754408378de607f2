#include "hexflow/engine/surface_split.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <optional>
#include <queue>
#include <unordered_map>
#include <vector>

#include "detail/edge_keys.h"

namespace hexflow {

namespace {
using detail::edge_key;
using detail::edge_key_hi;
using detail::edge_key_lo;

// Two triangles are one plane for a flip where each apex is within this x |ab| of the other's
// plane: the midpoints' rounding (1e-16) passes, any real crease (a 24-gon's 15 degrees) does not.
constexpr double kCoplanar = 1e-10;
// A flip must leave triangles of at least this x |cd|^2 area (no new slivers).
constexpr double kMinArea = 1e-6;

struct Entry {
  double length;
  std::uint64_t key;
  // Longest first; equal lengths by key, so the order never depends on the hash map.
  bool operator<(const Entry& o) const { return length != o.length ? length < o.length : key > o.key; }
};

class Splitter {
 public:
  Splitter(const TriSurface& s, double max_edge, std::size_t max_triangles)
      : s_(s), max_edge_(max_edge), max_triangles_(max_triangles) {}

  bool build() {
    tris_of_.reserve(3 * s_.tris.size() / 2);
    for (std::size_t t = 0; t < s_.tris.size(); ++t)
      for (int k = 0; k < 3; ++k)
        if (!add(edge_key(s_.tris[t][k], s_.tris[t][(k + 1) % 3]), static_cast<index_t>(t))) return false;
    for (const auto& [key, two] : tris_of_)
      if (two[1] == kInvalid) return false;  // a border edge
    return true;
  }

  // Splits the longest edge above max_edge at its midpoint, then restores the planar Delaunay
  // property around the new vertex by flips, until no edge is above max_edge; false past
  // max_triangles. Bisection alone keeps a CAD strip's 5-degree angles and puts points a few
  // hundredths of the strip's width from its sides (a diagonal split over and over), which made
  // TetGen's quality refinement run for minutes; the flips take such a diagonal out first.
  bool refine() {
    std::priority_queue<Entry> queue;
    auto push_if_long = [&](std::uint64_t key) {
      const double l = length(key);
      if (l > max_edge_) queue.push({l, key});
    };
    const std::vector<std::uint64_t> keys = sorted_keys();
    if (std::none_of(keys.begin(), keys.end(), [&](std::uint64_t k) { return length(k) > max_edge_; }))
      return true;  // nothing to split: the input as it is
    std::deque<std::uint64_t> flips(keys.begin(), keys.end());
    settle(flips, [](std::uint64_t) {});
    for (std::uint64_t key : sorted_keys()) push_if_long(key);
    while (!queue.empty()) {
      const Entry e = queue.top();
      queue.pop();
      if (!tris_of_.contains(e.key)) continue;  // split or flipped away
      if (s_.tris.size() + 2 > max_triangles_) return false;
      const Split sp = split(e.key);
      for (std::uint64_t k : sp.spokes) push_if_long(k);
      for (std::uint64_t k : sp.link) flips.push_back(k);
      settle(flips, push_if_long);
    }
    return true;
  }

  TriSurface take() { return std::move(s_); }

 private:
  double length(std::uint64_t key) const { return (s_.points[edge_key_lo(key)] - s_.points[edge_key_hi(key)]).norm(); }

  std::vector<std::uint64_t> sorted_keys() const {
    std::vector<std::uint64_t> keys;
    keys.reserve(tris_of_.size());
    for (const auto& [key, two] : tris_of_) keys.push_back(key);
    std::sort(keys.begin(), keys.end());  // the work order never depends on the hash map
    return keys;
  }

  // Lawson's flips from the queued edges; every edge a flip makes goes to `made`.
  template <class F>
  void settle(std::deque<std::uint64_t>& flips, F&& made) {
    std::size_t budget = 64 * s_.tris.size() + 1024;  // Lawson's flips end; this bounds a rounding loop
    while (!flips.empty() && budget != 0) {
      --budget;
      const std::uint64_t key = flips.front();
      flips.pop_front();
      if (!tris_of_.contains(key)) continue;
      if (const auto flip = flip_if_better(key)) {
        made(flip->made);
        for (std::uint64_t k : flip->outer) flips.push_back(k);
      }
    }
    flips.clear();
  }

  // Adds t to the edge's triangles; false where it has two already.
  bool add(std::uint64_t key, index_t t) {
    auto& two = tris_of_.try_emplace(key, std::array<index_t, 2>{kInvalid, kInvalid}).first->second;
    if (two[0] == kInvalid) two[0] = t;
    else if (two[1] == kInvalid) two[1] = t;
    else return false;
    return true;
  }
  void retarget(index_t a, index_t b, index_t from, index_t to) {
    auto& two = tris_of_.at(edge_key(a, b));
    (two[0] == from ? two[0] : two[1]) = to;
  }
  // The triangle's vertices rotated so that its edge `key` runs from [0] to [1].
  Tri rotated(index_t t, std::uint64_t key) const {
    Tri tri = s_.tris[t];
    while (edge_key(tri[0], tri[1]) != key) tri = {tri[1], tri[2], tri[0]};
    return tri;
  }

  struct Split {
    std::array<std::uint64_t, 4> spokes;  // the edges at the new vertex
    std::array<std::uint64_t, 4> link;    // the edges of its triangles opposite it
  };
  // Splits edge ab at its midpoint m: (p, q, r) -> (p, m, r), (m, q, r) on both sides.
  Split split(std::uint64_t key) {
    const std::array<index_t, 2> two = tris_of_.at(key);
    tris_of_.erase(key);
    const index_t a = edge_key_lo(key), b = edge_key_hi(key);
    const auto m = static_cast<index_t>(s_.points.size());
    s_.points.push_back(0.5 * (s_.points[a] + s_.points[b]));
    Split out{{edge_key(a, m), edge_key(m, b), 0, 0}, {}};
    for (std::size_t side = 0; side < 2; ++side) {
      const index_t t = two[side];
      const auto [p, q, r] = rotated(t, key);
      const auto fresh = static_cast<index_t>(s_.tris.size());
      s_.tris[t] = {p, m, r};
      s_.tris.push_back({m, q, r});
      retarget(q, r, t, fresh);
      add(edge_key(p, m), t);
      add(edge_key(m, q), fresh);
      tris_of_[edge_key(m, r)] = {t, fresh};
      out.spokes[2 + side] = edge_key(m, r);
      out.link[2 * side] = edge_key(p, r);
      out.link[2 * side + 1] = edge_key(q, r);
    }
    return out;
  }

  struct Flip {
    std::uint64_t made;                  // cd
    std::array<std::uint64_t, 4> outer;  // the quad's sides
  };
  // Flips ab -> cd (t1 = a b c, t2 = b a d) where both lie in one plane, the angles at c and d
  // sum above pi, and the new triangles are proper.
  std::optional<Flip> flip_if_better(std::uint64_t key) {
    const std::array<index_t, 2> two = tris_of_.at(key);
    const auto [a, b, c] = rotated(two[0], key);
    const Tri o = rotated(two[1], key);
    const index_t d = o[2];
    if (o[0] != b || o[1] != a || c == d || tris_of_.contains(edge_key(c, d))) return std::nullopt;
    const Vec3 &pa = s_.points[a], &pb = s_.points[b], &pc = s_.points[c], &pd = s_.points[d];
    const Vec3 n1 = (pb - pa).cross(pc - pa), n2 = (pa - pb).cross(pd - pb);
    const double ab = (pb - pa).norm();
    if (!(std::abs(n1.normalized().dot(pd - pa)) <= kCoplanar * ab &&
          std::abs(n2.normalized().dot(pc - pa)) <= kCoplanar * ab))
      return std::nullopt;
    // Cotangents of the angles at c and d: their sum is negative where the angles exceed pi.
    const double cot_c = (pa - pc).dot(pb - pc) / n1.norm();
    const double cot_d = (pa - pd).dot(pb - pd) / n2.norm();
    if (!(cot_c + cot_d < -1e-9)) return std::nullopt;  // cocircular (a grid's squares) stays
    const Vec3 m1 = (pd - pa).cross(pc - pa), m2 = (pc - pb).cross(pd - pb);  // a d c, b c d
    const Vec3 n = (n1 + n2).normalized();
    const double floor = kMinArea * (pd - pc).squaredNorm();
    if (!(m1.dot(n) > floor && m2.dot(n) > floor)) return std::nullopt;
    const index_t t1 = two[0], t2 = two[1];
    tris_of_.erase(key);
    s_.tris[t1] = {a, d, c};
    s_.tris[t2] = {b, c, d};
    retarget(b, c, t1, t2);  // bc moved from t1 to t2
    retarget(a, d, t2, t1);  // ad moved from t2 to t1
    tris_of_[edge_key(c, d)] = {t1, t2};
    return Flip{edge_key(c, d), {edge_key(a, c), edge_key(c, b), edge_key(b, d), edge_key(d, a)}};
  }

  TriSurface s_;
  double max_edge_;
  std::size_t max_triangles_;
  std::unordered_map<std::uint64_t, std::array<index_t, 2>> tris_of_;  // edge -> its two triangles
};
}  // namespace

std::optional<TriSurface> split_long_edges(const TriSurface& surface, double max_edge, std::size_t max_triangles) {
  if (!(max_edge > 0)) return surface;
  Splitter sp(surface, max_edge, max_triangles);
  if (!sp.build() || !sp.refine()) return std::nullopt;
  return sp.take();
}

}  // namespace hexflow
