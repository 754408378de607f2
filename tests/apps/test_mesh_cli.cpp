// `hexflow mesh`, the whole pipeline: exact hex counts on the catalog's lattice-aligned models,
// the report and the dump, identical output at 1 and 2 threads, and one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hexflow/cli.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

using test::CliRun;
CliRun hexflow_cli(std::vector<std::string> args) { return test::run_hexflow(std::move(args)); }

class MeshCli : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::string model(const std::string& name, double size) const {
    const std::string p = path(name + ".off");
    io::write_off(p, datasets::make_model(name, size).surface, {});
    return p;
  }
};

void expect_all_hexes(const HexDomMesh& m, std::size_t hexes, double volume) {
  EXPECT_EQ(m.hexes.size(), hexes);
  EXPECT_EQ(m.prisms.size() + m.pyramids.size() + m.tets.size(), 0u);
  const CellVolumeCensus c = census_cell_volumes(m);
  EXPECT_EQ(c.nonpositive, 0u);
  EXPECT_NEAR(c.total_volume, volume, 1e-9 * volume);
}

TEST_F(MeshCli, BoxBecomesItsHexLattice) {
  // 2 x 1 x 1 box, hexes of 0.25: 8 x 4 x 4 of them on the 9 x 5 x 5 = 225 lattice points.
  const CliRun r = hexflow_cli({"mesh", model("box", 0.5), "-o", path("box.mesh"), "--size", "0.25", "--report",
                             path("box.json"), "--dump", path("stages")});
  ASSERT_EQ(r.code, 0) << r.err;
  const HexDomMesh m = io::read_medit(path("box.mesh")).mesh;
  expect_all_hexes(m, 8u * 4u * 4u, 2.0);
  EXPECT_EQ(m.points.size(), 9u * 5u * 5u);
  const auto j = nlohmann::json::parse(test::read_file(path("box.json")));
  EXPECT_EQ(j["recombination"]["hexes"].get<std::size_t>(), 128u);
  EXPECT_DOUBLE_EQ(j["recombination"]["hnbr"].get<double>(), 1.0);
  EXPECT_EQ(j["points"]["count"].get<std::size_t>(), 225u);
  EXPECT_EQ(j["tprime"]["steiner_points"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["refinement"]["refinement_points"].get<std::size_t>(), 0u);
  EXPECT_LT(j["refinement"]["hausdorff_after"]["dist2_rel"].get<double>(), 1e-9);
  for (const char* k : {"tet_input", "boundary", "frame_field", "curl_correction", "pgp", "pointset", "refinement",
                        "tprime", "matching", "selection", "output", "total"})
    EXPECT_GE(j["timings_s"][k].get<double>(), 0.0) << k;
  for (const char* k : {"t_tet_input", "t_frame_field", "t_curl_correction", "t_pgp", "t_pointset", "t_refine",
                        "t_tet2hex", "t_total"})
    EXPECT_TRUE(j["paper_timings_s"].contains(k)) << k;
  for (const char* f : {"frames.vtu", "points.xyz", "border.obj", "tprime.mesh"})
    EXPECT_TRUE(std::filesystem::exists(dir / "stages" / f)) << f;
  // One progress line per stage (not a terminal), then the summary.
  EXPECT_NE(r.out.find("[11/11] output"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("128 hexes"), std::string::npos) << r.out;
}

TEST_F(MeshCli, LBlockIsAllHexesWithItsConcaveEdge) {
  const CliRun r = hexflow_cli({"mesh", model("lblock", 0.25), "-o", path("l.vtu"), "--size", "0.25", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  expect_all_hexes(io::read_vtu(path("l.vtu")).mesh, 3u * 64u, 3.0);
}

TEST_F(MeshCli, SameBytesAtOneAndTwoThreads) {
  const std::string in = model("cylinder", 0.25);
  for (const char* t : {"1", "2"}) {
    const CliRun r = hexflow_cli({"--threads", t, "mesh", in, "-o", path(std::string("c") + t + ".msh"), "--size", "0.25",
                               "--quiet", "--report", path(std::string("c") + t + ".json")});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(test::read_file(path("c1.msh")), test::read_file(path("c2.msh")));
  auto j1 = nlohmann::json::parse(test::read_file(path("c1.json")));
  auto j2 = nlohmann::json::parse(test::read_file(path("c2.json")));
  for (auto* j : {&j1, &j2}) {
    j->erase("timings_s");
    j->erase("paper_timings_s");
    j->erase("threads");
  }
  EXPECT_EQ(j1, j2);
  // A curved part: mostly hexes, every cell positive, the volume of T' kept.
  const HexDomMesh m = io::read_gmsh(path("c1.msh")).mesh;
  EXPECT_GT(m.hexes.size(), 0u);
  EXPECT_GT(j1["recombination"]["hvol"].get<double>(), 0.8);
  EXPECT_EQ(census_cell_volumes(m).nonpositive, 0u);
}

TEST_F(MeshCli, ErrorsAreOneLine) {
  auto one_line = [](const CliRun& r, int code, const std::string& needle) {
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  const std::string box = model("box", 0.5);
  one_line(hexflow_cli({"mesh", box, "-o", path("out.off")}), 2, "out.off");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--epsilon", "0"}), 2, "epsilon");
  one_line(hexflow_cli({"mesh", path("absent.mesh"), "-o", path("o.mesh")}), 1, "absent.mesh");
  std::filesystem::copy_file(box, path("taken.mesh"));
  one_line(hexflow_cli({"mesh", box, "-o", path("taken.mesh")}), 1, "taken.mesh");
  EXPECT_EQ(test::read_file(path("taken.mesh")), test::read_file(box));  // untouched
  // An open surface: one line naming the problem, no output left behind.
  TriSurface open = datasets::make_model("box", 0.5).surface;
  open.tris.pop_back();
  io::write_off(dir / "open.off", open, {});
  const CliRun r = hexflow_cli({"mesh", path("open.off"), "-o", path("open.mesh")});
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "open.mesh"));
}

}  // namespace
}  // namespace hexflow
