// Generator benchmarks: the engine block's surface (sample the CSG level set, volume-to-mesh,
// clean, check) and its TetGen tet mesh, by size and thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include "hexflow/datasets/csg_parts.h"
#include "hexflow/datasets/model_tets.h"

namespace {
using namespace hexflow;

/// Sizes are passed in thousandths.
double size_of(const benchmark::State& state) { return double(state.range(0)) / 1000; }

void BM_EngineBlockSurface(benchmark::State& state) {
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  std::size_t tris = 0;
  for (auto _ : state) {
    const datasets::CsgSurface s = datasets::make_csg_surface("engine_block", size_of(state));
    tris = s.surface.tris.size();
    benchmark::DoNotOptimize(tris);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(tris));
  state.counters["triangles"] = double(tris);
}

void BM_EngineBlockTets(benchmark::State& state) {
  oneapi::tbb::global_control c(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  datasets::ModelTetsParams p;
  p.size = size_of(state);
  std::size_t tets = 0, tris = 0;
  for (auto _ : state) {
    const datasets::ModelTets r = datasets::make_model_tets("engine_block", p);
    tets = r.mesh.tets.size();
    tris = r.model.surface.tris.size();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(tets));  // items/s = tets/s
  state.counters["tets"] = double(tets);
  state.counters["triangles"] = double(tris);
}

}  // namespace

BENCHMARK(BM_EngineBlockSurface)
    ->ArgNames({"size_milli", "threads"})
    ->ArgsProduct({{100, 50, 35}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EngineBlockTets)
    ->ArgNames({"size_milli", "threads"})
    ->ArgsProduct({{360, 150, 100}, {2}})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
