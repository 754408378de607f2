#include "table2.h"

#include <fmt/format.h>
#include <oneapi/tbb/info.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>

#include "hexflow/datasets/csg_parts.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "pipeline_runs.h"
#include "svg_plot.h"

namespace hexflow::bench {

namespace fs = std::filesystem;

namespace {

// Table II models the datasets folder holds under another name (its README: "pig.off | cochon
// (French for pig)").
const std::map<std::string, std::string>& dataset_aliases() {
  static const std::map<std::string, std::string> aliases = {{"cochon", "pig"}};
  return aliases;
}

std::string slug_of(const std::string& name) {
  std::string s;
  for (const char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return s;
}

// A temporary folder for the generated inputs, removed with everything in it at the end.
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "hexflow-table2-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw OutputError(pattern + ": cannot create a temporary folder");
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The tet-count search may miss by more than make_model_tets accepts on parts whose count jumps
// with the size (the gear just above its largest voxel): the row reports the count it got.
constexpr double kAcceptedMiss = 0.5;
// The stand-in used when a part's generator cannot reach a row's count at all: the one whose
// count follows the size from 20 k to 10 M+ tets.
constexpr const char* kFallbackPart = "engine_block";

struct RowInput {
  TetMesh mesh;
  std::string model;  ///< the catalog part or datasets file used (the fallback part if it took over)
  fs::path file;      ///< where the mesh is written
};

// The row's input mesh, generated (and written to `file`) or read back from an earlier run.
RowInput input_mesh(const Table2Input& in, const fs::path& file, bool reuse) {
  const std::string label = in.from_datasets ? fs::path(in.model).filename().string() : in.model;
  const fs::path fallback_file = fs::path(file).replace_extension(std::string(".") + kFallbackPart + ".mesh");
  if (reuse && fs::exists(file)) {
    std::cerr << in.row << ": reusing " << file.string() << "\n";
    return {to_tet_mesh(io::read_volume(file).mesh), label, file};
  }
  if (reuse && fs::exists(fallback_file)) {
    std::cerr << in.row << ": reusing " << fallback_file.string() << "\n";
    return {to_tet_mesh(io::read_volume(fallback_file).mesh), kFallbackPart, fallback_file};
  }
  const auto t0 = std::chrono::steady_clock::now();
  datasets::ModelTetsParams p;
  p.target_tets = in.input_tets;
  p.accept_tolerance = kAcceptedMiss;
  RowInput out;
  if (in.from_datasets) {
    out = {datasets::make_surface_tets(io::read_surface(in.model), p).mesh, label, file};
  } else {
    try {
      out = {datasets::make_model_tets(in.model, p).mesh, label, file};
    } catch (const GeometryError& e) {
      std::cerr << in.row << ": " << e.what() << "; the " << kFallbackPart << " stands in\n";
      out = {datasets::make_model_tets(kFallbackPart, p).mesh, kFallbackPart, fallback_file};
    }
  }
  io::write_volume(out.file, to_hexdom(out.mesh), {.overwrite = true});
  std::cerr << fmt::format("{}: {} tets of {}, {:.1f} s\n", in.row, out.mesh.tets.size(), out.model, seconds_since(t0));
  return out;
}

}  // namespace

std::vector<Table2Input> plan_table2(const std::vector<PaperRow>& rows, const fs::path& datasets) {
  std::vector<Table2Input> plan;
  const auto& parts = datasets::csg_parts();
  std::size_t next_part = 0;
  for (const PaperRow& r : rows) {
    Table2Input in;
    in.row = r.model;
    const double tets = r.value("input_tets"), vert = r.value("vert");
    if (!(tets >= 1) || !(vert >= 1))
      throw InputError(r.model, {}, "the Table II row has no input_tets or vert (the table's columns changed?)");
    in.input_tets = static_cast<std::size_t>(tets);
    in.vert = vert;
    in.slug = slug_of(r.model);
    in.paper = r;
    const auto alias = dataset_aliases().find(r.model);
    const fs::path file = datasets / ((alias != dataset_aliases().end() ? alias->second : r.model) + ".off");
    if (fs::exists(file)) {
      in.from_datasets = true;
      in.model = file.string();
    } else {
      in.model = parts[next_part++ % parts.size()].name;
    }
    plan.push_back(std::move(in));
  }
  return plan;
}

int run_table2(const Table2Options& o) {
  const std::vector<Table2Input> plan = plan_table2(read_paper_table(o.table), o.datasets);
  for (const std::string& name : o.only)  // a misspelt row would otherwise run nothing, silently
    if (std::none_of(plan.begin(), plan.end(), [&](const Table2Input& in) { return in.row == name; }))
      throw UsageError("--model '" + name + "': no row of " + o.table.string() + " has that name");
  std::optional<TempFolder> temp;
  if (o.work.empty()) temp.emplace();
  const fs::path work = o.work.empty() ? temp->path() : o.work;
  fs::create_directories(work);
  const int threads = oneapi::tbb::info::default_concurrency();

  const char* head = "{:<27} {:<8} {:<13} {:>8} {:>6} {:>6} {:>6} {:>9} {:>8} {:>8} {:>7}\n";
  std::cout << fmt::format(fmt::runtime(head), "model", "", "input", "tets", "#vert", "Hnbr", "Hvol", "Q", "total s",
                           "s per M", "speedup");
  std::string csv = "model,source,input,tets,vert,hnbr,hvol,q_avg,q_std,t_total,s_per_m_tets\n";
  std::vector<std::string> names;
  Series ours{"hexflow", {}, {}}, theirs{"paper", {}, {}};
  double our_sum = 0, paper_sum = 0, our_tets = 0, paper_tets = 0;
  int failed = 0;
  for (const Table2Input& in : plan) {
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), in.row) == o.only.end()) continue;
    if (o.max_tets > 0 && in.input_tets > o.max_tets) {
      std::cerr << in.row << ": " << in.input_tets << " input tets, above --max-tets: skipped\n";
      continue;
    }
    std::string label = in.from_datasets ? fs::path(in.model).filename().string() : in.model;
    auto line = [&](const char* src, const std::string& input, double tets, double vert, double hnbr, double hvol,
                    double qa, double qs, double total, double speedup) {
      std::cout << fmt::format(fmt::runtime(head), in.row, src, input, fmt::format("{:.0f}", tets),
                               fmt::format("{:.0f}", vert), fmt::format("{:.2f}", hnbr), fmt::format("{:.2f}", hvol),
                               fmt::format("{:.2f}|{:.2f}", qa, qs), fmt::format("{:.2f}", total),
                               fmt::format("{:.2f}", total / tets * 1e6),
                               speedup > 0 ? fmt::format("{:.1f}x", speedup) : std::string())
                << std::flush;  // rows minutes apart: each readable (and kept) as soon as it is done
      csv += fmt::format("\"{}\",{},{},{:.0f},{:.0f},{:.2f},{:.2f},{:.3f},{:.3f},{:.3f},{:.3f}\n", in.row, src, input,
                         tets, vert, hnbr, hvol, qa, qs, total, total / tets * 1e6);
    };
    try {
      const fs::path file = work / fmt::format("{}-{}.mesh", in.slug, in.input_tets);
      const RowInput input = input_mesh(in, file, !o.work.empty());
      label = input.model;
      const double h = std::cbrt(total_volume(input.mesh) / in.vert);
      const graph::PipelineResult res = run_once(input.file, h, threads);
      const apps::PaperRow p = apps::paper_row(res);
      const double tets = static_cast<double>(res.input.mesh.tets.size());
      const PaperRow& r = in.paper;
      const double paper_total = r.value("t_total"), ptets = static_cast<double>(in.input_tets);
      line("hexflow", label, tets, static_cast<double>(p.vertices), p.hnbr, p.hvol, p.sj_avg, p.sj_std, p.total,
           (paper_total / ptets) / (p.total / tets));
      line("paper", "(the part)", ptets, in.vert, r.value("hnbr"), r.value("hvol"), r.value("q_avg"), r.value("q_std"),
           paper_total, 0);
      our_sum += p.total, our_tets += tets, paper_sum += paper_total, paper_tets += ptets;
      names.push_back(in.row);
      ours.y.push_back(p.total / tets * 1e6);
      theirs.y.push_back(paper_total / ptets * 1e6);
    } catch (const std::exception& e) {
      ++failed;
      std::cout << fmt::format("{:<27} {:<8} {:<13} failed: {}\n", in.row, "hexflow", label, e.what()) << std::flush;
    }
  }
  if (!names.empty())
    std::cout << fmt::format(
        "{} rows meshed ({} failed): {:.1f} s per million input tets (paper: {:.1f}), {:.1f}x; {} threads. "
        "(speedup: the paper's time per input tet over ours; the paper ran on a 2.2 GHz Core i7 laptop)\n",
        names.size(), failed, our_sum / our_tets * 1e6, paper_sum / paper_tets * 1e6,
        (paper_sum / paper_tets) / (our_sum / our_tets), threads);
  write_text(o.csv, csv);
  write_text(o.svg, bar_chart_log("Seconds per million input tets, hexflow vs the paper (Table II)", "s per M tets",
                                  names, {ours, theirs}));
  return failed ? 1 : 0;
}

}  // namespace hexflow::bench
