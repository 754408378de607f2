#include "hexflow/kernels/frames/frame_field.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "boundary_frames.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "frame_system.h"
#include "vertex_graph.h"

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

// All vertices, the non-locked ones first, each group sorted by the Morton code of the position
// in the bounding box (21 bits per axis), then by id.
std::vector<VertId> morton_order(const TetMesh& mesh, const std::vector<FrameVertexKind>& kind) {
  const MortonCoder code(bounding_box(mesh.points));
  std::vector<std::uint64_t> key(mesh.points.size());
  for_each(key.size(), kGrainCheap, [&](std::size_t v) {
    key[v] = code(mesh.points[v]) >> 1 | std::uint64_t{kind[v] == FrameVertexKind::Locked} << 63;
  });
  return order_by_key(key);
}

std::vector<double> vertex_sizes(const TetMesh& mesh, double mean_edge, const FrameFieldParams& p) {
  std::vector<double> h;
  if (!p.vertex_size.empty()) {
    if (p.vertex_size.size() != mesh.points.size())
      throw UsageError("size field: " + std::to_string(p.vertex_size.size()) + " values for " +
                       std::to_string(mesh.points.size()) + " vertices");
    h = p.vertex_size;
  } else {
    h.assign(mesh.points.size(), p.size > 0 ? p.size : mean_edge);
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
  detail::BoundaryFrames bf = detail::classify_boundary(mesh, adjacency, p.feature_cos);
  // Everything below works in one vertex order: the unknowns (non-locked vertices) first, as
  // rows 0 .. nu-1, in Morton order of their positions. The solver's cost is the neighbour
  // reads of its products; the input order (TetGen's insertion order) scatters them over the
  // whole vector, a spatial order keeps them in cache (2x fewer cycles per product, measured).
  // Ties break by vertex id, so the order depends on the mesh alone.
  const detail::VertexGraph g = detail::build_vertex_graph(mesh, morton_order(mesh, bf.kind));
  res.size = vertex_sizes(mesh, detail::graph_mean_edge_length(g, mesh.points), p);
  res.kind = bf.kind;
  std::size_t nu = 0;
  while (nu < nv && bf.kind[g.at[nu]] != FrameVertexKind::Locked) ++nu;
  res.num_locked_vertices = nv - nu;

  // Relaxed normal constraint: q = D(R_n)(sqrt(7/12) e4 + c0 e0 + c8 e8) with free c0, c8.
  const double w2 = p.boundary_weight * p.boundary_weight;
  detail::FrameSystem sys;
  sys.w2 = w2;
  sys.normal_slot.assign(nu, kInvalid);
  std::vector<index_t> normal_unknowns;
  for (std::size_t u = 0; u < nu; ++u)
    if (bf.kind[g.at[u]] == FrameVertexKind::Normal) {
      sys.normal_slot[u] = static_cast<index_t>(normal_unknowns.size());
      normal_unknowns.push_back(static_cast<index_t>(u));
    }
  res.num_normal_vertices = normal_unknowns.size();
  const std::size_t nn = normal_unknowns.size();
  sys.u0.resize(nn), sys.u8.resize(nn);
  std::vector<SH9> target(nn);
  std::vector<Mat3> normal_frame(nn);
  for_each(nn, 256, [&](std::size_t k) {
    normal_frame[k] = rotation_to_z(bf.normal[g.at[normal_unknowns[k]]]);
    SH9 e = SH9::Zero();
    e[0] = 1;
    sys.u0[k] = sh4_rotate(normal_frame[k], e);
    e[0] = 0, e[8] = 1;
    sys.u8[k] = sh4_rotate(normal_frame[k], e);
    e[8] = 0, e[4] = std::sqrt(7.0 / 12);
    target[k] = sh4_rotate(normal_frame[k], e);
  });

  // Frames and SH vectors by row; locked rows keep their fixed frame.
  std::vector<Mat3> rot(nv, Mat3::Identity());
  std::vector<SH9> q(nv);
  for_each(nv, kGrainCheap, [&](std::size_t i) {
    if (i >= nu) rot[i] = bf.locked[g.at[i]];
    q[i] = sh4_of_frame(rot[i]);
  });

  // The system straight from the graph: row u's unknown neighbours are a prefix of its sorted
  // row (locked rows come last), the rest are locked values for the right-hand side.
  std::vector<double> rhs_fixed(nu * kB, 0.0);
  sys.degree.resize(nu);
  sys.ptr.assign(nu + 1, 0);
  std::vector<std::size_t> prefix(nu);
  for_each(nu, kGrainCheap / 8, [&](std::size_t u) {
    const std::size_t first = g.ptr[u], last = g.ptr[u + 1];
    std::size_t e = first;
    while (e < last && g.nbr[e] < nu) ++e;
    prefix[u] = e - first;
    sys.degree[u] = double(last - first);
    Eigen::Map<SH9> r(&rhs_fixed[u * kB]);
    for (; e < last; ++e) r += q[g.nbr[e]];
    if (const index_t k = sys.normal_slot[u]; k != kInvalid) r += w2 * target[k];
  });
  for (std::size_t u = 0; u < nu; ++u) sys.ptr[u + 1] = sys.ptr[u] + prefix[u];
  sys.nbr.resize(sys.ptr[nu]);
  for_each(nu, kGrainCheap, [&](std::size_t u) { std::copy_n(g.nbr.data() + g.ptr[u], prefix[u], sys.nbr.data() + sys.ptr[u]); });

  std::vector<double> x(nu * kB, 0.0), rhs(nu * kB);
  PcgWorkspace workspace;
  auto solve = [&](double mu, double tolerance) {
    const PcgResult r = solve_pcg(detail::FrameOperator(sys, mu), detail::FrameBlockJacobi(sys, mu), rhs, x,
                                  {tolerance, 20000}, &workspace);
    res.cg_iterations += r.iterations;
    res.cg_residual = r.relative_residual;
  };
  // Projection of the solution onto valid frames; the previous frame seeds the search.
  // Normal vertices in closed form: their frames are R_n Rz(theta), and the components of
  // D(R_n)^T t on e0 and e8 are u0.t and u8.t (D is orthogonal), so theta needs no rotation.
  auto project = [&](std::vector<Mat3>& out, std::vector<SH9>& qout, bool warm) {
    for_each(nu, 64, [&](std::size_t u) {
      const SH9 t = Eigen::Map<const SH9>(&x[u * kB]);
      if (t.norm() > 1e-12) {
        if (const index_t k = sys.normal_slot[u]; k != kInvalid)
          out[u] = normal_frame[k] * rotation_z(0.25 * std::atan2(sys.u0[k].dot(t), sys.u8[k].dot(t)));
        else
          out[u] = sh4_project(t, warm ? &rot[u] : nullptr);
      } else {
        out[u] = rot[u];  // nothing to project: keep the current frame
      }
      qout[u] = sh4_of_frame(out[u]);
    });
  };

  // Initialization: the relaxed linear problem, then projection.
  rhs = rhs_fixed;
  if (nu) solve(0.0, p.cg_tolerance);
  project(rot, q, false);
  res.energy_initial = res.energy_final = detail::graph_energy(g, q);

  // Rounds: a short implicit diffusion of the projected field, then projection again.
  const double mu = nu ? p.round_shift * double(sys.nbr.size()) / double(nu) : 0;
  std::vector<Mat3> trial_rot(rot);
  std::vector<SH9> trial_q(q);
  for (int round = 0; round < p.max_rounds && nu; ++round) {
    for_each(nu, kGrainCheap / 8, [&](std::size_t u) {
      for (int c = 0; c < kB; ++c) {
        rhs[u * kB + c] = rhs_fixed[u * kB + c] + mu * q[u][c];
        x[u * kB + c] = q[u][c];
      }
    });
    solve(mu, p.round_cg_tolerance);
    project(trial_rot, trial_q, true);
    const double e = detail::graph_energy(g, trial_q);
    if (!(e < res.energy_final)) break;
    const double gain = (res.energy_final - e) / res.energy_final;
    rot.swap(trial_rot);
    q.swap(trial_q);
    res.energy_final = e;
    ++res.rounds;
    if (gain < p.min_relative_gain) break;
  }

  res.rotation.resize(nv);
  for_each(nv, kGrainCheap, [&](std::size_t i) { res.rotation[g.at[i]] = rot[i]; });
  res.singular_tets = detail::graph_singular_tets(mesh, g, res.rotation);
  return res;
}

}  // namespace hexflow::kernels
