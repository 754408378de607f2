#include "hexflow/kernels/frames/frame_field.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>

#include "boundary_frames.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/kernels/sparse/csr_assembly.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

namespace {
using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr int kB = 9;  // SH coefficients per vertex

template <class F>
void for_each(std::size_t n, std::size_t grain, F&& f) {
  oneapi::tbb::parallel_for(Range(0, n, grain), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
  });
}

// Graph Laplacian (unit weights) restricted to the unknowns; edges to locked vertices only add
// to the diagonal (their value goes to the right-hand side).
class LaplacianSource final : public TripletSource {
 public:
  LaplacianSource(const MeshEdges& e, const std::vector<index_t>& unknown) : e_(e), u_(unknown) {}
  std::size_t num_items() const override { return e_.edges.size(); }
  std::size_t count(std::size_t i) const override {
    const bool a = u_[e_.edges[i][0]] != kInvalid, b = u_[e_.edges[i][1]] != kInvalid;
    return a && b ? 4 : (a || b ? 1 : 0);
  }
  void emit(std::size_t i, std::span<Triplet> out) const override {
    const index_t a = u_[e_.edges[i][0]], b = u_[e_.edges[i][1]];
    std::size_t k = 0;
    if (a != kInvalid) out[k++] = {a, a, 1.0};
    if (b != kInvalid) out[k++] = {b, b, 1.0};
    if (a != kInvalid && b != kInvalid) {
      out[k++] = {a, b, -1.0};
      out[k++] = {b, a, -1.0};
    }
  }

 private:
  const MeshEdges& e_;
  const std::vector<index_t>& u_;
};

// (L (x) I9 + mu I + w^2 P) on the stacked 9-vectors of the unknowns; P projects a normal
// vertex's coefficients orthogonally to its two free directions u0, u8.
class FrameOperator final : public LinearOperator {
 public:
  FrameOperator(const CsrMatrix& l, const std::vector<index_t>& normal_unknowns, const std::vector<SH9>& u0,
                const std::vector<SH9>& u8, double w2)
      : l_(l), nu_(normal_unknowns), u0_(u0), u8_(u8), w2_(w2) {}
  std::size_t size() const override { return std::size_t{l_.rows} * kB; }
  void set_shift(double mu) { mu_ = mu; }
  void apply(std::span<const double> x, std::span<double> y) const override {
    multiply(l_, x, y, kB);
    if (mu_ != 0) for_each(y.size(), kGrainCheap, [&](std::size_t i) { y[i] += mu_ * x[i]; });
    for_each(nu_.size(), kGrainCheap / 8, [&](std::size_t k) {
      const std::size_t o = std::size_t{nu_[k]} * kB;
      Eigen::Map<const SH9> xi(&x[o]);
      Eigen::Map<SH9> yi(&y[o]);
      yi += w2_ * (xi - u0_[k].dot(xi) * u0_[k] - u8_[k].dot(xi) * u8_[k]);
    });
  }
  std::vector<double> inverse_diagonal() const {
    const std::vector<double> d = diagonal(l_);
    std::vector<double> inv(size());
    for_each(l_.rows, kGrainCheap, [&](std::size_t u) {
      for (int c = 0; c < kB; ++c) inv[u * kB + c] = d[u] + mu_;
    });
    for_each(nu_.size(), kGrainCheap, [&](std::size_t k) {
      for (int c = 0; c < kB; ++c)
        inv[std::size_t{nu_[k]} * kB + c] += w2_ * (1 - u0_[k][c] * u0_[k][c] - u8_[k][c] * u8_[k][c]);
    });
    for (double& v : inv) v = 1 / v;
    return inv;
  }

 private:
  const CsrMatrix& l_;
  const std::vector<index_t>& nu_;
  const std::vector<SH9>& u0_;
  const std::vector<SH9>& u8_;
  double w2_;
  double mu_ = 0;
};

std::vector<double> vertex_sizes(const TetMesh& mesh, const MeshEdges& edges, const FrameFieldParams& p) {
  std::vector<double> h;
  if (!p.vertex_size.empty()) {
    if (p.vertex_size.size() != mesh.points.size())
      throw UsageError("size field: " + std::to_string(p.vertex_size.size()) + " values for " +
                       std::to_string(mesh.points.size()) + " vertices");
    h = p.vertex_size;
  } else {
    h.assign(mesh.points.size(), p.size > 0 ? p.size : mean_edge_length(edges, mesh.points));
  }
  for (std::size_t v = 0; v < h.size(); ++v)
    if (!(h[v] > 0) || !std::isfinite(h[v]))
      throw UsageError("size field: value " + std::to_string(h[v]) + " at vertex " + std::to_string(v) +
                       " is not a positive finite number");
  return h;
}
}  // namespace

FrameFieldResult compute_frame_field(const TetMesh& mesh, const TetAdjacency& adjacency, const FrameFieldParams& p) {
  const std::size_t nv = mesh.points.size();
  FrameFieldResult res;
  const MeshEdges edges = build_mesh_edges(mesh);
  res.size = vertex_sizes(mesh, edges, p);
  detail::BoundaryFrames bf = detail::classify_boundary(mesh, adjacency, p.feature_cos);
  res.kind = bf.kind;

  // Unknowns: every non-locked vertex, in vertex order.
  std::vector<index_t> unknown(nv, kInvalid), normal_unknowns;
  std::vector<VertId> vertex_of;
  for (VertId v = 0; v < nv; ++v) {
    if (bf.kind[v] == FrameVertexKind::Locked) {
      ++res.num_locked_vertices;
      continue;
    }
    unknown[v] = static_cast<index_t>(vertex_of.size());
    vertex_of.push_back(v);
    if (bf.kind[v] == FrameVertexKind::Normal) normal_unknowns.push_back(unknown[v]);
  }
  res.num_normal_vertices = normal_unknowns.size();
  const std::size_t nu = vertex_of.size();

  // Relaxed normal constraint: q = D(R_n)(sqrt(7/12) e4 + c0 e0 + c8 e8) with free c0, c8.
  std::vector<SH9> u0(normal_unknowns.size()), u8(normal_unknowns.size()), target(normal_unknowns.size());
  for_each(normal_unknowns.size(), 256, [&](std::size_t k) {
    const Mat3 rn = rotation_to_z(bf.normal[vertex_of[normal_unknowns[k]]]);
    SH9 e = SH9::Zero();
    e[0] = 1;
    u0[k] = sh4_rotate(rn, e);
    e[0] = 0, e[8] = 1;
    u8[k] = sh4_rotate(rn, e);
    e[8] = 0, e[4] = std::sqrt(7.0 / 12);
    target[k] = sh4_rotate(rn, e);
  });

  std::vector<Mat3> rot(nv, Mat3::Identity());
  std::vector<SH9> q(nv);
  for_each(nv, kGrainCheap, [&](std::size_t v) {
    if (bf.kind[v] == FrameVertexKind::Locked) rot[v] = bf.locked[v];
    q[v] = sh4_of_frame(rot[v]);
  });

  // Right-hand side parts that do not change: locked neighbours and the normal targets.
  const double w2 = p.boundary_weight * p.boundary_weight;
  std::vector<double> rhs_fixed(nu * kB, 0.0);
  for_each(nu, kGrainCheap / 8, [&](std::size_t u) {
    const VertId v = vertex_of[u];
    Eigen::Map<SH9> r(&rhs_fixed[u * kB]);
    for (std::size_t k = edges.vertex_ptr[v]; k < edges.vertex_ptr[v + 1]; ++k) {
      const VertId w = edges.other(edges.vertex_edge[k], v);
      if (unknown[w] == kInvalid) r += q[w];
    }
  });
  for_each(normal_unknowns.size(), kGrainCheap, [&](std::size_t k) {
    Eigen::Map<SH9>(&rhs_fixed[std::size_t{normal_unknowns[k]} * kB]) += w2 * target[k];
  });

  const CsrMatrix lap = assemble_csr(static_cast<index_t>(nu), static_cast<index_t>(nu), LaplacianSource(edges, unknown));
  FrameOperator op(lap, normal_unknowns, u0, u8, w2);
  std::vector<double> x(nu * kB, 0.0), rhs(nu * kB);

  PcgWorkspace workspace;
  std::vector<double> inv;
  double inv_mu = -1;
  auto solve = [&](double mu, double tolerance) {
    op.set_shift(mu);
    if (mu != inv_mu) inv = op.inverse_diagonal(), inv_mu = mu;
    const PcgResult r = solve_pcg(op, inv, rhs, x, {tolerance, 20000}, &workspace);
    res.cg_iterations += r.iterations;
    res.cg_residual = r.relative_residual;
  };
  // Projection of the solution onto valid frames; the previous frame seeds the search.
  // Normal vertices in closed form: their frames are R_n Rz(theta), and the components of
  // D(R_n)^T t on e0 and e8 are u0.t and u8.t (D is orthogonal), so theta needs no rotation.
  std::vector<index_t> normal_slot(nu, kInvalid);
  std::vector<Mat3> normal_frame(normal_unknowns.size());
  for (std::size_t k = 0; k < normal_unknowns.size(); ++k) {
    normal_slot[normal_unknowns[k]] = static_cast<index_t>(k);
    normal_frame[k] = rotation_to_z(bf.normal[vertex_of[normal_unknowns[k]]]);
  }
  auto project = [&](std::vector<Mat3>& out, std::vector<SH9>& qout, bool warm) {
    for_each(nu, 64, [&](std::size_t u) {
      const VertId v = vertex_of[u];
      const SH9 t = Eigen::Map<const SH9>(&x[u * kB]);
      if (t.norm() > 1e-12) {
        if (const index_t k = normal_slot[u]; k != kInvalid)
          out[v] = normal_frame[k] * rotation_z(0.25 * std::atan2(u0[k].dot(t), u8[k].dot(t)));
        else
          out[v] = sh4_project(t, warm ? &rot[v] : nullptr);
      }
      qout[v] = sh4_of_frame(out[v]);
    });
  };
  auto energy_of = [&](const std::vector<SH9>& qq) {
    return deterministic_sum(edges.edges.size(), 0.0, [&](std::size_t e) {
      return (qq[edges.edges[e][0]] - qq[edges.edges[e][1]]).squaredNorm();
    });
  };

  // Initialization: the relaxed linear problem, then projection.
  rhs = rhs_fixed;
  if (nu) solve(0.0, p.cg_tolerance);
  project(rot, q, false);
  res.energy_initial = res.energy_final = energy_of(q);

  // Rounds: a short implicit diffusion of the projected field, then projection again.
  double degree = 0;
  for (std::size_t u = 0; u < nu; ++u) degree += double(lap.row_ptr[u + 1] - lap.row_ptr[u] - 1);
  const double mu = nu ? p.round_shift * degree / double(nu) : 0;
  std::vector<Mat3> trial_rot(rot);
  std::vector<SH9> trial_q(q);
  for (int round = 0; round < p.max_rounds && nu; ++round) {
    for_each(nu, kGrainCheap / 8, [&](std::size_t u) {
      const SH9 qi = q[vertex_of[u]];
      for (int c = 0; c < kB; ++c) {
        rhs[u * kB + c] = rhs_fixed[u * kB + c] + mu * qi[c];
        x[u * kB + c] = qi[c];
      }
    });
    solve(mu, p.round_cg_tolerance);
    trial_rot = rot;
    project(trial_rot, trial_q, true);
    const double e = energy_of(trial_q);
    if (!(e < res.energy_final)) break;
    const double gain = (res.energy_final - e) / res.energy_final;
    rot.swap(trial_rot);
    q.swap(trial_q);
    res.energy_final = e;
    ++res.rounds;
    if (gain < p.min_relative_gain) break;
  }

  res.rotation = std::move(rot);
  res.singular_tets = ff_singular_tets(mesh, edges, edge_rotations(edges, res.rotation));
  return res;
}

}  // namespace hexflow::kernels
