/// detail: the vertex graph of a tet mesh in a chosen vertex order, built straight from the tets
/// (no global edge sort): the frame field's Laplacian pattern, its energy and its FF-singular
/// tets all read it. Included by frame_field.cpp only.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <vector>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/parallel.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/kernels/frames/cube_rotations.h"
#include "hexflow/kernels/frames/sh_l4.h"

namespace hexflow::kernels::detail {

/// Row i (in the chosen order) lists the neighbours of vertex at[i], increasing.
struct VertexGraph {
  std::vector<VertId> at;          ///< order -> vertex id
  std::vector<index_t> index;      ///< vertex id -> order
  std::vector<std::size_t> ptr;    ///< #V + 1
  std::vector<index_t> nbr;        ///< 2 #E, in the order's numbering
  std::size_t rows() const { return at.size(); }
  /// Position of j in row i (j must be a neighbour).
  std::size_t find(index_t i, index_t j) const {
    return std::size_t(std::lower_bound(nbr.begin() + std::ptrdiff_t(ptr[i]), nbr.begin() + std::ptrdiff_t(ptr[i + 1]), j) -
                       nbr.begin());
  }
};

template <class F>
void for_rows(std::size_t n, std::size_t grain, F&& f) {
  using R = oneapi::tbb::blocked_range<std::size_t>;
  oneapi::tbb::parallel_for(R(0, n, grain), [&](const R& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
  });
}

/// `order` is a permutation of all vertex ids.
inline VertexGraph build_vertex_graph(const TetMesh& mesh, std::vector<VertId> order) {
  const std::size_t nv = mesh.points.size();
  VertexGraph g;
  g.at = std::move(order);
  g.index.assign(nv, kInvalid);
  for_rows(nv, kGrainCheap, [&](std::size_t i) { g.index[g.at[i]] = static_cast<index_t>(i); });
  // Tets around each vertex (a counting sort with atomic cursors: a row's order of tets is not
  // fixed, but only its sorted, unique set of other corners is kept), then per row the other
  // corners. The scratch arrays are written in full before they are read: not zero-filled.
  std::vector<std::size_t> tptr(nv + 1, 0);
  for_rows(mesh.tets.size(), kGrainCheap, [&](std::size_t t) {
    for (VertId v : mesh.tets[t]) std::atomic_ref<std::size_t>(tptr[g.index[v] + 1]).fetch_add(1, std::memory_order_relaxed);
  });
  for (std::size_t i = 0; i < nv; ++i) tptr[i + 1] += tptr[i];
  const auto inc = std::make_unique_for_overwrite<TetId[]>(tptr[nv]);
  {
    std::vector<std::size_t> cur(tptr.begin(), tptr.end() - 1);
    for_rows(mesh.tets.size(), kGrainCheap, [&](std::size_t t) {
      for (VertId v : mesh.tets[t])
        inc[std::atomic_ref<std::size_t>(cur[g.index[v]]).fetch_add(1, std::memory_order_relaxed)] = static_cast<TetId>(t);
    });
  }
  const auto scratch = std::make_unique_for_overwrite<index_t[]>(3 * tptr[nv]);
  std::vector<std::size_t> count(nv);
  for_rows(nv, 256, [&](std::size_t i) {
    const VertId v = g.at[i];
    index_t* out = scratch.get() + 3 * tptr[i];
    std::size_t n = 0;
    for (std::size_t k = tptr[i]; k < tptr[i + 1]; ++k)
      for (VertId w : mesh.tets[inc[k]])
        if (w != v) out[n++] = g.index[w];
    std::sort(out, out + n);
    count[i] = std::size_t(std::unique(out, out + n) - out);
  });
  g.ptr.assign(nv + 1, 0);
  for (std::size_t i = 0; i < nv; ++i) g.ptr[i + 1] = g.ptr[i] + count[i];
  g.nbr.resize(g.ptr[nv]);
  for_rows(nv, kGrainCheap, [&](std::size_t i) {
    std::copy_n(scratch.get() + 3 * tptr[i], count[i], g.nbr.data() + g.ptr[i]);
  });
  return g;
}

/// Mean length of the unique edges.
inline double graph_mean_edge_length(const VertexGraph& g, const std::vector<Vec3>& points) {
  if (g.nbr.empty()) return 0;
  const double sum = deterministic_sum(g.rows(), 0.0, [&](std::size_t i) {
    double s = 0;
    for (std::size_t e = g.ptr[i]; e < g.ptr[i + 1]; ++e)
      if (g.nbr[e] > i) s += (points[g.at[i]] - points[g.at[g.nbr[e]]]).norm();
    return s;
  });
  return sum / double(g.nbr.size() / 2);
}

/// sum over edges of |q_i - q_j|^2, q in the order's numbering.
inline double graph_energy(const VertexGraph& g, const std::vector<SH9>& q) {
  return deterministic_sum(g.rows(), 0.0, [&](std::size_t i) {
    double s = 0;
    for (std::size_t e = g.ptr[i]; e < g.ptr[i + 1]; ++e)
      if (g.nbr[e] > i) s += (q[i] - q[g.nbr[e]]).squaredNorm();
    return s;
  });
}

/// The same tets as ff_singular_tets(mesh, edges, edge_rotations(edges, rotation)) (rotation by
/// vertex id): R_ab = closest cube rotation to Q_a^T Q_b for a < b in vertex ids, computed once
/// per edge and stored at that edge's entry in row a.
inline std::vector<TetId> graph_singular_tets(const TetMesh& mesh, const VertexGraph& g, const std::vector<Mat3>& rotation) {
  std::vector<CubeRotation> r(g.nbr.size());
  for_rows(g.rows(), 512, [&](std::size_t i) {
    const VertId a = g.at[i];
    for (std::size_t e = g.ptr[i]; e < g.ptr[i + 1]; ++e)
      if (const VertId b = g.at[g.nbr[e]]; a < b) r[e] = closest_cube_rotation(rotation[a].transpose() * rotation[b]);
  });
  std::vector<std::uint8_t> singular(mesh.tets.size(), 0);
  for_rows(mesh.tets.size(), kGrainCheap / 4, [&](std::size_t t) {
    const Tet& c = mesh.tets[t];
    CubeRotation rr[4][4];
    for (const auto& [la, lb] : kTetEdges) {
      const int lo = c[la] < c[lb] ? la : lb, hi = la + lb - lo;
      const CubeRotation x = c[la] == c[lb] ? CubeRotation::identity() : r[g.find(g.index[c[lo]], g.index[c[hi]])];
      rr[lo][hi] = x;
      rr[hi][lo] = x.inverse();
    }
    singular[t] = tet_is_ff_singular([&](int a, int b) { return rr[a][b]; }) ? 1 : 0;
  });
  std::vector<TetId> out;
  for (std::size_t t = 0; t < singular.size(); ++t)
    if (singular[t]) out.push_back(static_cast<TetId>(t));
  return out;
}

}  // namespace hexflow::kernels::detail
