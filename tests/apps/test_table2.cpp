// hexflow-bench table2: the plan of inputs for the paper's Table II rows, and whole runs of a
// tiny table (a datasets-file row and a catalog stand-in row).
#include <gtest/gtest.h>

#include <sstream>

#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/csg_parts.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"
#include "table2.h"

namespace hexflow {
namespace {

using bench::Table2Input;

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(Table2Plan, PublishedRowsGetTheirModelOrACatalogPartInTurn) {
  test::TempDir datasets;
  test::write_file(datasets / "david.off", "");  // only their presence matters to the plan
  test::write_file(datasets / "pig.off", "");
  const auto rows = bench::read_paper_table(HEXFLOW_PAPER_TABLE2);
  ASSERT_EQ(rows.size(), 49u);
  const std::vector<Table2Input> plan = bench::plan_table2(rows, datasets.path());
  ASSERT_EQ(plan.size(), 49u);
  EXPECT_EQ(plan[0].row, "piston");
  EXPECT_EQ(plan[0].input_tets, 771242u);
  EXPECT_EQ(plan[0].vert, 37899);
  EXPECT_EQ(plan[0].paper.value("t_total"), 421.86);
  const auto& parts = datasets::csg_parts();
  std::size_t stand_ins = 0, own = 0;
  for (const Table2Input& in : plan) {
    if (in.row == "david" || in.row == "cochon") {
      EXPECT_TRUE(in.from_datasets) << in.row;
      EXPECT_EQ(in.model, (datasets / (in.row == "david" ? "david.off" : "pig.off")).string());
      ++own;
      continue;
    }
    EXPECT_FALSE(in.from_datasets) << in.row;  // skull too: absent from this folder
    EXPECT_EQ(in.model, parts[stand_ins % parts.size()].name) << in.row;
    ++stand_ins;
  }
  EXPECT_EQ(own, 2u);
  EXPECT_EQ(stand_ins, 47u);
  const auto slug = std::find_if(plan.begin(), plan.end(), [](const Table2Input& in) { return in.row == "cross 1"; });
  ASSERT_NE(slug, plan.end());
  EXPECT_EQ(slug->slug, "cross_1");
}

TEST(Table2Run, UnknownRowNameIsAnError) {
  test::TempDir dir;
  test::write_file(dir / "t.csv", "model,vert,input_tets,t_total\nslab,300,4000,10\n");
  bench::Table2Options o;
  o.datasets = dir.path();
  o.table = dir / "t.csv";
  o.only = {"slab", "slba"};
  try {
    bench::run_table2(o);
    ADD_FAILURE() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'slba'"), std::string::npos) << e.what();
  }
}

TEST(Table2Plan, RowWithoutItsCountsIsAnError) {
  test::TempDir dir;
  test::write_file(dir / "t.csv", "model,vert,input_tets,t_total\npart,100,,5\n");
  EXPECT_THROW(bench::plan_table2(bench::read_paper_table(dir / "t.csv"), dir.path()), InputError);
}

// Two rows end to end: a datasets surface (a box, as a file) and a catalog stand-in, each
// tetrahedralized to its row's tet count and meshed at its row's #vert. The CSV has both rows
// per model; a kept work folder is reused on a second run (same results, no new TetGen run).
TEST(Table2Run, MeshesEachRowAtItsSizeAndWritesBothRows) {
  test::TempDir dir;
  io::write_surface(dir / "slab.off", datasets::make_model("box", 0.25).surface, {});
  test::write_file(dir / "t.csv",
                   "# a tiny Table II\nmodel,vert,hnbr,hvol,q_avg,q_std,input_tets,t_total\n"
                   "slab,300,90,97,0.98,0.03,4000,10\nwidget,1500,80,95,0.97,0.04,60000,20\n");
  bench::Table2Options o;
  o.datasets = dir.path();
  o.table = dir / "t.csv";
  o.work = dir / "work";
  o.csv = (dir / "out.csv").string();
  ASSERT_EQ(bench::run_table2(o), 0);
  const auto rows = csv_rows(test::read_file(dir / "out.csv"));
  ASSERT_EQ(rows.size(), 5u);  // header, then ours and the paper's per model
  EXPECT_EQ(rows[1][0], "\"slab\"");
  EXPECT_EQ(rows[1][1], "hexflow");
  EXPECT_EQ(rows[1][2], "slab.off");
  EXPECT_EQ(rows[2][1], "paper");
  EXPECT_EQ(rows[3][2], datasets::csg_parts()[0].name);
  for (const std::size_t r : {1u, 3u}) {
    const double target = r == 1 ? 4000 : 60000, vert = r == 1 ? 300 : 1500;
    EXPECT_NEAR(std::stod(rows[r][3]), target, 0.2 * target) << "row " << r;
    // Output vertices near the row's #vert (h from the volume; the boundary's points on top).
    EXPECT_GT(std::stod(rows[r][4]), vert / 2) << "row " << r;
    EXPECT_LT(std::stod(rows[r][4]), 3 * vert) << "row " << r;
    EXPECT_GT(std::stod(rows[r][5]), 0) << "row " << r;  // some hexes
  }
  EXPECT_EQ(rows[2][3], "4000");
  EXPECT_EQ(rows[4][9], "20.000");
  EXPECT_TRUE(std::filesystem::exists(dir / "work" / "slab-4000.mesh"));
  // Again on the kept inputs: the same meshes, so the same counts.
  const auto first = test::read_file(dir / "work" / "slab-4000.mesh");
  o.csv = (dir / "again.csv").string();
  ASSERT_EQ(bench::run_table2(o), 0);
  EXPECT_EQ(test::read_file(dir / "work" / "slab-4000.mesh"), first);
  const auto again = csv_rows(test::read_file(dir / "again.csv"));
  ASSERT_EQ(again.size(), 5u);
  for (const std::size_t r : {1u, 3u})
    for (const std::size_t c : {3u, 4u, 5u, 6u}) EXPECT_EQ(again[r][c], rows[r][c]) << r << "," << c;
}

TEST(Table2Run, FailingRowIsReportedAndTheOthersStillRun) {
  test::TempDir dir;
  test::write_file(dir / "broken.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");  // open: no solid
  io::write_surface(dir / "slab.off", datasets::make_model("box", 0.25).surface, {});
  test::write_file(dir / "t.csv", "model,vert,input_tets,t_total\nbroken,300,4000,10\nslab,300,4000,10\n");
  bench::Table2Options o;
  o.datasets = dir.path();
  o.table = dir / "t.csv";
  o.csv = (dir / "out.csv").string();
  EXPECT_EQ(bench::run_table2(o), 1);
  const auto rows = csv_rows(test::read_file(dir / "out.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][0], "\"slab\"");
}

}  // namespace
}  // namespace hexflow
