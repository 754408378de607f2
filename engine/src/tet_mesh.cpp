#include "hexflow/engine/tet_mesh.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>

#include "hexflow/engine/cell_tables.h"
#include "hexflow/engine/parallel.h"
#include "detail/edge_buckets.h"

namespace hexflow {

namespace {
enum class TetClass { Positive, Inverted, Degenerate };

TetClass classify(const TetMesh& m, const Tet& t) {
  if (t[0] == t[1] || t[0] == t[2] || t[0] == t[3] || t[1] == t[2] || t[1] == t[3] || t[2] == t[3])
    return TetClass::Degenerate;
  const int s = orient3d(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
  return s > 0 ? TetClass::Positive : s < 0 ? TetClass::Inverted : TetClass::Degenerate;
}
}  // namespace

TetOrientation classify_tets(const TetMesh& mesh) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  // Counts add exactly and "first" is a min, so the reduction is order-independent.
  return oneapi::tbb::parallel_reduce(
      Range(0, mesh.tets.size(), kGrainCheap), TetOrientation{},
      [&](const Range& r, TetOrientation acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          switch (classify(mesh, mesh.tets[i])) {
            case TetClass::Positive: ++acc.positive; break;
            case TetClass::Inverted:
              ++acc.inverted;
              acc.first_inverted = std::min<TetId>(acc.first_inverted, static_cast<TetId>(i));
              break;
            case TetClass::Degenerate:
              ++acc.degenerate;
              acc.first_degenerate = std::min<TetId>(acc.first_degenerate, static_cast<TetId>(i));
              break;
          }
        }
        return acc;
      },
      [](TetOrientation a, const TetOrientation& b) {
        a.positive += b.positive;
        a.inverted += b.inverted;
        a.degenerate += b.degenerate;
        a.first_inverted = std::min(a.first_inverted, b.first_inverted);
        a.first_degenerate = std::min(a.first_degenerate, b.first_degenerate);
        return a;
      });
}

std::size_t orient_tets_positive(TetMesh& mesh) {
  std::atomic<std::size_t> flipped{0};
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, mesh.tets.size(), kGrainCheap),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              std::size_t local = 0;
                              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                Tet& t = mesh.tets[i];
                                if (classify(mesh, t) == TetClass::Inverted) {
                                  std::swap(t[2], t[3]);
                                  ++local;
                                }
                              }
                              flipped += local;  // one atomic add per chunk, not per tet
                            });
  return flipped;
}

double total_volume(const TetMesh& mesh) {
  return deterministic_sum(mesh.tets.size(), 0.0, [&](std::size_t i) { return mesh.volume(static_cast<TetId>(i)); });
}

double average_edge_length(const TetMesh& mesh) {
  return detail::mean_edge_length(detail::unique_edges_by_lo(mesh), mesh.points);
}

std::size_t count_unique_edges(const TetMesh& mesh) { return detail::unique_edges_by_lo(mesh).hi.size(); }

std::size_t count_unreferenced_vertices(const TetMesh& mesh) {
  std::vector<std::uint8_t> used(mesh.points.size(), 0);
  // Racing writers all store 1: benign, but use relaxed atomics to keep TSan quiet.
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<std::size_t>(0, mesh.tets.size(), kGrainCheap),
                            [&](const oneapi::tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t i = r.begin(); i != r.end(); ++i)
                                for (index_t v : mesh.tets[i])
                                  std::atomic_ref<std::uint8_t>(used[v]).store(1, std::memory_order_relaxed);
                            });
  return static_cast<std::size_t>(std::count(used.begin(), used.end(), std::uint8_t{0}));
}

}  // namespace hexflow
