// Micro-benchmarks of stage 2 on the cylinder with a real frame field: curl correction (CGMN,
// and CGLS), PGP
// (assembly + PCG with the multigrid, and with Jacobi), extraction with the spatial-hash dedup,
// and the dedup alone, by tet count and thread count.
#include <benchmark/benchmark.h>
#include <oneapi/tbb/global_control.h>

#include <map>
#include <memory>

#include "bench_meshes.h"
#include "hexflow/kernels/frames/frame_field.h"
#include "hexflow/graph/pointset_stage.h"
#include "hexflow/kernels/pointset/spatial_hash.h"

namespace {
using namespace hexflow;

// Mesh, frames and the stage results, computed once per size.
struct Case {
  const TetMesh& mesh;
  TetAdjacency adjacency;
  kernels::FrameFieldResult field;
  std::unique_ptr<graph::ParamSupport> support;
  graph::PointSetStage stage;

  explicit Case(const TetMesh& m) : mesh(m), adjacency(build_tet_adjacency(m)), field(kernels::compute_frame_field(m, adjacency, {})) {
    support = std::make_unique<graph::ParamSupport>(graph::prepare_param_support(mesh, adjacency, frames()));
    graph::PointSetOptions o;
    graph::run_curl_step(*support, frames(), o, stage);
    graph::run_pgp_step(*support, frames(), o, stage);
    graph::run_extraction_step(*support, o, stage);
  }
  kernels::FrameInput frames() const { return {field.rotation, field.size}; }
};

Case& get_case(std::int64_t tets) {
  static std::map<std::int64_t, std::unique_ptr<Case>> cache;
  auto& c = cache[tets];
  if (!c) c = std::make_unique<Case>(bench::catalog_tet_mesh("cylinder", tets));
  return *c;
}

void run_curl_correction(benchmark::State& state, kernels::CurlSolver solver) {
  Case& c = get_case(state.range(0));
  const auto transport = kernels::compute_edge_transport(c.mesh.points, c.support->edges, c.frames());
  oneapi::tbb::global_control g(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  kernels::CurlCorrectionParams params;
  params.solver = solver;
  kernels::CurlCorrectionResult r;
  for (auto _ : state)
    r = kernels::compute_curl_correction(c.mesh.points, c.support->edges, c.support->triangles, c.frames(), transport,
                                         c.support->ff_singular, params);
  state.SetItemsProcessed(state.iterations() * c.mesh.tets.size());
  state.counters["tets"] = double(c.mesh.tets.size());
  state.counters["cg_iterations"] = r.iterations;
  state.counters["colours"] = double(r.sweep_colours);
}
void BM_CurlCorrection(benchmark::State& state) { run_curl_correction(state, kernels::CurlSolver::Cgmn); }
void BM_CurlCorrectionCgls(benchmark::State& state) { run_curl_correction(state, kernels::CurlSolver::Cgls); }

void run_pgp(benchmark::State& state, bool multigrid) {
  Case& c = get_case(state.range(0));
  oneapi::tbb::global_control g(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  kernels::PgpParams params;
  params.multigrid = multigrid;
  kernels::PgpResult r;
  for (auto _ : state)
    r = kernels::compute_pgp(c.mesh.points, c.support->edges, c.support->triangles, c.frames(), c.support->transport, params);
  state.SetItemsProcessed(state.iterations() * c.mesh.tets.size());
  state.counters["tets"] = double(c.mesh.tets.size());
  state.counters["cg_iterations"] = r.iterations;
  state.counters["levels"] = double(r.multigrid_levels.size());
}
void BM_Pgp(benchmark::State& state) { run_pgp(state, true); }
void BM_PgpJacobi(benchmark::State& state) { run_pgp(state, false); }

void BM_Extraction(benchmark::State& state) {
  Case& c = get_case(state.range(0));
  oneapi::tbb::global_control g(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  graph::PointSetStage s = c.stage;
  for (auto _ : state) graph::run_extraction_step(*c.support, {}, s);
  state.SetItemsProcessed(state.iterations() * c.mesh.tets.size());
  state.counters["tets"] = double(c.mesh.tets.size());
  state.counters["points"] = double(s.points.points.size());
}

void BM_Dedup(benchmark::State& state) {
  Case& c = get_case(state.range(0));
  // Every point four times, slightly moved, the copies next to each other: the shape of the
  // extraction's candidate list, where the copies of a point come from neighbouring tets. (With
  // the copies a quarter of the list apart, the two threads insert the same cells at the same
  // time and the run is no faster at 2 threads than at 1: contention the extraction never has.)
  std::vector<Vec3> pts;
  for (const Vec3& x : c.stage.points.points)
    for (int rep = 0; rep < 4; ++rep) pts.push_back(x + 1e-9 * rep * Vec3(1, -1, 1));
  oneapi::tbb::global_control g(oneapi::tbb::global_control::max_allowed_parallelism, state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(kernels::deduplicate_points(pts, 1e-3));
  state.SetItemsProcessed(state.iterations() * pts.size());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t tets : {100'000, 1'000'000})
    for (std::int64_t threads : {1, 2, 4, 8, 16}) b->Args({tets, threads});
  b->ArgNames({"tets", "threads"})->UseRealTime()->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_CurlCorrection)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_CurlCorrectionCgls)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_Pgp)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_PgpJacobi)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_Extraction)->Apply(sizes)->Iterations(1);
BENCHMARK(BM_Dedup)->Apply(sizes);
}  // namespace

