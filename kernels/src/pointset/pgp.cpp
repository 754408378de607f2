#include "hexflow/kernels/pointset/pgp.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/kernels/sparse/connection_amg.h"
#include "hexflow/kernels/sparse/pcg.h"

namespace hexflow::kernels {

namespace {

using Range = oneapi::tbb::blocked_range<std::size_t>;
constexpr double kTwoPi = 2 * std::numbers::pi;

// The unknowns' vertex order: Morton order of the positions (ties by id). The solver's cost is
// the neighbour reads of its products; in the mesh's order (TetGen's insertion order) they miss
// the cache, along a space-filling curve they mostly hit.
std::vector<index_t> vertex_slots(std::span<const Vec3> points) {
  const MortonCoder code(bounding_box(points));
  std::vector<std::uint64_t> key(points.size());
  oneapi::tbb::parallel_for(Range(0, points.size(), kGrainCheap), [&](const Range& rr) {
    for (std::size_t v = rr.begin(); v != rr.end(); ++v) key[v] = code(points[v]);
  });
  return rank_by_key(key);
}

// W of one CSR entry, row-major, in single precision: the product streams one per entry. An
// entry whose column is locked is zero (its contribution is in the right-hand side), so the
// product tests nothing per entry. Both together (16 bytes instead of 32, no lock test) took the
// PGP step on the 1 M-tet engine block from 8.1 to 5.8 s; packing it into 8 bytes and a sign bit
// gained nothing more. W_qp is built from the same rounded cos and sin as W_pq, so the operator
// stays exactly symmetric; 1e-7 in the coefficients is far below the error of the g they encode.
// Stored as the matrix's block A_pq = -W_pq: the multigrid's finest level reads the same array.
using Coupling = Block2f;

// (D - W) on the interleaved (a, b) unknowns; locked rows act as the identity.
class ConnectionLaplacian final : public LinearOperator {
 public:
  ConnectionLaplacian(const CsrMatrix& m, const std::vector<Coupling>& w, const std::vector<std::uint8_t>& locked)
      : m_(m), w_(w), locked_(locked) {}
  std::size_t size() const override { return 2 * std::size_t{m_.rows}; }
  void apply(std::span<const double> x, std::span<double> y) const override {
    oneapi::tbb::parallel_for(Range(0, m_.rows, kGrainCheap / 4), [&](const Range& rr) {
      for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
        if (locked_[p]) {
          y[2 * p] = x[2 * p];
          y[2 * p + 1] = x[2 * p + 1];
          continue;
        }
        const double deg = static_cast<double>(m_.row_ptr[p + 1] - m_.row_ptr[p]);
        double ya = deg * x[2 * p], yb = deg * x[2 * p + 1];
        for (std::size_t k = m_.row_ptr[p]; k != m_.row_ptr[p + 1]; ++k) {
          const index_t q = m_.col[k];
          const Coupling& w = w_[k];
          const double a = x[2 * q], b = x[2 * q + 1];
          ya += w.a00 * a + w.a01 * b;
          yb += w.a10 * a + w.a11 * b;
        }
        y[2 * p] = ya;
        y[2 * p + 1] = yb;
      }
    });
  }

 private:
  const CsrMatrix& m_;
  const std::vector<Coupling>& w_;
  const std::vector<std::uint8_t>& locked_;
};

// The connection Laplacian's pattern and blocks, built from the edges around each vertex (no
// triplet sort). Unknown p = 3 slot[v] + d. Edge e = (i, j), i < j, with R = R_e mapping axis d
// of i to axis perm[d] of j: row (i, d) holds -W_e,d at column (j, perm[d]) and row (j, perm[d])
// holds -W_e,d^T at column (i, d). A row's neighbours sorted by slot give its columns in
// increasing order (one column per neighbour vertex).
struct Connection {
  CsrMatrix m;  // pattern only (no values)
  std::vector<Coupling> w;
};

Connection connection_matrix(const MeshEdges& edges, const EdgeTransport& t, const std::vector<index_t>& slot) {
  const std::size_t nv = slot.size(), ne = edges.edges.size();
  // cos and sin of 2 pi g_e[d] in float, once per edge and axis.
  std::vector<std::array<float, 6>> trig(ne);
  oneapi::tbb::parallel_for(Range(0, ne, kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e)
      for (int d = 0; d < 3; ++d) {
        const double theta = kTwoPi * t.gradient[e][d];
        trig[e][2 * d] = static_cast<float>(std::cos(theta));
        trig[e][2 * d + 1] = static_cast<float>(std::sin(theta));
      }
  });
  std::vector<index_t> vertex_of(nv);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& rr) {
    for (std::size_t v = rr.begin(); v != rr.end(); ++v) vertex_of[slot[v]] = static_cast<index_t>(v);
  });
  Connection c;
  c.m.rows = c.m.cols = checked_index(3 * nv, "PGP unknowns");
  c.m.row_ptr.assign(3 * nv + 1, 0);
  {
    std::size_t at = 0;  // per slot: 3 rows of deg entries each
    for (std::size_t sl = 0; sl < nv; ++sl) {
      const VertId v = vertex_of[sl];
      const std::size_t deg = edges.vertex_ptr[v + 1] - edges.vertex_ptr[v];
      for (std::size_t d = 0; d < 3; ++d) c.m.row_ptr[3 * sl + d] = at + d * deg;
      at += 3 * deg;
    }
    c.m.row_ptr[3 * nv] = at;
  }
  c.m.col.resize(c.m.row_ptr[3 * nv]);
  c.w.resize(c.m.row_ptr[3 * nv]);
  struct Half {
    index_t other_slot;
    EdgeId edge;
  };
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap / 8), [&](const Range& rr) {
    std::vector<Half> around;
    for (std::size_t sl = rr.begin(); sl != rr.end(); ++sl) {
      const VertId v = vertex_of[sl];
      around.clear();
      for (std::size_t k = edges.vertex_ptr[v]; k != edges.vertex_ptr[v + 1]; ++k) {
        const EdgeId e = edges.vertex_edge[k];
        around.push_back({slot[edges.other(e, v)], e});
      }
      std::sort(around.begin(), around.end(), [](const Half& x, const Half& y) { return x.other_slot < y.other_slot; });
      for (std::size_t k = 0; k < around.size(); ++k) {
        const EdgeId e = around[k].edge;
        const CubeRotation r = t.rotation[e];
        const std::size_t q = around[k].other_slot;
        for (unsigned d = 0; d < 3; ++d) {
          std::size_t row = 0, col = 0, axis = 0;  // axis: the d of (e, d)
          const bool forward = edges.edges[e][0] == v;
          if (forward) {
            axis = d, row = 3 * sl + d, col = 3 * q + r.perm()[d];
          } else {  // v = j: row (j, d) meets (i, axis) with perm[axis] = d
            for (unsigned a = 0; a < 3; ++a)
              if (r.perm()[a] == d) axis = a;
            row = 3 * sl + d, col = 3 * q + axis;
          }
          const float cs = trig[e][2 * axis], sn = trig[e][2 * axis + 1];
          const auto sg = static_cast<float>(r.sign()[axis]);
          // W = [[c, s sn], [-sn, s c]] on the forward entry, W^T on the transposed one; stored
          // negated: A_pq = -W_pq.
          const std::size_t at = c.m.row_ptr[row] + k;
          c.m.col[at] = static_cast<index_t>(col);
          c.w[at] = forward ? Coupling{-cs, -sg * sn, sn, -sg * cs} : Coupling{-cs, sn, -sg * sn, -sg * cs};
        }
      }
    }
  });
  return c;
}

// Locks (vertex, axis) pairs whose axis follows a boundary face normal.
std::vector<std::uint8_t> boundary_locks(std::span<const Vec3> points, const MeshTriangles& tris,
                                         const FrameInput& frames, double boundary_cos) {
  std::vector<std::uint8_t> locked(3 * points.size(), 0);
  for (std::size_t t = 0; t < tris.verts.size(); ++t) {
    if (!tris.border[t]) continue;
    const auto& v = tris.verts[t];
    const Vec3 n = (points[v[1]] - points[v[0]]).cross(points[v[2]] - points[v[0]]);
    if (!(n.norm() > 0)) continue;
    const Vec3 nu = n.normalized();
    for (VertId i : v)
      for (int d = 0; d < 3; ++d)
        if (std::abs(frames.rotation[i].col(d).dot(nu)) > boundary_cos) locked[3 * i + d] = 1;
  }
  return locked;
}

// Connected components of the (vertex, axis) graph that hold no lock get their smallest node (in
// the unknowns' numbering) locked, so that the system is definite (a dimension may never meet a
// normal in a component).
std::size_t lock_free_components(const CsrMatrix& m, std::vector<std::uint8_t>& locked) {
  std::vector<index_t> parent(m.rows);
  std::iota(parent.begin(), parent.end(), index_t{0});
  auto find = [&](index_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (index_t p = 0; p < m.rows; ++p)
    for (std::size_t k = m.row_ptr[p]; k != m.row_ptr[p + 1]; ++k) {
      const index_t a = find(p), b = find(m.col[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest node
    }
  std::vector<std::uint8_t> has_lock(m.rows, 0);
  for (index_t p = 0; p < m.rows; ++p)
    if (locked[p]) has_lock[find(p)] = 1;
  std::size_t added = 0;
  for (index_t p = 0; p < m.rows; ++p)
    if (find(p) == p && !has_lock[p]) {
      locked[p] = 1;
      ++added;
    }
  return added;
}

}  // namespace

std::vector<IVec3> integer_translations(const MeshEdges& edges, const EdgeTransport& transport,
                                        const std::vector<Vec3>& u) {
  std::vector<IVec3> t(edges.edges.size());
  oneapi::tbb::parallel_for(Range(0, edges.edges.size(), kGrainCheap), [&](const Range& rr) {
    for (std::size_t e = rr.begin(); e != rr.end(); ++e) {
      const auto [i, j] = edges.edges[e];
      const Vec3 v = u[i] + transport.gradient[e] - transport.rotation[e].apply(u[j]);
      for (int d = 0; d < 3; ++d) t[e][d] = static_cast<std::int32_t>(std::lround(v[d]));
    }
  });
  return t;
}

PgpResult compute_pgp(std::span<const Vec3> points, const MeshEdges& edges, const MeshTriangles& tris,
                      const FrameInput& frames, const EdgeTransport& transport, const PgpParams& params) {
  const std::size_t nv = points.size();
  PgpResult result;
  result.u.assign(nv, Vec3::Zero());
  if (nv == 0) return result;
  const index_t n = checked_index(3 * nv, "PGP unknowns");
  checked_index(6 * edges.edges.size(), "PGP couplings");
  for (std::size_t e = 0; e < edges.edges.size(); ++e)
    if (!transport.gradient[e].allFinite())
      throw GeometryError("PGP: the parameter change along edge " + std::to_string(e) + " is not finite");

  // Unknown p = 3 slot[v] + d for vertex v and axis d.
  const std::vector<index_t> slot = vertex_slots(points);
  Connection conn = connection_matrix(edges, transport, slot);
  const CsrMatrix& m = conn.m;
  std::vector<Coupling>& w = conn.w;
  HEXFLOW_ASSERT(m.nnz() == 6 * edges.edges.size() && m.rows == n);
  std::vector<std::uint8_t> locked(n, 0);
  {
    const std::vector<std::uint8_t> by_vertex = boundary_locks(points, tris, frames, params.boundary_cos);
    oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& rr) {
      for (std::size_t v = rr.begin(); v != rr.end(); ++v)
        for (std::size_t d = 0; d < 3; ++d) locked[3 * std::size_t{slot[v]} + d] = by_vertex[3 * v + d];
    });
  }
  result.locked_unknowns = deterministic_sum(locked.size(), std::size_t{0}, [&](std::size_t p) { return std::size_t{locked[p]}; });
  result.component_locks = lock_free_components(m, locked);

  // Locked unknowns hold z = (1, 0); the free rows get W_pq (1, 0) from each locked neighbour.
  std::vector<double> rhs(2 * std::size_t{n}, 0.0), z(2 * std::size_t{n}, 0.0), inv_diag(2 * std::size_t{n}, 1.0);
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap / 4), [&](const Range& rr) {
    for (std::size_t p = rr.begin(); p != rr.end(); ++p) {
      if (locked[p]) {
        rhs[2 * p] = 1;
        continue;
      }
      double ra = 0, rb = 0;
      for (std::size_t k = m.row_ptr[p]; k != m.row_ptr[p + 1]; ++k)
        if (locked[m.col[k]]) {  // W_pq (1, 0) = -A_pq (1, 0)
          ra -= w[k].a00;
          rb -= w[k].a10;
          w[k] = {};
        }
      rhs[2 * p] = ra;
      rhs[2 * p + 1] = rb;
      const double deg = static_cast<double>(m.row_ptr[p + 1] - m.row_ptr[p]);
      inv_diag[2 * p] = inv_diag[2 * p + 1] = deg > 0 ? 1 / deg : 1;
    }
  });
  // Start from the locks so that the identity rows are already solved.
  oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rr) {
    for (std::size_t p = rr.begin(); p != rr.end(); ++p)
      if (locked[p]) z[2 * p] = 1;
  });
  const ConnectionLaplacian op(m, w, locked);
  PcgResult pcg;
  const PcgParams cg{params.tolerance, params.max_iterations};
  if (params.multigrid) {
    std::vector<double> deg(n);
    oneapi::tbb::parallel_for(Range(0, n, kGrainCheap), [&](const Range& rr) {
      for (std::size_t p = rr.begin(); p != rr.end(); ++p) deg[p] = static_cast<double>(m.row_ptr[p + 1] - m.row_ptr[p]);
    });
    const ConnectionAmg amg({m.row_ptr, m.col, w, deg, locked});
    result.multigrid_levels = amg.level_rows();
    pcg = solve_pcg(op, amg, rhs, z, cg);
    if (!pcg.converged && pcg.iterations < params.max_iterations) {
      // It broke down (a cycle that lost definiteness to the coarse levels' float rounding: not
      // seen, but not excluded): Jacobi goes on from where it stopped, with what is left.
      result.jacobi_fallback = true;
      const int done = pcg.iterations;
      pcg = solve_pcg(op, inv_diag, rhs, z, {params.tolerance, params.max_iterations - done});
      pcg.iterations += done;
    }
  } else {
    pcg = solve_pcg(op, inv_diag, rhs, z, cg);
  }
  result.iterations = pcg.iterations;
  result.residual = pcg.relative_residual;
  result.converged = pcg.converged;

  std::vector<std::uint8_t> weak(nv, 0);
  oneapi::tbb::parallel_for(Range(0, nv, kGrainCheap), [&](const Range& rr) {
    for (std::size_t v = rr.begin(); v != rr.end(); ++v)
      for (int d = 0; d < 3; ++d) {
        const std::size_t p = 3 * std::size_t{slot[v]} + static_cast<std::size_t>(d);
        const double a = z[2 * p], b = z[2 * p + 1];
        if (a * a + b * b < 1e-6) weak[v] = 1;
        result.u[v][d] = locked[p] ? 0.0 : std::atan2(b, a) / kTwoPi;
      }
  });
  result.unreliable_vertices = deterministic_sum(nv, std::size_t{0}, [&](std::size_t v) { return std::size_t{weak[v]}; });
  result.translation = integer_translations(edges, transport, result.u);
  return result;
}

}  // namespace hexflow::kernels
