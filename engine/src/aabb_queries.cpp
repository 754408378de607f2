#include "hexflow/engine/aabb_queries.h"

#include <algorithm>
#include <numeric>

#include "hexflow/engine/errors.h"

namespace hexflow {

namespace {
// Nearest point of p on segment [a,b] as the parameter in [0,1] (0 for a degenerate segment).
double segment_parameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return 0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

// Fallback for zero-area triangles: the nearest point over the three edges.
TrianglePoint closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3* v[3] = {&a, &b, &c};
  static constexpr TriFeature kEdge[3] = {TriFeature::Edge01, TriFeature::Edge12, TriFeature::Edge20};
  static constexpr TriFeature kVertex[3] = {TriFeature::Vertex0, TriFeature::Vertex1, TriFeature::Vertex2};
  TrianglePoint best{a, TriFeature::Vertex0};
  double best_d = std::numeric_limits<double>::infinity();
  for (int e = 0; e < 3; ++e) {
    const Vec3& s = *v[e];
    const Vec3& t = *v[(e + 1) % 3];
    const double u = segment_parameter(p, s, t);
    const Vec3 q = s + u * (t - s);
    const double d = (p - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = {q, u <= 0 ? kVertex[e] : u >= 1 ? kVertex[(e + 1) % 3] : kEdge[e]};
    }
  }
  return best;
}
}  // namespace

// Voronoi-region walk over the triangle's corners, edges and face (Ericson, Real-Time Collision
// Detection, 5.1.5), keeping which region answered.
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, TriFeature::Vertex0};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, TriFeature::Vertex1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return {a + (d1 / (d1 - d3)) * ab, TriFeature::Edge01};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, TriFeature::Vertex2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return {a + (d2 / (d2 - d6)) * ac, TriFeature::Edge20};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0 && (d4 - d3) + (d5 - d6) > 0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), TriFeature::Edge12};
  const double denom = va + vb + vc;
  if (!(denom > 0)) return closest_on_edges(p, a, b, c);
  return {a + ab * (vb / denom) + ac * (vc / denom), TriFeature::Face};
}

double squared_distance(const BoundingBox& box, const Vec3& p) {
  const Vec3 d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.squaredNorm();
}

TriangleBvh::TriangleBvh(std::span<const Vec3> points, std::span<const Tri> tris) {
  const std::size_t n = tris.size();
  if (n == 0) return;
  HEXFLOW_ASSERT(n < std::numeric_limits<std::uint32_t>::max() / 2);
  std::vector<BoundingBox> boxes(n);
  std::vector<Vec3> centre(n);
  for (std::size_t t = 0; t < n; ++t) {
    for (index_t v : tris[t]) {
      HEXFLOW_ASSERT(v < points.size());
      boxes[t].extend(points[v]);
    }
    centre[t] = 0.5 * (boxes[t].min + boxes[t].max);
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), index_t{0});
  nodes_.reserve(2 * n / kLeafSize + 2);
  nodes_.push_back({});
  // Iterative build; the median split breaks ties by triangle id, so the tree is a function
  // of the input alone.
  struct Job {
    std::uint32_t node, first, count;
  };
  std::vector<Job> jobs = {{0, 0, static_cast<std::uint32_t>(n)}};
  while (!jobs.empty()) {
    const Job j = jobs.back();
    jobs.pop_back();
    BoundingBox box, cbox;
    for (std::uint32_t k = j.first; k < j.first + j.count; ++k) {
      box.extend(boxes[order_[k]]);
      cbox.extend(centre[order_[k]]);
    }
    nodes_[j.node].box = box;
    if (j.count <= kLeafSize) {
      nodes_[j.node].first = j.first;
      nodes_[j.node].count = j.count;
      continue;
    }
    int axis = 0;
    const Vec3 ext = cbox.extent();
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    const std::uint32_t half = j.count / 2;
    auto begin = order_.begin() + std::ptrdiff_t(j.first);
    std::nth_element(begin, begin + std::ptrdiff_t(half), begin + std::ptrdiff_t(j.count), [&](index_t a, index_t b) {
      return centre[a][axis] < centre[b][axis] || (centre[a][axis] == centre[b][axis] && a < b);
    });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[j.node].first = left;
    nodes_[j.node].count = 0;
    jobs.push_back({left, j.first, half});
    jobs.push_back({left + 1, j.first + half, j.count - half});
  }
  corners_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Tri& t = tris[order_[k]];
    corners_[k] = {points[t[0]], points[t[1]], points[t[2]]};
  }
}

const BoundingBox& TriangleBvh::bounds() const {
  static const BoundingBox kEmpty;
  return nodes_.empty() ? kEmpty : nodes_[0].box;
}

ClosestPoint TriangleBvh::closest_point(const Vec3& p, double max_sq_dist) const {
  ClosestPoint best;
  best.sq_dist = max_sq_dist;
  if (nodes_.empty()) return best;
  // Depth-first, nearer child first; a subtree is skipped when its box is no closer than the
  // best answer so far. The tree is balanced (median split), so 64 levels are never reached.
  std::uint32_t stack[128];
  double stack_d[128];
  std::size_t top = 0;
  stack[top] = 0;
  stack_d[top++] = squared_distance(nodes_[0].box, p);
  std::size_t best_slot = order_.size();
  while (top) {
    --top;
    if (!(stack_d[top] < best.sq_dist)) continue;
    const Node& n = nodes_[stack[top]];
    if (n.count) {
      for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
        const auto& c = corners_[k];
        const TrianglePoint q = closest_point_on_triangle(p, c[0], c[1], c[2]);
        const double d = (p - q.point).squaredNorm();
        if (d < best.sq_dist) {
          best.sq_dist = d;
          best.point = q.point;
          best.feature = q.feature;
          best_slot = k;
        }
      }
    } else {
      const double dl = squared_distance(nodes_[n.first].box, p);
      const double dr = squared_distance(nodes_[n.first + 1].box, p);
      HEXFLOW_ASSERT(top + 2 <= 128);
      // Push the farther child first so that the nearer one is searched first.
      if (dl <= dr) {
        stack[top] = n.first + 1, stack_d[top++] = dr;
        stack[top] = n.first, stack_d[top++] = dl;
      } else {
        stack[top] = n.first, stack_d[top++] = dl;
        stack[top] = n.first + 1, stack_d[top++] = dr;
      }
    }
  }
  if (best_slot != order_.size()) best.tri = order_[best_slot];
  return best;
}

}  // namespace hexflow
