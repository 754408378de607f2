#include "hexflow/kernels/pointset/curl_correction.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_scan.h>
#include <oneapi/tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

namespace {

using Range = oneapi::tbb::blocked_range<std::size_t>;

// One boundary row: (g_e + c_e)[axis] = 0.
struct BoundaryRow {
  EdgeId edge;
  std::uint8_t axis;
};

// The constraint matrix A, matrix-free: rows 3 r .. 3 r + 2 close regular triangle r,
// then one row per boundary row.
class ConstraintMatrix {
 public:
  ConstraintMatrix(const MeshTriangles& tris, const std::vector<TriId>& regular, std::vector<BoundaryRow> boundary,
                   const EdgeTransport& transport, std::size_t num_edges)
      : tris_(tris), regular_(regular), boundary_(std::move(boundary)), r_(transport.rotation), num_edges_(num_edges) {
    build_incidence();
  }

  std::size_t rows() const { return 3 * regular_.size() + boundary_.size(); }
  std::size_t cols() const { return 3 * num_edges_; }
  std::size_t closure_rows() const { return 3 * regular_.size(); }
  std::size_t boundary_rows() const { return boundary_.size(); }

  // y = A x, x of 3 per edge.
  void apply(std::span<const double> x, std::span<double> y) const {
    auto xe = [&](EdgeId e) { return Vec3(x[3 * e], x[3 * e + 1], x[3 * e + 2]); };
    oneapi::tbb::parallel_for(Range(0, regular_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) {
        const auto& e = tris_.edges[regular_[k]];
        const Vec3 v = xe(e[0]) + r_[e[0]].apply(xe(e[1])) - xe(e[2]);
        for (int d = 0; d < 3; ++d) y[3 * k + d] = v[d];
      }
    });
    const std::size_t base = closure_rows();
    oneapi::tbb::parallel_for(Range(0, boundary_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t b = rr.begin(); b != rr.end(); ++b) y[base + b] = x[3 * boundary_[b].edge + boundary_[b].axis];
    });
  }

  // x = A^T y: a gather per edge over its incidences, in a fixed order (deterministic).
  void apply_transpose(std::span<const double> y, std::span<double> x) const {
    const std::size_t base = closure_rows();
    oneapi::tbb::parallel_for(Range(0, num_edges_, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e) {
        Vec3 acc = Vec3::Zero();
        for (std::size_t k = ptr_[e]; k != ptr_[e + 1]; ++k) {
          const std::uint64_t entry = entries_[k];
          if (entry < base) {
            const std::size_t tri = entry / 3;
            const Vec3 yt(y[3 * tri], y[3 * tri + 1], y[3 * tri + 2]);
            switch (entry % 3) {
              case 0: acc += yt; break;
              case 1: acc += r_[tris_.edges[regular_[tri]][0]].inverse().apply(yt); break;
              default: acc -= yt; break;
            }
          } else {
            acc[boundary_[entry - base].axis] += y[entry];
          }
        }
        for (int d = 0; d < 3; ++d) x[3 * e + d] = acc[d];
      }
    });
  }

 private:
  // Incidences (edge, entry) sorted by edge then entry; entry = 3 k + role for closure rows
  // (role 0: ij, 1: jk, 2: ik) and closure_rows() + b for boundary row b.
  void build_incidence() {
    const std::size_t nc = closure_rows();
    std::vector<std::uint64_t> pairs(nc + boundary_.size());
    oneapi::tbb::parallel_for(Range(0, regular_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k)
        for (std::size_t role = 0; role < 3; ++role)
          pairs[3 * k + role] = (std::uint64_t{tris_.edges[regular_[k]][role]} << 32) | (3 * k + role);
    });
    oneapi::tbb::parallel_for(Range(0, boundary_.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t b = rr.begin(); b != rr.end(); ++b)
        pairs[nc + b] = (std::uint64_t{boundary_[b].edge} << 32) | (nc + b);
    });
    oneapi::tbb::parallel_sort(pairs.begin(), pairs.end());  // keys are unique: deterministic
    entries_.resize(pairs.size());
    ptr_.assign(num_edges_ + 1, 0);
    oneapi::tbb::parallel_for(Range(0, pairs.size(), kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) entries_[k] = pairs[k] & 0xffffffffu;
    });
    oneapi::tbb::parallel_for(Range(0, num_edges_ + 1, kGrainCheap), [&](const Range& rr) {
      for (std::size_t e = rr.begin(); e != rr.end(); ++e)
        ptr_[e] = static_cast<std::size_t>(
            std::lower_bound(pairs.begin(), pairs.end(), std::uint64_t{e} << 32) - pairs.begin());
    });
  }

  const MeshTriangles& tris_;
  const std::vector<TriId>& regular_;
  std::vector<BoundaryRow> boundary_;
  const std::vector<CubeRotation>& r_;
  std::size_t num_edges_;
  std::vector<std::size_t> ptr_;
  std::vector<std::uint32_t> entries_;
};

// y -> A A^T y.
class NormalOperator final : public LinearOperator {
 public:
  explicit NormalOperator(const ConstraintMatrix& a) : a_(a), tmp_(a.cols()) {}
  std::size_t size() const override { return a_.rows(); }
  void apply(std::span<const double> y, std::span<double> out) const override {
    a_.apply_transpose(y, tmp_);
    a_.apply(tmp_, out);
  }

 private:
  const ConstraintMatrix& a_;
  mutable std::vector<double> tmp_;
};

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
  const ConstraintMatrix a(tris, regular, boundary_rows(points, edges, tris, frames, transport, params.aligned_cos), transport, ne);
  result.closure_rows = a.closure_rows();
  result.boundary_rows = a.boundary_rows();

  std::vector<double> g(3 * ne), ag(a.rows()), y(a.rows(), 0.0), c(3 * ne);
  oneapi::tbb::parallel_for(Range(0, ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e)
      for (int d = 0; d < 3; ++d) g[3 * e + d] = transport.gradient[e][d];
  });
  a.apply(g, ag);
  const double ag_norm = std::sqrt(dot(ag, ag));
  result.curl_before = ag_norm;
  // A field closed up to rounding needs no correction; solving for the rounding noise alone
  // would only amplify it in the null space of A A^T.
  if (ag_norm <= 1e-12 * std::sqrt(dot(g, g))) {
    result.converged = true;
    return result;
  }
  // diag(A A^T): closure rows have three +-1 entries on distinct edges, boundary rows unit w.
  std::vector<double> inv_diag(a.rows(), 1.0);
  oneapi::tbb::parallel_for(Range(0, a.closure_rows(), kGrainCheap), [&](const Range& rr) {
    for (std::size_t k = rr.begin(); k != rr.end(); ++k) inv_diag[k] = 1.0 / 3.0;
  });
  const NormalOperator op(a);
  const PcgResult pcg = solve_pcg(op, inv_diag, ag, y, {params.tolerance, params.max_iterations});
  result.iterations = pcg.iterations;
  result.converged = pcg.converged;

  a.apply_transpose(y, c);
  std::vector<double> gc(3 * ne), res(a.rows());
  auto relative_residual = [&] {
    oneapi::tbb::parallel_for(Range(0, 3 * ne, kGrainCheap), [&](const Range& rr) {
      for (std::size_t k = rr.begin(); k != rr.end(); ++k) gc[k] = g[k] + c[k];
    });
    a.apply(gc, res);
    return std::sqrt(dot(res, res)) / ag_norm;
  };
  oneapi::tbb::parallel_for(Range(0, 3 * ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t k = rr.begin(); k != rr.end(); ++k) c[k] = -c[k];
  });
  result.residual_solved = relative_residual();
  if (!(result.residual_solved < 1)) {  // the solve failed to improve anything: keep g as it is
    result.converged = false;
    return result;
  }

  // The gamma clamp: |c_ij| <= gamma |g_ij|.
  std::vector<std::uint8_t> clamped(ne, 0);
  oneapi::tbb::parallel_for(Range(0, ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e) {
      Vec3 ce(c[3 * e], c[3 * e + 1], c[3 * e + 2]);
      const double limit = params.gamma * transport.gradient[e].norm();
      const double norm = ce.norm();
      if (norm > limit) {
        ce *= limit / norm;
        clamped[e] = 1;
        for (int d = 0; d < 3; ++d) c[3 * e + d] = ce[d];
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
