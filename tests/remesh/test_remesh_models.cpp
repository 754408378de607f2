// Issue 6's acceptance on real models: the pipeline up to T' on every catalog model (the CAD
// parts with label "models") and on every model of ../shared/datasets (label "datasets", skipped where absent):
// a closed, manifold, oriented, self-intersection-free border within epsilon of dT both ways,
// and T' filling exactly the volume the border encloses.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_mesh.h"
#include "hexflow/graph/pipeline.h"
#include "support/datasets_dir.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

graph::PipelineResult run(const std::filesystem::path& input, const graph::PipelineOptions& options, int threads) {
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  return graph::run_pipeline(input, options);
}

void expect_valid_tprime(const graph::PipelineResult& r, const std::string& what) {
  const kernels::RemeshResult& b = r.remesh;
  const SurfaceCheck c = check_surface(b.border);
  EXPECT_TRUE(c.is_closed_solid_boundary()) << what << ": " << c.first_problem();
  EXPECT_GT(c.signed_volume, 0) << what;
  EXPECT_EQ(find_self_intersections(b.border).count, 0u) << what;
  EXPECT_TRUE(b.converged) << what;
  EXPECT_LE(b.after.dist1, b.epsilon) << what << " (border -> dT)";
  EXPECT_LE(b.after.dist2, b.epsilon) << what << " (dT -> border)";
  EXPECT_GT(b.epsilon, 0) << what;
  const double enclosed = enclosed_volume(b.border);
  EXPECT_NEAR(r.tprime_volume, enclosed, 1e-9 * enclosed) << what;
  EXPECT_EQ(classify_tets(r.tprime.mesh).positive, r.tprime.mesh.tets.size() - r.tprime.flat_tets) << what;
}

void expect_same_tprime(const graph::PipelineResult& a, const graph::PipelineResult& b, const std::string& what) {
  ASSERT_EQ(a.remesh.border.points.size(), b.remesh.border.points.size()) << what;
  EXPECT_EQ(std::memcmp(a.remesh.border.points.data(), b.remesh.border.points.data(),
                        a.remesh.border.points.size() * sizeof(Vec3)),
            0)
      << what;
  EXPECT_TRUE(a.remesh.border.tris == b.remesh.border.tris) << what;
  EXPECT_TRUE(a.tprime.mesh.tets == b.tprime.mesh.tets) << what;
  EXPECT_EQ(a.remesh.after.dist1, b.remesh.after.dist1) << what;
  EXPECT_EQ(a.remesh.after.dist2, b.remesh.after.dist2) << what;
}

// Catalog models near their smallest meshes (the CAD parts' floors: thin walls need fine
// tets), by size: the sizes the tet-count search finds for flange 40 k, thin_wall 105 k,
// engine_block 20 k and elbow 236 k tets, without its three extra TetGen runs (gear: the
// search would first try a TetGen run that takes minutes).
const std::map<std::string, double>& catalog_sizes() {  // 0: the model's default
  static const std::map<std::string, double> t = {
      {"box", 0},         {"lblock", 0},        {"holed_box", 0},       {"cylinder", 0},
      {"tube", 0},        {"bracket", 0.485},   {"flange", 0.298},      {"thin_wall", 0.1466},
      {"engine_block", 0.8165}, {"gear", 0.46}, {"elbow", 0.1313}};
  return t;
}

class CatalogModels : public ::testing::TestWithParam<std::string> {};

TEST_P(CatalogModels, TPrimeFillsAValidBorderWithinEpsilon) {
  const std::string name = GetParam();
  ASSERT_TRUE(catalog_sizes().count(name)) << name << " has no size in this test: add it";
  test::TempDir dir;
  datasets::ModelTetsParams p;
  p.size = catalog_sizes().at(name);
  const datasets::ModelTets m = datasets::make_model_tets(name, p);
  const auto input = dir / (name + ".mesh");
  io::write_volume(input, to_hexdom(m.mesh), {});
  graph::PipelineOptions options;
  options.pointset.curl_correction = false;  // not this stage's concern; it would double the time
  const graph::PipelineResult a = run(input, options, 2);
  expect_valid_tprime(a, name);
  EXPECT_EQ(a.input_avg_edge, average_edge_length(a.input.mesh)) << name;  // the report's, taken from the edges
  if (name == "cylinder" || name == "bracket") expect_same_tprime(a, run(input, options, 1), name);
}

std::vector<std::string> catalog_names() {
  std::vector<std::string> names;
  for (const auto& m : datasets::all_models()) names.emplace_back(m.name);
  return names;
}
INSTANTIATE_TEST_SUITE_P(Remesh, CatalogModels, ::testing::ValuesIn(catalog_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// The shared datasets at a coarse size (about 5000 points in P), the surface tetrahedralized at
// that size: the thin parts and sharp features of real scans at a resolution that stresses
// the repairs.
class SharedDatasets : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedDatasets, TPrimeFillsAValidBorderWithinEpsilon) {
  const auto dir = test::shared_datasets_dir();
  if (!dir) GTEST_SKIP() << "../shared/datasets is absent (or set HEXFLOW_DATASETS)";
  const std::filesystem::path path = *dir / (GetParam() + ".off");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const TriSurface s = io::read_surface(path);
  const double h = std::cbrt(enclosed_volume(s) / 5000.0);
  graph::PipelineOptions options;
  options.size = h;
  options.input.surface_target_edge = h;
  options.pointset.curl_correction = false;
  const graph::PipelineResult a = run(path, options, 2);
  expect_valid_tprime(a, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Remesh, SharedDatasets,
                         ::testing::Values("bone", "bunny", "cylinder", "david", "fandisk", "fertility", "gear",
                                           "grayloc", "master_cylinder", "pig", "rockerarm", "skull"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace hexflow
