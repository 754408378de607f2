// `hexflow mesh`, the whole pipeline: exact hex counts on the catalog's lattice-aligned models,
// the report and the dump, identical output at 1 and 2 threads, and one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hexflow/cli.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/box_surface.h"
#include "support/cad_cylinder.h"
#include "support/cli_run.h"
#include "hexflow/graph/pipeline.h"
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

// Verdict's hex scaled Jacobian (the 8 corners and the centre), written out again for the recount.
double scaled_jacobian(const std::vector<Vec3>& p, const Hex& h) {
  static constexpr int nb[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7}, {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  auto det = [](Vec3 a, Vec3 b, Vec3 c) {
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    if (la == 0 || lb == 0 || lc == 0) return 0.0;
    return (a / la).dot((b / lb).cross(c / lc));
  };
  double sj = 1e300;
  for (int k = 0; k < 8; ++k)
    sj = std::min(sj, det(p[h[nb[k][0]]] - p[h[k]], p[h[nb[k][1]]] - p[h[k]], p[h[nb[k][2]]] - p[h[k]]));
  auto P = [&](int i) { return p[h[i]]; };
  const Vec3 x1 = (P(1) - P(0)) + (P(2) - P(3)) + (P(5) - P(4)) + (P(6) - P(7));
  const Vec3 x2 = (P(3) - P(0)) + (P(2) - P(1)) + (P(7) - P(4)) + (P(6) - P(5));
  const Vec3 x3 = (P(4) - P(0)) + (P(5) - P(1)) + (P(6) - P(2)) + (P(7) - P(3));
  return std::min(sj, det(x1, x2, x3));
}

struct Recount {
  double sj_avg = 0, sj_min = 1, hvol = 0, volume = 0;
};
Recount recount(const HexDomMesh& m) {
  Recount r;
  double hex_volume = 0;
  for (const Hex& h : m.hexes) {
    const double sj = scaled_jacobian(m.points, h);
    r.sj_avg += sj / static_cast<double>(m.hexes.size());
    r.sj_min = std::min(r.sj_min, sj);
    hex_volume += cell_volume(CellType::Hex, m.points, h);
  }
  r.volume = census_cell_volumes(m).total_volume;
  r.hvol = 100 * hex_volume / r.volume;
  return r;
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
  // The report's keys of issue 8, with the exact values of a lattice.
  EXPECT_EQ(j["output"]["hexahedra"].get<std::size_t>(), 128u);
  for (const char* k : {"prisms", "pyramids", "tetrahedra"}) EXPECT_EQ(j["output"][k].get<std::size_t>(), 0u) << k;
  EXPECT_EQ(j["output"]["vertices"].get<std::size_t>(), 225u);
  EXPECT_DOUBLE_EQ(j["output"]["hnbr"].get<double>(), 100.0);
  EXPECT_NEAR(j["output"]["hvol"].get<double>(), 100.0, 1e-9);
  for (const char* k : {"sj_avg", "sj_min"}) EXPECT_NEAR(j["output"][k].get<double>(), 1.0, 1e-6) << k;
  EXPECT_NEAR(j["output"]["sj_std"].get<double>(), 0.0, 1e-6);
  EXPECT_GT(j["input"]["tets"].get<std::size_t>(), 0u);
  EXPECT_TRUE(j["input"]["from_surface"].get<bool>());
  EXPECT_GT(j["input"]["avg_edge"].get<double>(), 0.0);
  for (const char* d : {"dist1", "dist2"}) {
    ASSERT_EQ(j["hausdorff"][d].size(), 2u) << d;
    EXPECT_GE(j["hausdorff"][d][0].get<double>(), 0.0) << d;
  }
  EXPECT_LT(j["hausdorff"]["dist2"][1].get<double>(), 1e-7);
  EXPECT_EQ(j["singular_tets"]["ff"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["singular_tets"]["pgp"].get<std::size_t>(), 0u);
  for (const char* k : {"tet_input", "frame_field", "curl_correction", "pgp", "pointset", "refine", "tet2hex", "total"})
    EXPECT_GE(j["timings_s"][k].get<double>(), 0.0) << k;
  EXPECT_GE(j["timings_s"]["total"].get<double>(), j["timings_s"]["tet2hex"].get<double>());
  // The parts of the refinement and T' stages fit inside them.
  const auto& sub = j["substage_timings_s"];
  const auto& stage = j["stage_timings_s"];
  for (const char* k : {"restricted_delaunay", "hausdorff_distances", "tetgen_t_prime"}) EXPECT_GT(sub[k].get<double>(), 0.0) << k;
  EXPECT_LE(sub["restricted_delaunay"].get<double>() + sub["hausdorff_distances"].get<double>(),
            stage["refinement"].get<double>());
  EXPECT_LE(sub["tetgen_t_prime"].get<double>(), stage["tprime"].get<double>());
  EXPECT_GT(j["peak_memory_bytes"].get<std::size_t>(), std::size_t{1} << 20);
  EXPECT_GE(j["threads"].get<int>(), 1);
  EXPECT_DOUBLE_EQ(j["options"]["gamma"].get<double>(), 0.35);
  EXPECT_DOUBLE_EQ(j["options"]["epsilon"].get<double>(), 0.2);
  EXPECT_TRUE(j["options"]["curl_correction"].get<bool>());
  EXPECT_DOUBLE_EQ(j["options"]["curl_tolerance"].get<double>(), 5e-4);
  EXPECT_EQ(j["options"]["curl_solver"].get<std::string>(), "cgmn");
  EXPECT_EQ(j["point_set"]["curl_correction"]["solver"].get<std::string>(), "cgmn");
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["check"]["ok"].get<bool>());
  EXPECT_EQ(j["check"]["boundary_quads"].get<std::size_t>(), 2u * (8 * 4 + 8 * 4 + 4 * 4));
  EXPECT_EQ(j["point_set"]["points"]["count"].get<std::size_t>(), 225u);
  EXPECT_EQ(j["tprime"]["steiner_points"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["refinement"]["refinement_points"].get<std::size_t>(), 0u);
  for (const char* f : {"frames.vtu", "points.xyz", "border.obj", "tprime.mesh"})
    EXPECT_TRUE(std::filesystem::exists(dir / "stages" / f)) << f;
  // The output is T' regrouped: every tet of T' in exactly one hex, T's volume to rounding.
  const auto& part = j["check"]["partition"];
  EXPECT_EQ(part["reference_tets"].get<std::size_t>(), j["tprime"]["tets"].get<std::size_t>());
  EXPECT_LE(part["relative_difference"].get<double>(), 1e-12);
  EXPECT_NEAR(part["volume_as_tets"].get<double>(), 2.0, 1e-9);
  const CliRun c = hexflow_cli({"check", path("box.mesh"), "--tets", (dir / "stages" / "tprime.mesh").string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("partition: " + std::to_string(part["reference_tets"].get<std::size_t>()) + " reference tets"),
            std::string::npos)
      << c.out;
  // One progress line per stage (not a terminal), then the Table I row.
  EXPECT_NE(r.out.find("[13/13] check"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Hnbr"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("128 hexahedra"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("peak memory"), std::string::npos) << r.out;
}

TEST_F(MeshCli, LBlockIsAllHexesWithItsConcaveEdge) {
  const CliRun r = hexflow_cli({"mesh", model("lblock", 0.25), "-o", path("l.vtu"), "--size", "0.25", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  expect_all_hexes(io::read_vtu(path("l.vtu")).mesh, 3u * 64u, 3.0);
  // The lattice passes the check against the input, volume to 1e-6 (the lattice is exact to the
  // frame field's tolerance, not to rounding).
  const CliRun check = hexflow_cli({"check", path("l.vtu"), "--ref", path("lblock.off"), "--volume-tolerance", "1e-6"});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("0 quads against two triangles"), std::string::npos) << check.out;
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
    for (const char* k : {"timings_s", "stage_timings_s", "substage_timings_s", "delaunay_slabs", "threads", "peak_memory_bytes"})
      j->erase(k);
    (*j)["options"].erase("output");
  }
  EXPECT_EQ(j1, j2);
  // The written mesh passes `hexflow check` against the input surface (volume within the
  // default 5%: here 1.7%, the border at h = 0.25 cutting the input's facets by up to 0.5% of the
  // diagonal).
  const CliRun check = hexflow_cli({"check", path("c1.msh"), "--ref", in});
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  // Quality floors, set from measurement: this coarse cylinder (h = 0.25, 8 hexes across, 624
  // cells) gave Hnbr 56.8, Hvol 87.2, SJ avg 0.979, min 0.762 on 2026-12-14 (at 41 k input tets,
  // h = 0.1: 80.7 / 97.1 / 0.981 / 0.64). The margins (about 10% of the measured shortfall from
  // 100%) absorb other compilers' rounding, which moves a few cells between templates; a drop
  // below them is a regression of the method, not noise.
  const auto& o = j1["output"];
  EXPECT_GT(o["hnbr"].get<double>(), 50.0);
  EXPECT_GT(o["hvol"].get<double>(), 82.0);
  EXPECT_GT(o["sj_avg"].get<double>(), 0.96);
  EXPECT_GT(o["sj_min"].get<double>(), 0.5);
  // The report against an independent recount from the written file.
  const HexDomMesh m = io::read_gmsh(path("c1.msh")).mesh;
  EXPECT_EQ(o["hexahedra"].get<std::size_t>(), m.hexes.size());
  EXPECT_EQ(o["prisms"].get<std::size_t>(), m.prisms.size());
  EXPECT_EQ(o["pyramids"].get<std::size_t>(), m.pyramids.size());
  EXPECT_EQ(o["tetrahedra"].get<std::size_t>(), m.tets.size());
  EXPECT_EQ(o["vertices"].get<std::size_t>(), m.points.size() - count_unreferenced_vertices(m));
  EXPECT_NEAR(o["hnbr"].get<double>(), 100.0 * static_cast<double>(m.hexes.size()) / static_cast<double>(m.num_cells()), 1e-9);
  const Recount rc = recount(m);
  EXPECT_NEAR(o["sj_avg"].get<double>(), rc.sj_avg, 1e-6);
  EXPECT_NEAR(o["sj_min"].get<double>(), rc.sj_min, 1e-6);
  // The report's Hvol counts a hex by its tets, the recount by its faces fanned from their
  // centroids: the two differ by the warp of the quads only.
  EXPECT_NEAR(o["hvol"].get<double>(), rc.hvol, 0.5);
  EXPECT_NEAR(j1["check"]["volume"].get<double>(), rc.volume, 1e-9 * rc.volume);
  // Prisms, pyramids, tets and merged slivers too: T' regrouped exactly.
  EXPECT_LE(j1["check"]["partition"]["relative_difference"].get<double>(), 1e-12);
  EXPECT_NEAR(j1["check"]["partition"]["volume_as_tets"].get<double>(), j1["tprime"]["volume"].get<double>(),
              1e-12 * j1["tprime"]["volume"].get<double>());
}

// A surface triangulated coarsely (a CAD cylinder: average edge 1.6 at radius 1) is
// tetrahedralized at the hex size asked for, not at its average edge: on tets of about 1.1 the
// parameterization at 0.25 left 36% hexes by count (7300 tets); now 51% on tets of about 0.2.
TEST_F(MeshCli, CoarseSurfaceIsTetrahedralizedAtTheHexSize) {
  const std::string in = path("cad.off");
  io::write_off(in, test::cad_cylinder(24, 1, 3), {});
  const CliRun r = hexflow_cli({"mesh", in, "-o", path("cad.mesh"), "--size", "0.25", "--quiet", "--report", path("cad.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_file(path("cad.json")));
  EXPECT_LT(j["input"]["avg_edge"].get<double>(), 0.3);
  EXPECT_GT(j["output"]["hnbr"].get<double>(), 45.0);
  EXPECT_GT(j["output"]["hvol"].get<double>(), 78.0);
  EXPECT_TRUE(j["ok"].get<bool>());
}

// CAD exports at their defaults: a 12-triangle box gets half its volume / area (2 x 1 x 1: 0.1),
// exactly 20 x 10 x 10 hexes; the fan-capped cylinder (average edge 1.6 against a radius of 1,
// refused by the check at that size) meshes; the summary says which size it took and why.
TEST_F(MeshCli, CadSurfacesMeshAtTheirDefaults) {
  const std::string box = path("box12.off");
  io::write_off(box, test::box_surface(Vec3(0, 0, 0), Vec3(2, 1, 1)), {});
  const CliRun rb = hexflow_cli({"mesh", box, "-o", path("box12.mesh"), "--report", path("box12.json")});
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_NE(rb.out.find("note: size 0.1 by default"), std::string::npos) << rb.out;
  const HexDomMesh m = io::read_medit(path("box12.mesh")).mesh;
  EXPECT_EQ(m.hexes.size(), 2000u);
  EXPECT_EQ(m.num_cells(), 2000u);
  const auto jb = nlohmann::json::parse(test::read_file(path("box12.json")));
  EXPECT_DOUBLE_EQ(jb["input"]["coarse_surface_default_size"]["size"].get<double>(), 0.1);
  EXPECT_EQ(jb["options"]["size"], "default");
  // `hexflow check --ref` bounds the distance by the same default: 0.2 x 0.1 (not x 1.14).
  const CliRun rk = hexflow_cli({"check", path("box12.mesh"), "--ref", box, "--report", path("box12_check.json")});
  ASSERT_EQ(rk.code, 0) << rk.err;
  const auto jk = nlohmann::json::parse(test::read_file(path("box12_check.json")));
  EXPECT_NEAR(jk["boundary_distance"]["bound"].get<double>(), 0.02, 1e-12);

  const std::string cyl = path("cyl.off");
  io::write_off(cyl, test::cad_cylinder(24, 1, 3), {});
  const CliRun rc = hexflow_cli({"mesh", cyl, "-o", path("cyl.mesh"), "--quiet", "--report", path("cyl.json")});
  ASSERT_EQ(rc.code, 0) << rc.err;
  const auto jc = nlohmann::json::parse(test::read_file(path("cyl.json")));
  EXPECT_NEAR(jc["input"]["coarse_surface_default_size"]["size"].get<double>(), 0.186, 0.001);
  EXPECT_GT(jc["output"]["hnbr"].get<double>(), 55.0);  // 70.7 (with TetGen's own splits: 34)
  EXPECT_GT(jc["output"]["hexahedra"].get<int>(), 1000);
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
  // Bad options: exit 2, one line naming the option (NaN is no number).
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--size", "-1"}), 2, "--size");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--epsilon", "nan"}), 2, "--epsilon");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--gamma", "inf"}), 2, "--gamma");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--no-such-option"}), 2, "--no-such-option");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--size-field", "linear:q:1:2"}), 2, "linear:q:1:2");
  one_line(hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--size-field", path("absent.txt")}), 1, "absent.txt");
  // Bad files: exit 1, one line naming the file and the place.
  auto write_text = [&](const std::string& name, const std::string& text) {
    std::ofstream(path(name)) << text;
    return path(name);
  };
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n";
  one_line(hexflow_cli({"mesh", write_text("cut.mesh", head + "0 0 1 0\nTetrahedra\n1\n1 2 3\n"), "-o", path("o.mesh")}),
           1, "cut.mesh: line 10");
  one_line(hexflow_cli({"mesh", write_text("nan.mesh", head + "nan 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n"), "-o",
                        path("o.mesh")}),
           1, "nan.mesh");
  // A single tet is valid input but too small for any hex: the error names the stage.
  one_line(hexflow_cli({"mesh", write_text("one.mesh", head + "0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n"), "-o",
                        path("o.mesh")}),
           1, "one.mesh: refinement:");
  EXPECT_FALSE(std::filesystem::exists(dir / "o.mesh"));
  // An open surface: one line naming the problem, no output left behind.
  TriSurface open = datasets::make_model("box", 0.5).surface;
  open.tris.pop_back();
  io::write_off(dir / "open.off", open, {});
  const CliRun r = hexflow_cli({"mesh", path("open.off"), "-o", path("open.mesh")});
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "open.mesh"));
}

// A run that fails still writes its report when one was asked for ("ok": false and the error),
// so that a script never reads an older run's report as this one's; without --force an existing
// report stops the run before it starts and is left as it was.
TEST_F(MeshCli, FailedRunReplacesTheReportWithItsError) {
  const std::string one = path("one.mesh");
  std::ofstream(one) << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                        "Tetrahedra\n1\n1 2 3 4 0\nEnd\n";
  const std::string report = path("r.json");
  std::ofstream(report) << "{\"ok\": true, \"stale\": 1}\n";
  const CliRun kept = hexflow_cli({"mesh", one, "-o", path("o.mesh"), "--report", report});
  EXPECT_EQ(kept.code, 1);
  EXPECT_NE(kept.err.find("r.json"), std::string::npos) << kept.err;
  EXPECT_EQ(test::read_file(report), "{\"ok\": true, \"stale\": 1}\n");

  const CliRun failed = hexflow_cli({"mesh", one, "-o", path("o.mesh"), "--report", report, "--force"});
  EXPECT_EQ(failed.code, 1);
  const auto j = nlohmann::json::parse(test::read_file(report));
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_FALSE(j.contains("stale"));
  EXPECT_EQ(j["input"].get<std::string>(), one);
  EXPECT_NE(j["error"].get<std::string>().find("one.mesh: refinement:"), std::string::npos) << j.dump();
  EXPECT_EQ(j["error"].get<std::string>() + "\n", failed.err.substr(failed.err.find(one)));
  EXPECT_FALSE(std::filesystem::exists(dir / "o.mesh"));

  // The same for the stage commands, on a truncated file.
  std::ofstream(path("cut.mesh")) << "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n";
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"frames", path("cut.mesh"), "-o", path("f.vtu")},
        std::vector<std::string>{"points", path("cut.mesh"), "-o", path("p.xyz")},
        std::vector<std::string>{"recombine", path("cut.mesh"), "-o", path("c.mesh")}}) {
    std::vector<std::string> args = cmd;
    args.insert(args.end(), {"--report", path(cmd[0] + ".json")});
    const CliRun r = hexflow_cli(args);
    EXPECT_EQ(r.code, 1) << cmd[0];
    const auto jr = nlohmann::json::parse(test::read_file(path(cmd[0] + ".json")));
    EXPECT_FALSE(jr["ok"].get<bool>()) << cmd[0];
    EXPECT_NE(jr["error"].get<std::string>().find("cut.mesh"), std::string::npos) << cmd[0] << jr.dump();
  }
}

// --max-memory: a limit below what the input needs stops the run before the heavy stages, one
// line naming the file and the limit, nothing written; a generous one changes nothing.
TEST_F(MeshCli, MaxMemoryStopsEarlyWithoutOutput) {
  const std::string box = model("box", 0.5);
  const CliRun low = hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--max-memory", "64M"});
  EXPECT_EQ(low.code, 1) << low.err;
  EXPECT_EQ(std::count(low.err.begin(), low.err.end(), '\n'), 1) << low.err;
  EXPECT_NE(low.err.find(box), std::string::npos) << low.err;
  EXPECT_NE(low.err.find("--max-memory 64 MiB"), std::string::npos) << low.err;
  EXPECT_NE(low.err.find("before TetGen"), std::string::npos) << low.err;  // a surface: refused before it runs
  EXPECT_FALSE(std::filesystem::exists(dir / "o.mesh"));
  const CliRun ok = hexflow_cli({"mesh", box, "-o", path("o.mesh"), "--max-memory", "64G", "--quiet"});
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "o.mesh"));
  // Not a size, or no limit in disguise (0 and negative counts used to run unlimited).
  for (const char* m : {"lots", "0", "-5"}) {
    const CliRun bad = hexflow_cli({"mesh", box, "-o", path("p.mesh"), "--max-memory", m});
    EXPECT_EQ(bad.code, 2) << m << ": " << bad.err;
    EXPECT_NE(bad.err.find("--max-memory"), std::string::npos) << bad.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "p.mesh"));
  // Below a MiB the limit is said in KiB, not rounded to "0 MiB".
  const CliRun tiny = hexflow_cli({"mesh", box, "-o", path("p.mesh"), "--max-memory", "1K"});
  EXPECT_NE(tiny.err.find("--max-memory 1 KiB"), std::string::npos) << tiny.err;
  // The estimate grows with the input and stays well under the machine for 10 M tets.
  EXPECT_LT(graph::estimated_peak_bytes(10'000'000), std::size_t{16} << 30);
  EXPECT_GT(graph::estimated_peak_bytes(10'000'000), graph::estimated_peak_bytes(1'000'000));
}

}  // namespace
}  // namespace hexflow
