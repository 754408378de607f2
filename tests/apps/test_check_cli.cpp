// `hexflow check`: a valid mesh passes with its counts, each kind of damage fails with exit 1
// and one line on stderr naming the file, bad options exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "hexflow/engine/io/mesh_io.h"
#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

class CheckCli : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string path(const std::string& name) const { return (dir / name).string(); }

  // Two unit cubes side by side (x in [0, 2]) as hexes.
  HexDomMesh two_cubes() const {
    HexDomMesh m;
    for (int z = 0; z < 2; ++z)
      for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) m.points.emplace_back(x, y, z);
    auto v = [](int x, int y, int z) { return static_cast<index_t>(x + 3 * (y + 2 * z)); };
    for (int x = 0; x < 2; ++x)
      m.hexes.push_back({v(x, 0, 0), v(x + 1, 0, 0), v(x + 1, 1, 0), v(x, 1, 0), v(x, 0, 1), v(x + 1, 0, 1),
                         v(x + 1, 1, 1), v(x, 1, 1)});
    return m;
  }
  // The two cubes' Kuhn tets (six around each cube's 0-6 diagonal): the T' of two_cubes().
  TetMesh kuhn_tets() const {
    TetMesh t;
    t.points = two_cubes().points;
    for (const Hex& h : two_cubes().hexes) {
      const int kuhn[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
      for (const auto& k : kuhn) t.tets.push_back({h[k[0]], h[k[1]], h[k[2]], h[k[3]]});
    }
    return t;
  }
  std::string write(const std::string& name, const HexDomMesh& m) const {
    io::write_volume(path(name), m, {});
    return path(name);
  }
};

void expect_failure_line(const test::CliRun& r, const std::string& file, const std::string& needle) {
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST_F(CheckCli, ValidMeshPassesWithItsCounts) {
  const std::string mesh = write("ok.mesh", two_cubes());
  const test::CliRun r = test::run_hexflow({"check", mesh, "--report", path("ok.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 hexahedra"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 interior pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10 quads"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(mesh + ": ok"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(path("ok.json")));
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_DOUBLE_EQ(j["volume"].get<double>(), 2.0);
  EXPECT_EQ(j["cells"]["hexahedra"].get<std::size_t>(), 2u);
  // Against a reference of the same volume (a tet mesh of the block, in another format).
  io::write_volume(path("ref.msh"), to_hexdom(kuhn_tets()), {});
  const test::CliRun withref = test::run_hexflow({"check", mesh, "--ref", path("ref.msh"), "--report", path("r.json")});
  EXPECT_EQ(withref.code, 0) << withref.err;
  EXPECT_NE(withref.out.find("boundary (quads fanned from their centroids): "),
            std::string::npos)
      << withref.out;
  const auto jr = nlohmann::json::parse(test::read_file(path("r.json")));
  EXPECT_LT(jr["boundary_distance"]["to_reference"].get<double>(), 1e-12);
  EXPECT_LT(jr["boundary_distance"]["from_reference"].get<double>(), 1e-12);
  EXPECT_EQ(jr["boundary_distance"]["measured_on"].get<std::string>(), "cells");
}

TEST_F(CheckCli, PartitionOfTheTetsItCameFrom) {
  const std::string mesh = write("ok.mesh", two_cubes());
  TetMesh t = kuhn_tets();
  io::write_volume(path("tprime.mesh"), to_hexdom(t), {});
  const test::CliRun r = test::run_hexflow({"check", mesh, "--tets", path("tprime.mesh"), "--report", path("p.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("partition: 12 reference tets"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_file(path("p.json")));
  EXPECT_EQ(j["partition"]["reference_tets"].get<std::size_t>(), 12u);
  EXPECT_NEAR(j["partition"]["volume_as_tets"].get<double>(), 2.0, 1e-15);
  EXPECT_LE(j["partition"]["relative_difference"].get<double>(), 1e-15);
  // One tet short: the second cube is not tiled by what is left.
  t.tets.pop_back();
  io::write_volume(path("short.mesh"), to_hexdom(t), {});
  expect_failure_line(test::run_hexflow({"check", mesh, "--tets", path("short.mesh")}), "ok.mesh",
                      "hexahedron 1: 5 reference tets do not tile it");
  // The reference must be tets only.
  const test::CliRun h = test::run_hexflow({"check", mesh, "--tets", mesh});
  EXPECT_EQ(h.code, 1);
  EXPECT_NE(h.err.find("must be a tet mesh"), std::string::npos) << h.err;
}

TEST_F(CheckCli, DamagedMeshesFailWithOneLine) {
  HexDomMesh inverted = two_cubes();
  std::swap_ranges(inverted.hexes[1].begin(), inverted.hexes[1].begin() + 4, inverted.hexes[1].begin() + 4);
  expect_failure_line(test::run_hexflow({"check", write("inv.vtu", inverted)}), "inv.vtu", "non-positive cell");
  HexDomMesh open = two_cubes();
  open.hexes.pop_back();
  open.tets.push_back({1, 2, 4, 7});  // a tet against half of the remaining cube's quad
  expect_failure_line(test::run_hexflow({"check", write("open.mesh", open)}), "open.mesh", "open boundary");
  // The volume against a reference that is twice as big.
  HexDomMesh big = two_cubes();
  for (Vec3& p : big.points) p.x() *= 2;
  const std::string ref = write("big.mesh", big);
  expect_failure_line(test::run_hexflow({"check", write("small.mesh", two_cubes()), "--ref", ref}), "small.mesh",
                      "volume mismatch");
  // Its boundary is 2 away from the reference's far end: measured always, enforced when an
  // epsilon is given (x the reference's mean edge, 1.6).
  const test::CliRun loose = test::run_hexflow({"check", path("small.mesh"), "--ref", ref, "--volume-tolerance", "0.6"});
  EXPECT_EQ(loose.code, 0) << loose.err;
  EXPECT_NE(loose.out.find("not enforced"), std::string::npos) << loose.out;
  EXPECT_EQ(test::run_hexflow({"check", path("small.mesh"), "--ref", ref, "--volume-tolerance", "0.6", "--epsilon", "2"}).code,
            0);
  expect_failure_line(
      test::run_hexflow({"check", path("small.mesh"), "--ref", ref, "--volume-tolerance", "0.6", "--epsilon", "0.2"}),
      "small.mesh", "boundary farther than epsilon");
  // Moved 10 away (the same volume): not enforced, the distance still fails above twice the
  // size (2 x 1.6), which no warped quad explains.
  HexDomMesh moved = two_cubes();
  for (Vec3& p : moved.points) p.y() += 10;
  expect_failure_line(test::run_hexflow({"check", write("moved.mesh", moved), "--ref", write("here.mesh", two_cubes())}),
                      "moved.mesh", "twice the cell size");
}

TEST_F(CheckCli, BadFilesAndOptions) {
  HexDomMesh empty;
  empty.points.emplace_back(0, 0, 0);
  const test::CliRun e = test::run_hexflow({"check", write("empty.mesh", empty)});
  EXPECT_EQ(e.code, 1);
  EXPECT_NE(e.err.find("no cells"), std::string::npos) << e.err;
  EXPECT_EQ(test::run_hexflow({"check", path("absent.mesh")}).code, 1);
  EXPECT_EQ(test::run_hexflow({"check", write("ok.mesh", two_cubes()), "--no-such-option"}).code, 2);
  EXPECT_EQ(test::run_hexflow({"check", path("ok.mesh"), "--volume-tolerance", "-1"}).code, 2);
  const test::CliRun r = test::run_hexflow({"check", path("ok.mesh"), "--ref", path("absent.off")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("absent.off"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hexflow
