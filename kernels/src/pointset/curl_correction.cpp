#include "hexflow/kernels/pointset/curl_correction.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_scan.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/kernels/sparse/cgls.h"

namespace hexflow::kernels {

namespace {

using Range = oneapi::tbb::blocked_range<std::size_t>;

// One boundary row: (g_e + c_e)[axis] = 0.
struct BoundaryRow {
  EdgeId edge;
  std::uint8_t axis;
};

// A cube rotation as a signed permutation: (R v)[d] = sign[d] v[perm[d]].
struct SignedPermutation {
  std::array<std::uint8_t, 3> perm;
  std::array<double, 3> sign;
};

SignedPermutation signed_permutation(CubeRotation r) {
  SignedPermutation t{};
  for (int d = 0; d < 3; ++d) t.perm[d] = r.perm()[d], t.sign[d] = r.sign()[d];
  return t;
}

// The solver works on W^1/2 A with W = 1/3 on closure rows (three unit entries) and 1 on
// boundary rows (one): every row of unit norm. That changes neither the solutions of A c = b
// nor the minimum-norm one, only the norm CGLS minimises the residual in (and stops in).
const double kClosureScale = 1 / std::sqrt(3.0);

// The entries of (W^1/2 A)^T per incidence, as signed "permutations" of the row's three
// values, so that the transpose product has no branch: 0..23 R^T (role jk), then +I (role ij),
// -I (role ik), all scaled by kClosureScale, and e_d y[0] for a boundary row constraining axis d.
constexpr std::uint8_t kPlus = CubeRotation::kCount, kMinus = kPlus + 1, kBoundary = kMinus + 1;

const std::array<SignedPermutation, kBoundary + 3>& transpose_ops() {
  static const auto table = [] {
    std::array<SignedPermutation, kBoundary + 3> t{};
    for (int i = 0; i < CubeRotation::kCount; ++i) t[i] = signed_permutation(CubeRotation::from_index(i).inverse());
    t[kPlus] = {{0, 1, 2}, {1, 1, 1}};
    t[kMinus] = {{0, 1, 2}, {-1, -1, -1}};
    for (int i = 0; i <= kMinus; ++i)
      for (double& v : t[i].sign) v *= kClosureScale;
    for (int d = 0; d < 3; ++d) {
      t[kBoundary + d] = {{0, 0, 0}, {0, 0, 0}};
      t[kBoundary + d].sign[d] = 1;
    }
    return t;
  }();
  return table;
}

const std::array<SignedPermutation, CubeRotation::kCount>& rotations() {
  static const auto table = [] {
    std::array<SignedPermutation, CubeRotation::kCount> t{};
    for (int i = 0; i < CubeRotation::kCount; ++i) t[i] = signed_permutation(CubeRotation::from_index(i));
    return t;
  }();
  return table;
}

// The constraint matrix A, matrix-free, in its own numbering: columns (3 per edge) in Morton
// order of the edge midpoints, closure rows (3 per FF-regular triangle) in the order a sweep of
// the columns first meets them, then one row per boundary row. Each product is a gather of neighbour values; in the
// mesh's numbering those reads miss the cache almost every time (measured: 2/3 of the solve's
// cycles waited on two loads), along a space-filling curve they mostly hit.
class ConstraintMatrix {
 public:
  ConstraintMatrix(std::span<const Vec3> points, const MeshEdges& edges, const MeshTriangles& tris,
                   const std::vector<TriId>& regular, const std::vector<BoundaryRow>& boundary,
                   const EdgeTransport& transport)
      : num_edges_(edges.edges.size()), num_tris_(regular.size()) {
    const MortonCoder code(bounding_box(points));
    number_columns(code, points, edges);
    number_rows(tris, regular, transport);
    boundary_.resize(boundary.size());
    for (std::size_t b = 0; b < boundary.size(); ++b)
      boundary_[b] = {static_cast<EdgeId>(col_of_edge_[boundary[b].edge]), boundary[b].axis};
    build_incidence();
  }

  std::size_t rows() const { return 3 * num_tris_ + boundary_.size(); }
  std::size_t cols() const { return 3 * num_edges_; }
  std::size_t closure_rows() const { return 3 * num_tris_; }
  std::size_t boundary_rows() const { return boundary_.size(); }
  // Column block of mesh edge e.
  std::size_t column(EdgeId e) const { return col_of_edge_[e]; }

  // y = A x with the closure rows scaled by closure_scale (in double, stored as T); returns
  // y . y, summed per fixed block of rows in block order (bitwise identical at any thread
  // count): CGLS's |A p|^2 without a pass more.
  template <class T>
  double apply_norm(std::span<const T> x, std::span<T> y, double closure_scale) const {
    const auto& rot = rotations();
    const std::size_t nblk = (num_tris_ + kTriBlock - 1) / kTriBlock;
    partial_.resize(nblk + 1);
    oneapi::tbb::parallel_for(Range(0, nblk, 1), [&](const Range& rb) {
      for (std::size_t blk = rb.begin(); blk != rb.end(); ++blk) {
        double acc = 0;
        const std::size_t last = std::min(num_tris_, (blk + 1) * kTriBlock);
        for (std::size_t k = blk * kTriBlock; k != last; ++k) {
          const T* x0 = &x[3 * std::size_t{tri_cols_[k][0]}];
          const T* x1 = &x[3 * std::size_t{tri_cols_[k][1]}];
          const T* x2 = &x[3 * std::size_t{tri_cols_[k][2]}];
          const SignedPermutation& r = rot[tri_rot_[k]];
          for (int d = 0; d < 3; ++d) {
            const double v = closure_scale * (double{x0[d]} + r.sign[d] * double{x1[r.perm[d]]} - double{x2[d]});
            y[3 * k + d] = static_cast<T>(v);
            acc += v * v;
          }
        }
        partial_[blk] = acc;
      }
    });
    const std::size_t base = closure_rows();
    double acc = 0;  // the boundary rows: few, summed in one sequential pass
    for (std::size_t b = 0; b < boundary_.size(); ++b) {
      y[base + b] = x[3 * boundary_[b].edge + boundary_[b].axis];
      acc += double{y[base + b]} * double{y[base + b]};
    }
    partial_[nblk] = acc;
    double sum = 0;
    for (double v : partial_) sum += v;
    return sum;
  }

  // out = (W^1/2 A)^T y for the column blocks [first, last): a gather per block over its
  // incidences, in a fixed order (deterministic), summed in double.
  template <class T>
  void apply_scaled_transpose(std::size_t first, std::size_t last, std::span<const T> y, double* out) const {
    const auto& ops = transpose_ops();
    for (std::size_t e = first; e != last; ++e) {
      double acc[3] = {0, 0, 0};
      for (std::size_t k = ptr_[e]; k != ptr_[e + 1]; ++k) {
        const T* yt = &y[row_[k]];
        const SignedPermutation& t = ops[op_[k]];
        for (int d = 0; d < 3; ++d) acc[d] += t.sign[d] * double{yt[t.perm[d]]};
      }
      for (int d = 0; d < 3; ++d) out[3 * (e - first) + d] = acc[d];
    }
  }

 private:
  void number_columns(const MortonCoder& code, std::span<const Vec3> points, const MeshEdges& edges) {
    std::vector<std::uint64_t> key(num_edges_);
    oneapi::tbb::parallel_for(Range(0, num_edges_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e)
        key[e] = code(0.5 * (points[edges.edges[e][0]] + points[edges.edges[e][1]]));
    });
    col_of_edge_ = rank_by_key(key);
  }

  // Triangles in the order the column sweep of A^T first reaches them (columns in Morton
  // order): its gathers then read rows numbered just before, and A's gathers per triangle read
  // columns near the one that numbered it. (Morton order of the centroids left the A^T gather
  // waiting on memory half of its time: a triangle's three edges reach it far apart.)
  void number_rows(const MeshTriangles& tris, const std::vector<TriId>& regular, const EdgeTransport& transport) {
    std::vector<std::uint64_t> pairs(3 * num_tris_);
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k)
        for (std::size_t role = 0; role < 3; ++role)
          pairs[3 * k + role] = (std::uint64_t{col_of_edge_[tris.edges[regular[k]][role]]} << 32) | k;
    });
    oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // unique keys: deterministic
    std::vector<index_t> order;
    order.reserve(num_tris_);
    std::vector<std::uint8_t> seen(num_tris_, 0);
    for (std::uint64_t pr : pairs) {
      const std::size_t k = pr & 0xffffffffu;
      if (!seen[k]) seen[k] = 1, order.push_back(static_cast<index_t>(k));
    }
    tri_cols_.resize(num_tris_);
    tri_rot_.resize(num_tris_);
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const auto& e = tris.edges[regular[order[k]]];
        for (int role = 0; role < 3; ++role) tri_cols_[k][role] = col_of_edge_[e[role]];
        tri_rot_[k] = transport.rotation[e[0]].id;
      }
    });
  }

  // Incidences (column, entry) sorted by column then entry; entry = 3 k + role for closure rows
  // (role 0: ij, 1: jk, 2: ik) and closure_rows() + b for boundary row b.
  void build_incidence() {
    const std::size_t nc = closure_rows();
    std::vector<std::uint64_t> pairs(nc + boundary_.size());
    oneapi::tbb::parallel_for(Range(0, num_tris_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k)
        for (std::size_t role = 0; role < 3; ++role)
          pairs[3 * k + role] = (std::uint64_t{tri_cols_[k][role]} << 32) | (3 * k + role);
    });
    oneapi::tbb::parallel_for(Range(0, boundary_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t b = rr.begin(); b != rr.end(); ++b)
        pairs[nc + b] = (std::uint64_t{boundary_[b].edge} << 32) | (nc + b);
    });
    oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // keys are unique: deterministic
    row_.resize(pairs.size());
    op_.resize(pairs.size());
    oneapi::tbb::parallel_for(Range(0, pairs.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const std::size_t entry = pairs[k] & 0xffffffffu;
        if (entry >= nc) {
          row_[k] = static_cast<std::uint32_t>(entry);
          op_[k] = static_cast<std::uint8_t>(kBoundary + boundary_[entry - nc].axis);
          continue;
        }
        row_[k] = static_cast<std::uint32_t>(entry - entry % 3);  // the triangle's first row
        switch (entry % 3) {
          case 0: op_[k] = kPlus; break;
          case 1: op_[k] = tri_rot_[entry / 3]; break;
          default: op_[k] = kMinus; break;
        }
      }
    });
    ptr_.assign(num_edges_ + 1, 0);
    oneapi::tbb::parallel_for(Range(0, num_edges_ + 1, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e)
        ptr_[e] = static_cast<std::size_t>(
            std::lower_bound(pairs.begin(), pairs.end(), std::uint64_t{e} << 32) - pairs.begin());
    });
  }

  std::size_t num_edges_, num_tris_;
  std::vector<index_t> col_of_edge_;
  std::vector<std::array<index_t, 3>> tri_cols_;  // column blocks of roles ij, jk, ik
  std::vector<std::uint8_t> tri_rot_;             // R_ij of role ij's edge
  std::vector<BoundaryRow> boundary_;             // edge = column block
  std::vector<std::size_t> ptr_;
  std::vector<std::uint32_t> row_;  // first row of the incidence
  std::vector<std::uint8_t> op_;    // index into transpose_ops()
  static constexpr std::size_t kTriBlock = 1024;  // triangles per partial sum of apply_norm
  mutable std::vector<double> partial_;
};

// W^1/2 A for CGLS, on vectors of T. Its two gathers are what the solve waits on; single
// precision halves the bytes they pull. The sums are in double either way.
template <class T>
class ScaledConstraints final : public LeastSquaresOperatorOf<T> {
 public:
  explicit ScaledConstraints(const ConstraintMatrix& a) : a_(a) {}
  std::size_t rows() const override { return a_.rows(); }
  std::size_t cols() const override { return a_.cols(); }
  std::size_t block() const override { return 3; }
  double apply(std::span<const T> x, std::span<T> y) const override { return a_.apply_norm<T>(x, y, kClosureScale); }
  void apply_double(std::span<const double> x, std::span<double> y) const override {
    a_.apply_norm<double>(x, y, kClosureScale);
  }
  void apply_transpose(std::size_t first, std::size_t last, std::span<const T> y, double* out) const override {
    a_.apply_scaled_transpose<T>(first / 3, last / 3, y, out);
  }

 private:
  const ConstraintMatrix& a_;
};

// Float directions are used down to this tolerance: below it the float recurrences drift often
// enough that CGLS's restarts would cost more than the halved memory traffic saves.
constexpr double kFloatDirectionsTolerance = 1e-5;

std::vector<TriId> regular_triangles(const std::vector<std::uint8_t>& ff_singular) {
  std::vector<TriId> out;
  for (std::size_t t = 0; t < ff_singular.size(); ++t)
    if (!ff_singular[t]) out.push_back(static_cast<TriId>(t));
  return out;
}

// One row (g_e + c_e)[d] = 0 per boundary edge e and frame axis d that follows the normal of
// an adjacent boundary face. This is the simplified form of (g + c) . (B_i^-1 + R_ij B_j^-1) n
// = 0 (algorithms.md §4.1): with the exact vector, the two faces of a smooth edge give two
// slightly different directions that jointly pin the tangential part too (an ill-conditioned,
// wrong constraint); with the axis, they agree, and a sharp edge gets its two axes.
std::vector<BoundaryRow> boundary_rows(std::span<const Vec3> points, const MeshEdges& edges, const MeshTriangles& tris,
                                       const FrameInput& frames, const EdgeTransport& transport,
                                       double aligned_cos) {
  std::vector<std::uint8_t> axes(edges.edges.size(), 0);
  for (std::size_t t = 0; t < tris.verts.size(); ++t) {
    if (!tris.border[t]) continue;
    const auto& v = tris.verts[t];
    const Vec3 n = (points[v[1]] - points[v[0]]).cross(points[v[2]] - points[v[0]]);
    if (!(n.norm() > 0)) continue;  // a zero-area face has no normal to follow
    const Vec3 nu = n.normalized();
    for (EdgeId e : tris.edges[t]) {
      const auto [i, j] = edges.edges[e];
      const Vec3 w = frames.rotation[i].transpose() * nu / frames.size[i] +
                     transport.rotation[e].apply(Vec3(frames.rotation[j].transpose() * nu / frames.size[j]));
      Eigen::Index d = 0;
      const double top = w.cwiseAbs().maxCoeff(&d);
      if (top > aligned_cos * w.norm()) axes[e] |= static_cast<std::uint8_t>(1u << d);
    }
  }
  std::vector<BoundaryRow> rows;
  for (std::size_t e = 0; e < axes.size(); ++e)
    for (std::uint8_t d = 0; d < 3; ++d)
      if (axes[e] >> d & 1) rows.push_back({static_cast<EdgeId>(e), d});
  return rows;
}

}  // namespace

CurlCorrectionResult compute_curl_correction(std::span<const Vec3> points, const MeshEdges& edges,
                                             const MeshTriangles& tris, const FrameInput& frames,
                                             const EdgeTransport& transport,
                                             const std::vector<std::uint8_t>& ff_singular,
                                             const CurlCorrectionParams& params) {
  HEXFLOW_ASSERT(ff_singular.size() == tris.verts.size());
  CurlCorrectionResult result;
  const std::size_t ne = edges.edges.size();
  result.correction.assign(ne, Vec3::Zero());
  if (!(params.gamma > 0)) {
    result.converged = true;
    return result;
  }
  const std::vector<TriId> regular = regular_triangles(ff_singular);
  const ConstraintMatrix a(points, edges, tris, regular,
                           boundary_rows(points, edges, tris, frames, transport, params.aligned_cos), transport);
  result.closure_rows = a.closure_rows();
  result.boundary_rows = a.boundary_rows();

  std::vector<double> g(3 * ne), ag(a.rows()), c(3 * ne);
  oneapi::tbb::parallel_for(Range(0, ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e)
      for (int d = 0; d < 3; ++d) g[3 * a.column(static_cast<EdgeId>(e)) + d] = transport.gradient[e][d];
  });
  // ag = W^1/2 A g: the residuals below are in the norm the solve stops in (rows of unit norm);
  // curl_before is the plain |A g|.
  const double ag_norm = std::sqrt(a.apply_norm<double>(g, ag, kClosureScale));
  result.curl_before = std::sqrt(deterministic_sum(a.rows(), 0.0, [&](std::size_t k) {
    return (k < a.closure_rows() ? 3.0 : 1.0) * ag[k] * ag[k];
  }));
  // A field closed up to rounding needs no correction; solving for the rounding noise alone
  // would only amplify it in the null space of A^T A.
  if (ag_norm <= 1e-12 * std::sqrt(dot(g, g))) {
    result.converged = true;
    return result;
  }
  // W^1/2 A c = -W^1/2 A g, minimum-norm c (ag becomes the right-hand side, then scratch).
  oneapi::tbb::parallel_for(Range(0, a.rows(), kGrainCheap), [&](const Range& rr) {
    for (std::size_t k = rr.begin(); k != rr.end(); ++k) ag[k] = -ag[k];
  });
  const PcgParams cg{params.tolerance, params.max_iterations};
  const PcgResult solve = params.tolerance >= kFloatDirectionsTolerance
                              ? solve_cgls(ScaledConstraints<float>(a), ag, c, cg)
                              : solve_cgls(ScaledConstraints<double>(a), ag, c, cg);
  result.iterations = solve.iterations;
  result.converged = solve.converged;

  std::vector<double> gc(3 * ne);
  auto relative_residual = [&] {
    oneapi::tbb::parallel_for(Range(0, 3 * ne, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) gc[k] = g[k] + c[k];
    });
    return std::sqrt(a.apply_norm<double>(gc, ag, kClosureScale)) / ag_norm;
  };
  result.residual_solved = relative_residual();
  if (!(result.residual_solved < 1)) {  // the solve failed to improve anything: keep g as it is
    result.converged = false;
    return result;
  }

  // The gamma clamp: |c_ij| <= gamma |g_ij|.
  std::vector<std::uint8_t> clamped(ne, 0);
  oneapi::tbb::parallel_for(Range(0, ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e) {
      const std::size_t col = a.column(static_cast<EdgeId>(e));
      Vec3 ce(c[3 * col], c[3 * col + 1], c[3 * col + 2]);
      const double limit = params.gamma * transport.gradient[e].norm();
      const double norm = ce.norm();
      if (norm > limit) {
        ce *= limit / norm;
        clamped[e] = 1;
        for (int d = 0; d < 3; ++d) c[3 * col + d] = ce[d];
      }
      result.correction[e] = ce;
    }
  });
  result.clamped_edges = deterministic_sum(ne, std::size_t{0}, [&](std::size_t e) { return std::size_t{clamped[e]}; });
  result.residual_clamped = relative_residual();
  return result;
}

void apply_curl_correction(EdgeTransport& transport, const CurlCorrectionResult& correction) {
  HEXFLOW_ASSERT(correction.correction.size() == transport.gradient.size());
  oneapi::tbb::parallel_for(Range(0, transport.gradient.size(), kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e) transport.gradient[e] += correction.correction[e];
  });
}

}  // namespace hexflow::kernels
