// Issue 10's determinism: `hexflow mesh` writes the same bytes and the same report (timings,
// memory and thread count aside) at 1, 2 and 8 threads and when run again, on three catalog
// models. Label "models" (a minute in Release; the sanitizer pass skips it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

nlohmann::json without_run_facts(nlohmann::json j) {
  for (const char* k : {"timings_s", "stage_timings_s", "substage_timings_s", "delaunay_slabs", "threads", "peak_memory_bytes"})
    j.erase(k);
  return j;
}

struct Case {
  const char* model;
  std::size_t tets;
};

class Determinism : public ::testing::TestWithParam<Case> {};

TEST_P(Determinism, SameBytesAtAnyThreadCountAndOnRepeat) {
  const Case c = GetParam();
  test::TempDir dir;
  datasets::ModelTetsParams p;
  p.target_tets = c.tets;
  const auto in = dir / "in.mesh";
  io::write_volume(in, to_hexdom(datasets::make_model_tets(c.model, p).mesh), {});
  std::string first_mesh;
  nlohmann::json first_report;
  for (const char* threads : {"2", "1", "8", "2"}) {
    const test::CliRun r = test::run_hexflow({"--threads", threads, "mesh", in.string(), "-o", (dir / "out.mesh").string(),
                                              "--report", (dir / "out.json").string(), "--quiet", "--force"});
    ASSERT_EQ(r.code, 0) << c.model << " at " << threads << " threads: " << r.err;
    const std::string mesh = test::read_file(dir / "out.mesh");
    const nlohmann::json report = without_run_facts(nlohmann::json::parse(test::read_file(dir / "out.json")));
    if (first_mesh.empty()) {
      first_mesh = mesh;
      first_report = report;
      EXPECT_GT(report["output"]["hexahedra"].get<std::size_t>(), 0u) << c.model;
      continue;
    }
    EXPECT_TRUE(mesh == first_mesh) << c.model << ": the mesh differs at " << threads << " threads";
    EXPECT_EQ(report, first_report) << c.model << ": the report differs at " << threads << " threads";
  }
}

INSTANTIATE_TEST_SUITE_P(Mesh, Determinism,
                         ::testing::Values(Case{"cylinder", 0}, Case{"engine_block", 20000}, Case{"lblock", 0}),
                         [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.model); });

}  // namespace
}  // namespace hexflow
