#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hexflow/cli.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

using test::CliRun;
CliRun run(std::vector<std::string> args) { return test::run_hexflow(std::move(args)); }

// A user-facing error is exactly one line.
void expect_one_line_error(const CliRun& r, int code, const std::string& needle) {
  EXPECT_EQ(r.code, code) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

class Cli : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::string write_box_off(const std::string& name = "box.off") const {
    io::write_off(dir / name, datasets::make_model("box", 0.5).surface, {});
    return path(name);
  }
  std::string write_grid_mesh(const std::string& name = "grid.mesh") const {
    io::write_medit(dir / name, to_hexdom(datasets::make_structured_grid(2, 2, 2)), {});
    return path(name);
  }
};

TEST_F(Cli, VersionAndHelp) {
  CliRun v = run({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("hexflow 0."), std::string::npos);
  CliRun h = run({"--help"});
  EXPECT_EQ(h.code, 0);
  for (const char* sub : {"info", "convert", "tetrahedralize", "gen", "--threads"})
    EXPECT_NE(h.out.find(sub), std::string::npos) << sub;
  CliRun hs = run({"tetrahedralize", "--help"});
  EXPECT_EQ(hs.code, 0);
  EXPECT_NE(hs.out.find("--size"), std::string::npos) << hs.out;
  EXPECT_NE(hs.out.find("--force"), std::string::npos);
  // Option ranges as people write them, in every subcommand's help (std::to_string printed
  // 1e300 as 300 digits and 1e-6 as 0.000001).
  for (const char* sub : {"mesh", "points", "frames", "recombine", "check", "gen", "tetrahedralize"}) {
    const CliRun r = run({sub, "--help"});
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_EQ(r.out.find(".00000"), std::string::npos) << sub << ": " << r.out;
    EXPECT_EQ(r.out.find("000000000000"), std::string::npos) << sub << ": " << r.out;
  }
  EXPECT_NE(run({"check", "--help"}).out.find("--epsilon FLOAT:[1e-06, 10]"), std::string::npos);
}

TEST_F(Cli, UnknownOptionSubcommandAndMissingArguments) {
  expect_one_line_error(run({"info", "--bogus", "x.mesh"}), 2, "--bogus");
  expect_one_line_error(run({"frobnicate"}), 2, "frobnicate");
  expect_one_line_error(run({}), 2, "ubcommand");
  expect_one_line_error(run({"tetrahedralize", "in.off"}), 2, "--output");
  expect_one_line_error(run({"info", write_grid_mesh(), "--threads", "0"}), 2, "--threads");
  expect_one_line_error(run({"info", path("x.xyz")}), 2, "unknown mesh format");
}

TEST_F(Cli, MissingFileNamesTheFile) { expect_one_line_error(run({"info", path("absent.mesh")}), 1, "absent.mesh"); }

TEST_F(Cli, InfoOnAVolumeMesh) {
  CliRun r = run({"info", write_grid_mesh(), "--threads", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("tetrahedra:       48"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vertices:         27"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volume:           8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("48 positive, 0 inverted, 0 degenerate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed:         yes"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoCountsInvertedAndDegenerateTets) {
  TetMesh m = datasets::make_structured_grid(2, 2, 2);
  std::swap(m.tets[5][0], m.tets[5][1]);
  m.points.push_back((m.points[0] + m.points[1]) / 2);  // flat tet on the edge 0-1
  m.tets.push_back({0, 1, static_cast<index_t>(m.points.size() - 1), 3});
  io::write_medit(dir / "bad.mesh", to_hexdom(m), {});
  CliRun r = run({"info", path("bad.mesh")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("47 positive, 1 inverted, 1 degenerate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first inverted:   tetrahedron 5"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoCountsVerticesUsedByAnyCellType) {
  io::write_medit(dir / "hexes.mesh", datasets::make_hex_grid(2, 2, 2), {});
  CliRun r = run({"info", path("hexes.mesh")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("hexahedra:        8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("unused vertices:  0"), std::string::npos) << r.out;
}

TEST_F(Cli, InfoOnASurface) {
  CliRun r = run({"info", write_box_off()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("enclosed volume:  2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solid boundary:   yes"), std::string::npos) << r.out;
}

TEST_F(Cli, ConvertRoundTripsAndNeverOverwritesWithoutForce) {
  const std::string grid = write_grid_mesh();
  ASSERT_EQ(run({"convert", grid, path("g.msh")}).code, 0);
  ASSERT_EQ(run({"convert", path("g.msh"), path("g.vtu")}).code, 0);
  ASSERT_EQ(run({"convert", path("g.vtu"), path("g2.mesh")}).code, 0);
  EXPECT_EQ(io::read_medit(grid).mesh.tets, io::read_medit(path("g2.mesh")).mesh.tets);
  const std::string before = test::read_file(path("g.msh"));
  expect_one_line_error(run({"convert", grid, path("g.msh")}), 1, "--force");
  EXPECT_EQ(test::read_file(path("g.msh")), before);
  EXPECT_EQ(run({"convert", grid, path("g.msh"), "--force"}).code, 0);
  expect_one_line_error(run({"convert", grid, path("no/such/dir/g.msh")}), 1, "g.msh");
}

TEST_F(Cli, ConvertVolumeToSurfaceWritesTheBoundary) {
  CliRun r = run({"convert", write_grid_mesh(), path("b.stl")});
  ASSERT_EQ(r.code, 0) << r.err;
  const TriSurface s = io::read_stl(path("b.stl"));
  EXPECT_EQ(s.tris.size(), 4u * 12);
  EXPECT_TRUE(check_surface(s).is_closed_solid_boundary());
}

// A hex mesh's boundary: each quad fanned around its centroid (4 triangles), the vertices
// compacted to those used; a mesh without volume cells is refused, not written empty.
TEST_F(Cli, ConvertHexMeshToSurfaceAndRefuseEmptyOnes) {
  HexDomMesh hexes;
  for (int k = 0; k < 12; ++k) hexes.points.push_back(Vec3(k % 3, k / 3 % 2, k / 6));  // 2 x 1 x 1 unit hexes
  hexes.hexes = {{0, 1, 4, 3, 6, 7, 10, 9}, {1, 2, 5, 4, 7, 8, 11, 10}};
  io::write_medit(dir / "h.mesh", hexes, {});
  CliRun r = run({"convert", path("h.mesh"), path("h.off")});
  ASSERT_EQ(r.code, 0) << r.err;
  const TriSurface s = io::read_off(path("h.off"));
  EXPECT_EQ(s.tris.size(), 10u * 4);            // 10 boundary quads
  EXPECT_EQ(s.points.size(), 12u + 10u);        // corners and quad centroids
  const SurfaceCheck c = check_surface(s);
  EXPECT_TRUE(c.is_closed_solid_boundary());
  EXPECT_NEAR(c.signed_volume, 2.0, 1e-12);
  HexDomMesh empty;
  empty.points = hexes.points;
  io::write_medit(dir / "e.mesh", empty, {});
  expect_one_line_error(run({"convert", path("e.mesh"), path("e.vtu")}), 1, "no volume cells");
  EXPECT_FALSE(std::filesystem::exists(path("e.vtu")));
}

// A file name with a line break (or another control byte) still gives a one-line error: the
// break is written as \n.
TEST_F(Cli, ErrorsStayOneLineWhateverTheFileName) {
  const std::string name = path("two\nlines\x01.off");
  test::write_file(name, "OFF\n3 1 0\n0 0 0\n");
  const CliRun r = run({"info", name});
  expect_one_line_error(r, 1, "two\\nlines\\x01.off");
  expect_one_line_error(run({"no\nsuch"}), 2, "no\\nsuch");
}

// -q on any command: nothing on stdout, the same exit code and output file.
TEST_F(Cli, QuietOnEveryCommand) {
  const CliRun gen = run({"gen", "box", "-o", path("q.off"), "-q"});
  EXPECT_EQ(gen.code, 0) << gen.err;
  EXPECT_TRUE(gen.out.empty()) << gen.out;
  EXPECT_TRUE(std::filesystem::exists(path("q.off")));
  const CliRun rec = run({"recombine", write_grid_mesh(), "-o", path("r.mesh"), "--quiet"});
  EXPECT_EQ(rec.code, 0) << rec.err;
  EXPECT_TRUE(rec.out.empty()) << rec.out;
  const CliRun bad = run({"info", path("missing.off"), "-q"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_FALSE(bad.err.empty());  // errors still say why
}

TEST_F(Cli, TetrahedralizeABox) {
  CliRun r = run({"tetrahedralize", write_box_off(), "-o", path("box.mesh"), "--size", "0.25"});
  ASSERT_EQ(r.code, 0) << r.err;
  const io::VolumeFile f = io::read_medit(path("box.mesh"));
  TetMesh m = to_tet_mesh(f.mesh);
  EXPECT_NEAR(total_volume(m), 2.0, 1e-12);
  EXPECT_EQ(classify_tets(m).positive, m.tets.size());
  expect_one_line_error(run({"tetrahedralize", path("box.off"), "-o", path("box.mesh")}), 1, "already exists");
}

TEST_F(Cli, TetrahedralizeRejectsOpenAndNonManifoldSurfaces) {
  TriSurface open = datasets::make_model("box", 0.5).surface;
  open.tris.pop_back();
  io::write_off(dir / "open.off", open, {});
  expect_one_line_error(run({"tetrahedralize", path("open.off"), "-o", path("o.mesh")}), 1, "open.off");
  expect_one_line_error(run({"tetrahedralize", path("open.off"), "-o", path("o.mesh")}), 1, "open");
  EXPECT_FALSE(std::filesystem::exists(path("o.mesh")));

  TriSurface nm = datasets::make_model("box", 0.5).surface;
  nm.tris.push_back(nm.tris[0]);
  nm.tris.push_back({nm.tris[0][0], nm.tris[0][2], nm.tris[0][1]});
  io::write_off(dir / "nm.off", nm, {});
  expect_one_line_error(run({"tetrahedralize", path("nm.off"), "-o", path("nm.mesh")}), 1, "non-manifold");
}

TEST_F(Cli, TetrahedralizeRejectsEmptySurface) {
  test::write_file(dir / "empty.off", "OFF\n0 0 0\n");
  const CliRun r = run({"tetrahedralize", path("empty.off"), "-o", path("e.mesh")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("empty.off"), std::string::npos) << r.err;
}

TEST_F(Cli, FramesWritesTheFieldAndAReport) {
  CliRun r = run({"frames", write_box_off(), "-o", path("f.vtu"), "--report", path("f.json"), "--size", "0.3"});
  ASSERT_EQ(r.code, 0) << r.err;
  const io::VolumeFile f = io::read_vtu(path("f.vtu"));
  EXPECT_GT(f.mesh.tets.size(), 0u);
  const std::string vtu = test::read_file(path("f.vtu"));
  for (const char* name : {"axis0", "axis1", "axis2", "size", "kind", "ff_singular"})
    EXPECT_NE(vtu.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  const auto j = nlohmann::json::parse(test::read_file(path("f.json")));
  EXPECT_EQ(j["input"]["tets"].get<std::size_t>(), f.mesh.tets.size());
  EXPECT_EQ(j["input"]["vertices"].get<std::size_t>(), f.mesh.points.size());
  EXPECT_EQ(j["frame_field"]["singular_tets"].get<std::size_t>(), 0u);  // a box has none
  EXPECT_LE(j["frame_field"]["energy_final"].get<double>(), j["frame_field"]["energy_initial"].get<double>());
  EXPECT_GE(j["timings_s"]["total"].get<double>(), j["timings_s"]["frame_field"].get<double>());
}

TEST_F(Cli, PointsOnABoxAreItsLattice) {
  // A 2 x 1 x 1 box, unstructured tets, aligned frames of size 0.25: P is the 9 x 5 x 5 lattice.
  const std::string box = write_box_off();
  CliRun r = run({"points", box, "-o", path("p.xyz"), "--size", "0.25", "--report", path("p.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(test::read_file(path("p.xyz")));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line[0], '#');
  std::size_t n = 0, boundary = 0;
  double x, y, z;
  int on, regular;
  while (in >> x >> y >> z >> on >> regular) {
    ++n;
    boundary += static_cast<std::size_t>(on);
    EXPECT_EQ(regular, 1);
    for (double c : {x, y, z}) EXPECT_NEAR(c * 4, std::round(c * 4), 1e-6);
  }
  EXPECT_EQ(n, 9u * 5u * 5u);
  EXPECT_EQ(boundary, 9u * 5u * 5u - 7u * 3u * 3u);
  const auto j = nlohmann::json::parse(test::read_file(path("p.json")));
  EXPECT_EQ(j["points"]["count"].get<std::size_t>(), n);
  EXPECT_EQ(j["singularities"]["ff_singular_tets"].get<std::size_t>(), 0u);
  EXPECT_TRUE(j["pgp"]["converged"].get<bool>());
  EXPECT_DOUBLE_EQ(j["curl_correction"]["tolerance"].get<double>(), 5e-4);
  for (const char* stage : {"frame_field", "curl_correction", "pgp", "pointset", "total"})
    EXPECT_TRUE(j["timings_s"].contains(stage)) << stage;
  // Never overwritten without --force; the output must be .xyz.
  expect_one_line_error(run({"points", box, "-o", path("p.xyz")}), 1, "p.xyz");
  expect_one_line_error(run({"points", box, "-o", path("p.mesh")}), 2, "p.mesh");
  EXPECT_EQ(j["singularities"]["pgp_singular_tets_without_curl_correction"].get<std::size_t>(), 0u);
  // The same set for ParaView: one vertex cell per point.
  r = run({"points", box, "-o", path("p.vtu"), "--size", "0.25"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string vtu = test::read_file(path("p.vtu"));
  EXPECT_NE(vtu.find("NumberOfPoints=\"225\" NumberOfCells=\"225\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"on_boundary\""), std::string::npos);
  expect_one_line_error(run({"points", box, "-o", path("q.xyz"), "--gamma", "-1"}), 2, "gamma");
  expect_one_line_error(run({"points", box, "-o", path("q.xyz"), "--curl-tolerance", "0"}), 2, "curl-tolerance");
  expect_one_line_error(run({"points", box, "-o", path("q.xyz"), "--curl-tolerance", "nan"}), 2, "curl-tolerance");
  EXPECT_EQ(j["pgp"]["solver"].get<std::string>(), "multigrid");
  EXPECT_FALSE(j["pgp"]["jacobi_fallback"].get<bool>());
  // The Jacobi-preconditioned PGP gives the same lattice; an unknown solver is a usage error.
  r = run({"points", box, "-o", path("j.xyz"), "--size", "0.25", "--pgp-solver", "jacobi", "--report", path("j.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto jj = nlohmann::json::parse(test::read_file(path("j.json")));
  EXPECT_EQ(jj["pgp"]["solver"].get<std::string>(), "jacobi");
  EXPECT_EQ(jj["points"]["count"].get<std::size_t>(), n);
  EXPECT_EQ(jj["points"]["boundary"].get<std::size_t>(), boundary);
  expect_one_line_error(run({"points", box, "-o", path("q.xyz"), "--pgp-solver", "amg"}), 2, "pgp-solver");
  // Both curl solvers; on this box the field is closed and neither iterates.
  EXPECT_EQ(j["curl_correction"]["solver"].get<std::string>(), "cgmn");
  r = run({"points", box, "-o", path("l.xyz"), "--size", "0.25", "--curl-solver", "cgls", "--report", path("l.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto jl = nlohmann::json::parse(test::read_file(path("l.json")));
  EXPECT_EQ(jl["curl_correction"]["solver"].get<std::string>(), "cgls");
  EXPECT_EQ(jl["points"]["count"].get<std::size_t>(), n);
  expect_one_line_error(run({"points", box, "-o", path("q.xyz"), "--curl-solver", "cg"}), 2, "curl-solver");
}

TEST_F(Cli, FramesSizeFieldErrors) {
  const std::string mesh = write_grid_mesh();
  EXPECT_EQ(run({"frames", mesh, "-o", path("a.vtu"), "--size-field", "linear:x:0.5:1"}).code, 0);
  expect_one_line_error(run({"frames", mesh, "-o", path("b.vtu"), "--size-field", "linear:w:1:2"}), 2, "linear");
  test::write_file(dir / "sizes.txt", "1\n2\nnan\n");
  expect_one_line_error(run({"frames", mesh, "-o", path("c.vtu"), "--size-field", path("sizes.txt")}), 1,
                        "sizes.txt: line 3");
  test::write_file(dir / "short.txt", "1 2 3\n");
  expect_one_line_error(run({"frames", mesh, "-o", path("d.vtu"), "--size-field", path("short.txt")}), 1,
                        "3 sizes for 27 vertices");
  expect_one_line_error(run({"frames", mesh, "-o", path("e.mesh")}), 2, ".vtu");
}

TEST_F(Cli, PipelineInputsAreValidated) {
  // Empty mesh.
  test::write_file(dir / "empty.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n0\nEnd\n");
  expect_one_line_error(run({"frames", path("empty.mesh"), "-o", path("x.vtu")}), 1, "no tetrahedra");
  // A mesh whose tets are all inverted is a convention and gets reoriented ...
  TetMesh m = datasets::make_structured_grid(2, 2, 2);
  for (Tet& t : m.tets) std::swap(t[0], t[1]);
  io::write_medit(dir / "neg.mesh", to_hexdom(m), {});
  EXPECT_EQ(run({"frames", path("neg.mesh"), "-o", path("neg.vtu")}).code, 0);
  // ... but one inverted tet among positive ones is an error naming it.
  std::swap(m.tets[0][0], m.tets[0][1]);
  for (std::size_t t = 0; t < 9; ++t) std::swap(m.tets[t][0], m.tets[t][1]);
  io::write_medit(dir / "mixed.mesh", to_hexdom(m), {});
  expect_one_line_error(run({"frames", path("mixed.mesh"), "-o", path("m.vtu")}), 1, "tetrahedron 1");
  // Degenerate tet.
  TetMesh d = datasets::make_structured_grid(2, 2, 2);
  d.tets[4][3] = d.tets[4][2];
  io::write_medit(dir / "deg.mesh", to_hexdom(d), {});
  expect_one_line_error(run({"frames", path("deg.mesh"), "-o", path("d.vtu")}), 1, "tetrahedron 4");
  // Overlapping (duplicated) tets.
  TetMesh o = datasets::make_structured_grid(2, 2, 2);
  o.tets.push_back(o.tets[20]);
  io::write_medit(dir / "dup.mesh", to_hexdom(o), {});
  expect_one_line_error(run({"frames", path("dup.mesh"), "-o", path("o.vtu")}), 1, "three or more");
  // A truncated file names its line.
  test::write_file(dir / "cut.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n");
  expect_one_line_error(run({"info", path("cut.mesh")}), 1, "cut.mesh");
  // NaN coordinates name the line.
  test::write_file(dir / "nan.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\nnan 0 0 0\nEnd\n");
  expect_one_line_error(run({"info", path("nan.mesh")}), 1, "line 5");
}

TEST_F(Cli, GenListsAndWritesModels) {
  CliRun l = run({"gen", "--list"});
  EXPECT_EQ(l.code, 0);
  EXPECT_NE(l.out.find("lblock"), std::string::npos);
  CliRun g = run({"gen", "lblock", "-o", path("l.obj")});
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_NEAR(enclosed_volume(io::read_obj(path("l.obj"))), 3.0, 1e-12);
  expect_one_line_error(run({"gen", "teapot", "-o", path("t.obj")}), 2, "teapot");
}

}  // namespace
}  // namespace hexflow
