// Tet meshes of catalog models: --size, --tets N within 20%, and `hexflow gen` writing them.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "hexflow/cli.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/tet_adjacency.h"
#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

void expect_valid_tets(const datasets::ModelTets& r, const std::string& what) {
  ASSERT_GT(r.mesh.tets.size(), 0u) << what;
  const TetOrientation o = classify_tets(r.mesh);
  EXPECT_EQ(o.inverted + o.degenerate, 0u) << what;
  // TetGen keeps the surface (Steiner points stay on its triangles): same volume.
  const double vs = enclosed_volume(r.model.surface);
  EXPECT_NEAR(total_volume(r.mesh), vs, 1e-9 * vs) << what;
  const SurfaceCheck b = check_surface(extract_boundary(r.mesh, build_tet_adjacency(r.mesh)).surface);
  EXPECT_TRUE(b.is_closed_solid_boundary()) << what << ": " << b.first_problem();
}

struct Target {
  const char* model;
  std::size_t tets;
};
// Test names and GetParam() printouts by model and count: gtest's default shows the struct's
// bytes, a pointer among them, so the ctest names changed from build to build.
void PrintTo(const Target& t, std::ostream* os) { *os << t.model << "_" << t.tets; }

class TetTarget : public ::testing::TestWithParam<Target> {};

TEST_P(TetTarget, CountIsWithinTwentyPercent) {
  const Target t = GetParam();
  datasets::ModelTetsParams p;
  p.target_tets = t.tets;
  const datasets::ModelTets r = datasets::make_model_tets(t.model, p);
  const std::string what = std::string(t.model) + " " + std::to_string(t.tets);
  EXPECT_NEAR(double(r.mesh.tets.size()), double(t.tets), 0.2 * double(t.tets)) << what;
  EXPECT_LE(r.runs.size(), 6u) << what;
  expect_valid_tets(r, what);
}

INSTANTIATE_TEST_SUITE_P(Few, TetTarget,
                         // The engine block's target is the test below (20 k, its range's bottom; a 50 k case
                         // here cost as much again).
                         ::testing::Values(Target{"lblock", 8000}, Target{"cylinder", 30000}, Target{"tube", 12000}),
                         [](const ::testing::TestParamInfo<Target>& i) {
                           return std::string(i.param.model) + "_" + std::to_string(i.param.tets);
                         });

// The bottom of the engine block's range (issue 3: 20 k to 10 M+ tets): at 20 k tets it is meshed
// from its coarsest surface (voxel 0.18, adaptivity 0.8) and is still an engine block: the four
// bores, the crank tunnel's two ends and the crankcase opening are the seven openings of one
// cavity, genus 6 (Euler characteristic -10); the coolant channels are left out at this voxel.
TEST(ModelTets, EngineBlockReachesTwentyThousandTetsWithItsBoresAndTunnel) {
  datasets::ModelTetsParams p;
  p.target_tets = 20000;
  const datasets::ModelTets r = datasets::make_model_tets("engine_block", p);
  EXPECT_NEAR(double(r.mesh.tets.size()), 20000.0, 0.2 * 20000) << r.runs.size() << " runs, size " << r.size;
  expect_valid_tets(r, "engine_block 20000");
  const TriSurface& s = r.model.surface;
  const SurfaceCheck c = check_surface(s);
  EXPECT_EQ(static_cast<long>(s.points.size()) - static_cast<long>(c.num_edges) + static_cast<long>(s.tris.size()),
            -10);
  EXPECT_EQ(find_self_intersections(s).count, 0u);
}

// A given surface (as a file's would be) at a target count: the same search on its own volume,
// the surface kept (the same enclosed volume), deterministic.
TEST(SurfaceTets, CountIsWithinTwentyPercentOnTheGivenSurface) {
  const datasets::ModelSurface cyl = datasets::make_model("cylinder", 0.5);
  datasets::ModelTetsParams p;
  p.target_tets = 20000;
  const datasets::ModelTets r = datasets::make_surface_tets(cyl.surface, p);
  EXPECT_NEAR(double(r.mesh.tets.size()), 20000.0, 0.2 * 20000) << r.runs.size() << " runs, size " << r.size;
  EXPECT_EQ(r.model.surface.tris, cyl.surface.tris);
  EXPECT_NEAR(r.model.reference_volume, enclosed_volume(cyl.surface), 1e-12);
  expect_valid_tets(r, "cylinder surface 20000");
  EXPECT_EQ(datasets::make_surface_tets(cyl.surface, p).mesh.tets, r.mesh.tets);
  // Without a target: one run at the given size.
  datasets::ModelTetsParams q;
  q.size = 0.4;
  const datasets::ModelTets one = datasets::make_surface_tets(cyl.surface, q);
  EXPECT_EQ(one.runs.size(), 1u);
  EXPECT_EQ(one.runs[0].tets, one.mesh.tets.size());
}

TEST(SurfaceTets, RejectsAnOpenOrInvertedSurface) {
  TriSurface open = datasets::make_model("box", 0.5).surface;
  open.tris.pop_back();
  datasets::ModelTetsParams p;
  p.target_tets = 1000;
  EXPECT_THROW(datasets::make_surface_tets(open, p), GeometryError);
  TriSurface inverted = datasets::make_model("box", 0.5).surface;
  for (Tri& t : inverted.tris) std::swap(t[1], t[2]);
  EXPECT_THROW(datasets::make_surface_tets(inverted, p), GeometryError);
}

TEST(ModelTets, InitialSizeFollowsTheVolume) {
  EXPECT_NEAR(datasets::size_for_tets(8, 1000), 2 * datasets::size_for_tets(1, 1000), 1e-12);
  EXPECT_NEAR(datasets::size_for_tets(1, 8000), datasets::size_for_tets(1, 1000) / 2, 1e-12);
}

// Two sizes of the engine block where the voxel is capped (0.18) and the surface coarsens by
// adaptivity: the count falls with the size (about size^-1.6 here: the boundary, not the volume,
// sets the count at these sizes; bench/RESULTS.md has the finer sizes).
TEST(ModelTets, EngineBlockCountFallsWithTheSize) {
  datasets::ModelTetsParams a, b;
  a.size = 0.28;
  b.size = 0.36;
  const auto ra = datasets::make_model_tets("engine_block", a), rb = datasets::make_model_tets("engine_block", b);
  expect_valid_tets(ra, "engine_block 0.28");
  const double exponent = std::log(double(ra.mesh.tets.size()) / double(rb.mesh.tets.size())) / std::log(0.36 / 0.28);
  EXPECT_GT(exponent, 1.0);
  EXPECT_LT(exponent, 4.0);
  // Deterministic: the same mesh again.
  const auto again = datasets::make_model_tets("engine_block", b);
  EXPECT_EQ(again.mesh.tets, rb.mesh.tets);
  EXPECT_EQ(again.mesh.points, rb.mesh.points);
}

using test::CliRun;
CliRun run(std::vector<std::string> args) { return test::run_hexflow(std::move(args)); }

TEST(GenCommand, WritesTetMeshesThatReadBack) {
  test::TempDir dir;
  const std::string mesh = (dir / "flange.mesh").string();
  const CliRun r = run({"gen", "flange", "-o", mesh, "--size", "0.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  const io::VolumeFile f = io::read_volume(mesh);
  const TetMesh m = to_tet_mesh(f.mesh);
  EXPECT_NE(r.out.find(std::to_string(m.tets.size()) + " tetrahedra"), std::string::npos) << r.out;
  EXPECT_EQ(classify_tets(m).positive, m.tets.size());
  // Same command, same bytes (written with --force over a second file).
  const std::string again = (dir / "again.mesh").string();
  ASSERT_EQ(run({"gen", "flange", "-o", again, "--size", "0.5"}).code, 0);
  EXPECT_EQ(io::read_volume(again).mesh.tets, f.mesh.tets);

  const std::string node = (dir / "lblock.node").string();
  const CliRun t = run({"gen", "lblock", "-o", node, "--tets", "8000"});
  ASSERT_EQ(t.code, 0) << t.err;
  const std::size_t n = to_tet_mesh(io::read_volume(node).mesh).tets.size();
  EXPECT_NEAR(double(n), 8000.0, 1600.0);
  const std::string surf = (dir / "gear.off").string();
  ASSERT_EQ(run({"gen", "gear", "-o", surf, "--size", "0.1"}).code, 0);
  EXPECT_TRUE(check_surface(io::read_surface(surf)).is_closed_solid_boundary());
}

TEST(GenCommand, RejectsBadOptionCombinations) {
  test::TempDir dir;
  EXPECT_EQ(run({"gen", "box", "-o", (dir / "b.off").string(), "--tets", "100"}).code, 2);
  EXPECT_EQ(run({"gen", "box", "-o", (dir / "b.mesh").string(), "--tets", "100", "--size", "0.1"}).code, 2);
  const CliRun list = run({"gen", "--list"});
  EXPECT_EQ(list.code, 0);
  for (const char* m : {"lblock", "bracket", "flange", "gear", "elbow", "thin_wall", "engine_block"})
    EXPECT_NE(list.out.find(m), std::string::npos) << m;
}

}  // namespace
}  // namespace hexflow
