// `hexflow recombine` on a grid mesh: the written file and the report agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hexflow/cli.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

int run(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "hexflow");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, e;
  const int code = apps::run_cli(static_cast<int>(argv.size()), argv.data(), out, e);
  if (err) *err = e.str();
  return code;
}

TEST(RecombineCli, GridMeshCountsMatchReport) {
  test::TempDir dir;
  const auto in = (dir / "grid.mesh").string();
  io::write_medit(in, to_hexdom(datasets::make_structured_grid(4, 3, 2)), {});
  const auto out = (dir / "hexes.vtu").string(), rep = (dir / "report.json").string();
  std::string err;
  ASSERT_EQ(run({"recombine", in, "-o", out, "--report", rep, "--threads", "2"}, &err), 0) << err;
  const auto file = io::read_volume(out);
  std::ifstream rs(rep);
  const auto j = nlohmann::json::parse(rs);
  EXPECT_EQ(j["cells"]["hexahedra"].get<std::size_t>(), 24u);
  EXPECT_EQ(j["cells"]["tetrahedra"].get<std::size_t>(), 0u);
  EXPECT_NEAR(j["hvol"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["hex_templates"]["H5"].get<std::size_t>(), 24u);  // Kuhn cubes: 6 tets around a diagonal
  EXPECT_EQ(file.mesh.hexes.size(), j["cells"]["hexahedra"].get<std::size_t>());
  EXPECT_EQ(file.mesh.tets.size(), j["cells"]["tetrahedra"].get<std::size_t>());
  EXPECT_EQ(file.mesh.prisms.size(), j["cells"]["prisms"].get<std::size_t>());
  // Existing outputs are refused without --force, with a one-line error.
  EXPECT_NE(run({"recombine", in, "-o", out}, &err), 0);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(run({"recombine", in, "-o", out, "--force", "--no-prisms", "--no-pyramids", "--max-angle", "30"}, &err), 0) << err;
}

}  // namespace
}  // namespace hexflow
