// hexflow-bench: whole-pipeline runners. `scaling` times every stage at 1..N threads (oneTBB
// global_control) and prints time, speedup and parallel efficiency; `paper` meshes the paper's
// Table I models found in ../shared/datasets at the paper's output size and prints our row
// beside the paper's; `table2` does the same for Table II's rows on inputs of their size
// (table2.h). All write CSV and an SVG plot on request.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <oneapi/tbb/info.h>

#include <cmath>
#include <iostream>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/graph/pipeline.h"
#include "paper_tables.h"
#include "pipeline_runs.h"
#include "table2.h"
#include "core_round_trip.h"
#include "hexflow/huge_pages.h"
#include "hexflow/reports.h"
#include "svg_plot.h"

namespace {
using namespace hexflow;
namespace fs = std::filesystem;

using bench::kPaperColumns;
using bench::paper_times;
using bench::run_once;
using bench::write_text;

int scaling(const fs::path& input, double size, std::vector<int> threads, int repeat, const std::string& csv,
            const std::string& svg) {
  if (threads.empty())
    for (int t = 1; t <= oneapi::tbb::info::default_concurrency(); t *= 2) threads.push_back(t);
  if (threads.back() != oneapi::tbb::info::default_concurrency() && threads.size() > 1 &&
      threads.back() < oneapi::tbb::info::default_concurrency())
    threads.push_back(oneapi::tbb::info::default_concurrency());
  auto round_trip = [] {
    const auto t = bench::core_round_trip_ns();
    return t ? fmt::format("{:.0f} ns", *t) : std::string("n/a");
  };
  const std::string trip_before = round_trip();
  // Best of `repeat` per stage and thread count: the least disturbed run of each.
  std::vector<std::array<double, 8>> best(threads.size());
  std::size_t tets = 0, cells = 0;
  for (std::size_t k = 0; k < threads.size(); ++k) {
    best[k].fill(1e300);
    for (int r = 0; r < repeat; ++r) {
      const auto res = run_once(input, size, threads[k]);
      tets = res.input.mesh.tets.size();
      cells = res.recombined.mesh.num_cells();
      const auto t = paper_times(apps::paper_row(res));
      for (std::size_t s = 0; s < 8; ++s) best[k][s] = std::min(best[k][s], t[s]);
      std::cerr << fmt::format("{} threads, run {}: {:.2f} s\n", threads[k], r + 1, t[7]);
    }
  }
  std::cout << fmt::format("{}: {} input tets, {} output cells, best of {} run(s); machine: {} hardware threads, "
                           "core-to-core round trip {} before the runs, {} after\n",
                           input.string(), tets, cells, repeat, oneapi::tbb::info::default_concurrency(), trip_before,
                           round_trip());
  std::string head = fmt::format("{:<16}", "stage");
  for (int t : threads) head += fmt::format(" {:>9}", fmt::format("t({})", t));
  for (std::size_t k = 1; k < threads.size(); ++k) head += fmt::format(" {:>8} {:>7}", fmt::format("S({})", threads[k]), fmt::format("E({})", threads[k]));
  std::cout << head << "\n";
  std::string out_csv = "stage,threads,seconds,speedup,efficiency\n";
  std::vector<bench::Series> series;
  for (std::size_t s = 0; s < 8; ++s) {
    std::string line = fmt::format("{:<16}", kPaperColumns[s]);
    bench::Series sp{kPaperColumns[s], {}, {}};
    for (std::size_t k = 0; k < threads.size(); ++k) line += fmt::format(" {:>9.3f}", best[k][s]);
    for (std::size_t k = 0; k < threads.size(); ++k) {
      const double speedup = best[0][s] / best[k][s] * threads[0];
      const double eff = speedup / threads[k];
      if (k > 0) line += fmt::format(" {:>8.2f} {:>6.0f}%", speedup, 100 * eff);
      out_csv += fmt::format("{},{},{:.6f},{:.4f},{:.4f}\n", kPaperColumns[s], threads[k], best[k][s], speedup, eff);
      sp.x.push_back(threads[k]);
      sp.y.push_back(speedup);
    }
    std::cout << line << "\n";
    series.push_back(sp);
  }
  write_text(csv, out_csv);
  write_text(svg, bench::line_chart("Speedup per stage: " + input.filename().string(), "threads",
                                    "speedup (vs " + std::to_string(threads[0]) + " thread)", series, true));
  return 0;
}

int paper(const fs::path& datasets, const fs::path& table, std::vector<std::string> only, const std::string& csv,
          const std::string& svg) {
  const auto rows = bench::read_paper_table(table);
  std::string out_csv = "model,source,vert,hnbr,hvol,q_avg,q_std,dist1_m2t,dist1_t2m,dist2_m2t,dist2_t2m,t_tet_input,"
                        "t_frame_field,t_curl_correction,t_pgp,t_pointset,t_refine,t_tet2hex,t_total\n";
  std::vector<std::string> names;
  bench::Series ours{"hexflow", {}, {}}, theirs{"paper", {}, {}};
  const char* head = "{:<11} {:<7} {:>8} {:>6} {:>6} {:>9} {:>13} {:>13} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7}\n";
  std::cout << fmt::format(fmt::runtime(head), "model", "", "#vert", "Hnbr", "Hvol", "Q", "dist1", "dist2", "tet in",
                           "FF", "CC", "PGP", "pointset", "refine", "tet2hex", "total", "speedup");
  for (const auto& row : rows) {
    if (!only.empty() && std::find(only.begin(), only.end(), row.model) == only.end()) continue;
    const fs::path model = datasets / (row.model + ".off");
    if (!fs::exists(model)) {
      std::cerr << row.model << ": " << model.string() << " is absent, skipped\n";
      continue;
    }
    // The paper's output size: a hex lattice has about one vertex per h^3 of volume.
    const double volume = check_surface(io::read_surface(model)).signed_volume;
    const double h = std::cbrt(volume / row.value("vert"));
    std::cerr << row.model << ": h = " << h << " (volume " << volume << ", paper's #vert " << row.value("vert") << ")\n";
    // Input tets about as long as the hexes: the paper's Table II has ~20 input tets per output
    // vertex (piston: 771 k tets, 37.9 k vertices), which a TetGen mesh of edge ~1.3 h gives.
    const auto res = run_once(model, h, oneapi::tbb::info::default_concurrency(), h);
    std::cerr << row.model << ": " << res.input.mesh.tets.size() << " input tets\n";
    const apps::PaperRow p = apps::paper_row(res);
    const auto t = paper_times(p);
    auto line = [&](const char* src, double vert, double hnbr, double hvol, double qa, double qs, double d1a, double d1b,
                    double d2a, double d2b, const std::array<double, 8>& tt, double ratio) {
      std::cout << fmt::format(fmt::runtime(head), row.model, src, fmt::format("{:.0f}", vert), fmt::format("{:.2f}", hnbr),
                               fmt::format("{:.2f}", hvol), fmt::format("{:.2f}|{:.2f}", qa, qs),
                               fmt::format("{:.3f}|{:.3f}", d1a, d1b), fmt::format("{:.3f}|{:.3f}", d2a, d2b),
                               fmt::format("{:.2f}", tt[0]), fmt::format("{:.2f}", tt[1]), fmt::format("{:.2f}", tt[2]),
                               fmt::format("{:.2f}", tt[3]), fmt::format("{:.2f}", tt[4]), fmt::format("{:.2f}", tt[5]),
                               fmt::format("{:.2f}", tt[6]), fmt::format("{:.2f}", tt[7]),
                               ratio > 0 ? fmt::format("{:.1f}x", ratio) : std::string());
      out_csv += fmt::format("{},{},{:.0f},{:.2f},{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}", row.model, src, vert,
                             hnbr, hvol, qa, qs, d1a, d1b, d2a, d2b);
      for (double x : tt) out_csv += fmt::format(",{:.3f}", x);
      out_csv += "\n";
    };
    std::array<double, 8> pt{};
    for (std::size_t s = 0; s < 8; ++s) pt[s] = row.value(std::string("t_") + kPaperColumns[s]);
    line("hexflow", static_cast<double>(p.vertices), p.hnbr, p.hvol, p.sj_avg, p.sj_std, p.dist1[0], p.dist1[1],
         p.dist2[0], p.dist2[1], t, pt[7] / t[7]);
    line("paper", row.value("vert"), row.value("hnbr"), row.value("hvol"), row.value("q_avg"), row.value("q_std"),
         row.value("dist1_m2t"), row.value("dist1_t2m"), row.value("dist2_m2t"), row.value("dist2_t2m"), pt, 0);
    names.push_back(row.model);
    ours.y.push_back(t[7]);
    theirs.y.push_back(pt[7]);
  }
  std::cout << "(speedup: the paper's total over ours; the paper ran on a 2.2 GHz Core i7 laptop, 8 GB)\n";
  write_text(csv, out_csv);
  write_text(svg, bench::bar_chart_log("Total time per model, hexflow vs the paper (Table I)", "seconds", names,
                                       {ours, theirs}));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The pipeline's memory regime (as `hexflow`): 4 KiB pages cost the runs 5-10%.
  hexflow::apps::reexec_with_huge_pages(argv);
  CLI::App app{"hexflow-bench: scaling by thread count, and the paper's Tables I and II side by side", "hexflow-bench"};
  app.require_subcommand(1);
  auto* sc = app.add_subcommand("scaling", "Time every stage of the pipeline at several thread counts");
  std::string input, csv, svg, datasets = HEXFLOW_SHARED_DATASETS, table = HEXFLOW_PAPER_TABLE1;
  double size = 0;
  std::vector<int> threads;
  std::vector<std::string> only;
  int repeat = 1;
  sc->add_option("INPUT", input, "Tet mesh or closed surface")->required()->check(CLI::ExistingFile);
  sc->add_option("--size", size, "Target hex edge (default: average input edge)")->check(CLI::PositiveNumber);
  sc->add_option("--threads", threads, "Thread counts (default 1, 2, 4, ... up to all cores)")->delimiter(',')
      ->check(CLI::Range(1, 4096));
  sc->add_option("--repeat", repeat, "Runs per thread count; the best time of each stage is kept")->check(CLI::Range(1, 100));
  sc->add_option("--csv", csv, "Write stage,threads,seconds,speedup,efficiency");
  sc->add_option("--svg", svg, "Write the speedup plot");
  auto* pc = app.add_subcommand("paper", "Mesh the Table I models found in the datasets folder, print ours and the paper's rows");
  pc->add_option("--datasets", datasets, "Folder of the .off models (default ../shared/datasets)");
  pc->add_option("--table", table, "The paper's Table I as CSV (default bench/paper/table1.csv)");
  pc->add_option("--model", only, "Only these models (repeatable)");
  pc->add_option("--csv", csv, "Write both rows per model");
  pc->add_option("--svg", svg, "Write the total-time plot");
  auto* t2 = app.add_subcommand("table2", "Mesh an input of each Table II row's size (the model where the datasets "
                                          "folder has it, else a catalog CAD part), print ours and the paper's rows");
  bench::Table2Options t2o;
  t2o.datasets = HEXFLOW_SHARED_DATASETS;
  t2o.table = HEXFLOW_PAPER_TABLE2;
  t2->add_option("--datasets", t2o.datasets, "Folder of the .off models (default ../shared/datasets)");
  t2->add_option("--table", t2o.table, "The paper's Table II as CSV (default bench/paper/table2.csv)");
  t2->add_option("--work", t2o.work, "Keep the generated input meshes here and reuse them (default: a temporary folder)");
  t2->add_option("--model", t2o.only, "Only these rows (repeatable)");
  t2->add_option("--max-tets", t2o.max_tets, "Skip rows with more input tets");
  t2->add_option("--csv", t2o.csv, "Write both rows per model");
  t2->add_option("--svg", t2o.svg, "Write the time-per-tet plot");
  try {
    app.parse(argc, argv);
    if (sc->parsed()) return scaling(input, size, threads, repeat, csv, svg);
    if (t2->parsed()) return bench::run_table2(t2o);
    return paper(datasets, table, only, csv, svg);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "hexflow-bench: error: " << e.what() << "\n";
    return 1;
  }
}
