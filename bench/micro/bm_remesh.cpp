// Micro-benchmarks of stage 3a: boundary remeshing (restricted Delaunay + Hausdorff refinement)
// and T' (TetGen's constrained Delaunay), on grid points inside the catalog cylinder (the caps
// carry grid points, the curved wall is filled by refinement), by point count and thread count;
// and the refinement's Delaunay triangulation of seeds alone, cut into slabs by thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <map>

#include "hexflow/datasets/catalog.h"
#include "hexflow/kernels/remesh/constrained_delaunay.h"
#include "hexflow/engine/surface_samples.h"
#include "hexflow/kernels/remesh/remesh.h"
#include "remesh/slab_delaunay.h"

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

// Samples of the catalog engine block's surface, 1% of its diagonal apart (117 k), jittered by
// 1e-6 of that and with the eight far corners, as restricted_delaunay() hands them over.
const std::vector<Vec3>& block_seeds() {
  static const std::vector<Vec3> seeds = [] {
    const TriSurface s = datasets::make_model("engine_block", 0).surface;
    const double spacing = 0.01 * bounding_box(s.points).diagonal();
    std::vector<Vec3> p = sample_triangles(s.points, s.tris, spacing);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double u = std::sin(12.9898 * double(i)), v = std::sin(78.233 * double(i)), w = std::sin(37.719 * double(i));
      p[i] += 1e-6 * spacing * Vec3(u, v, w);
    }
    const BoundingBox box = bounding_box(p);
    const double d = box.diagonal();
    for (int k = 0; k < 8; ++k) {
      const Vec3 sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
      p.push_back(0.5 * (box.min + box.max) + sign.cwiseProduct(0.5 * box.extent() + Vec3::Constant(2 * d)) +
                  0.01 * d * Vec3(0.3 * k, -0.2 * k, 0.1 * k));
    }
    return p;
  }();
  return seeds;
}

void BM_SeedDelaunay(benchmark::State& state) {
  const std::vector<Vec3>& p = block_seeds();
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, state.range(0));
  const std::size_t slabs = kernels::detail::delaunay_slabs(p.size() - 8);
  kernels::detail::SlabDelaunay d;
  for (auto _ : state) d = kernels::detail::slab_delaunay(p, slabs, 8);
  state.SetItemsProcessed(state.iterations() * std::int64_t(p.size()));
  state.counters["tets"] = double(d.tets.size());
  state.counters["slabs"] = double(d.slabs);
  state.counters["merged"] = double(d.merged_points);
  state.counters["fallback"] = d.fallback ? 1 : 0;
}

}  // namespace

BENCHMARK(BM_SeedDelaunay)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RemeshBoundary)->Args({10000, 1})->Args({50000, 1})->Args({50000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ConstrainedDelaunay)->Args({50000, 1})->Args({50000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
