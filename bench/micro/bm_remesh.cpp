// Micro-benchmarks of stage 3a: boundary remeshing (restricted Delaunay + Hausdorff refinement)
// and T' (TetGen's constrained Delaunay), on grid points inside the catalog cylinder (the caps
// carry grid points, the curved wall is filled by refinement), by point count and thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <map>

#include "hexflow/datasets/catalog.h"
#include "hexflow/kernels/remesh/constrained_delaunay.h"
#include "hexflow/kernels/remesh/remesh.h"

namespace {
using namespace hexflow;

struct Case {
  TriSurface surface;
  std::vector<Vec3> points;
  double h;
};

// Grid points of spacing h inside the cylinder of radius 1, height 2, with about n points.
const Case& cylinder_case(std::int64_t n) {
  static std::map<std::int64_t, Case> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Case c;
  // 2 / h an integer, so that both caps carry grid points.
  c.h = 2 / std::round(2 / std::cbrt(2 * M_PI / double(n)));
  c.surface = datasets::make_model("cylinder", c.h).surface;
  const double r = 1 - 0.3 * c.h;
  const long m = static_cast<long>(std::ceil(1 / c.h)), nz = std::lround(2 / c.h);
  for (long k = 0; k <= nz; ++k)
    for (long j = -m; j <= m; ++j)
      for (long i = -m; i <= m; ++i) {
        const Vec3 p(double(i) * c.h, double(j) * c.h, double(k) * c.h);
        if (p.x() * p.x() + p.y() * p.y() < r * r) c.points.push_back(p);
      }
  return cache.emplace(n, std::move(c)).first->second;
}

void BM_RemeshBoundary(benchmark::State& state) {
  const Case& c = cylinder_case(state.range(0));
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  kernels::RemeshResult r;
  for (auto _ : state) r = kernels::remesh_boundary({c.surface, c.points, {}}, {.h = c.h});
  state.SetItemsProcessed(state.iterations() * std::int64_t(c.points.size()));
  state.counters["points"] = double(c.points.size());
  state.counters["seeds"] = double(r.boundary_points);
  state.counters["added"] = double(r.refinement_points + r.repair_points);
  state.counters["repairs"] = double(r.repair_points);
  state.counters["rounds"] = double(r.rounds);
  state.counters["samples"] = double(r.samples);
  state.counters["triangles"] = double(r.triangles);
  state.counters["dist2_rel"] = r.after.dist2_rel;
}

void BM_ConstrainedDelaunay(benchmark::State& state) {
  const Case& c = cylinder_case(state.range(0));
  const kernels::RemeshResult r = kernels::remesh_boundary({c.surface, c.points, {}}, {.h = c.h});
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  kernels::TPrimeResult t;
  for (auto _ : state) t = kernels::constrained_delaunay(r.border.points, r.border.tris, {.h = c.h});
  state.SetItemsProcessed(state.iterations() * std::int64_t(c.points.size()));
  state.counters["tets"] = double(t.mesh.tets.size());
  state.counters["steiner"] = double(t.steiner_points);
  state.counters["removed"] = double(t.removed_interior);
  state.counters["flat"] = double(t.flat_tets);
}

}  // namespace

BENCHMARK(BM_RemeshBoundary)->Args({10000, 1})->Args({50000, 1})->Args({50000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConstrainedDelaunay)->Args({50000, 1})->Args({50000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
