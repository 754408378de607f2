#include "hexflow/kernels/pointset/curl_correction.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "constraint_matrix.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/sparse/cgls.h"
#include "hexflow/kernels/sparse/cgmn.h"

namespace hexflow::kernels {

namespace {

using curl_detail::BoundaryRow;
using curl_detail::ConstraintMatrix;
using curl_detail::kClosureScale;
using curl_detail::Range;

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

// W^1/2 A for CGMN: its Kaczmarz sweeps (the rows in colour blocks) and residuals.
template <class T>
class SweptConstraints final : public KaczmarzOperatorOf<T> {
 public:
  explicit SweptConstraints(const ConstraintMatrix& a) : a_(a) {}
  std::size_t rows() const override { return a_.rows(); }
  std::size_t cols() const override { return a_.cols(); }
  void sweep(std::span<T> x, std::span<const double> b, double omega, bool forward) const override {
    a_.sweep<T>(x, b, omega, forward);
  }
  double residual_norm2(std::span<const double> x, std::span<const double> b) const override {
    return a_.residual_norm2(x, b);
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
  result.solver = params.solver;
  const std::size_t ne = edges.edges.size();
  result.correction.assign(ne, Vec3::Zero());
  if (!(params.gamma > 0)) {
    result.converged = true;
    return result;
  }
  const std::vector<TriId> regular = regular_triangles(ff_singular);
  ConstraintMatrix a(points, edges, tris, regular,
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
  // CGMN unless its colouring fails (more than 64 colours: a pathological numbering); then CGLS.
  if (result.solver == CurlSolver::Cgmn && !a.colour_blocks(params.max_sweep_colours)) result.solver = CurlSolver::Cgls;
  if (result.solver == CurlSolver::Cgls) a.prepare_transpose();
  result.sweep_colours = a.colours();
  const PcgParams cg{params.tolerance, params.max_iterations};
  const CgmnParams mn{params.tolerance, params.max_iterations, params.omega};
  const bool single = params.tolerance >= kFloatDirectionsTolerance;
  const PcgResult solve = result.solver == CurlSolver::Cgmn
                              ? (single ? solve_cgmn(SweptConstraints<float>(a), ag, c, mn)
                                        : solve_cgmn(SweptConstraints<double>(a), ag, c, mn))
                              : (single ? solve_cgls(ScaledConstraints<float>(a), ag, c, cg)
                                        : solve_cgls(ScaledConstraints<double>(a), ag, c, cg));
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
