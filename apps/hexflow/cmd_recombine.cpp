// hexflow recombine TETMESH -o OUT: tet-to-hex recombination of any tet mesh (paper Sec. 3.2).
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "reports.h"
#include "validators.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/graph/recombine_stage.h"

namespace hexflow::apps {

namespace {
struct RecombineArgs {
  std::string in, out, report;
  bool force = false, no_prisms = false, no_pyramids = false;
  double max_angle = 40.0;
};

void write_report(const std::filesystem::path& path, const graph::RecombineStage& s, double total, bool force) {
  const auto& st = s.result.stats;
  nlohmann::json templates = nlohmann::json::object();
  for (std::size_t i = 0; i < s.template_names.size(); ++i) templates[s.template_names[i]] = st.hex_template_use[i];
  nlohmann::json slivers = nlohmann::json::object();
  for (std::size_t k = 0; k < st.hex_slivers.size(); ++k) slivers[std::to_string(k)] = st.hex_slivers[k];
  auto by_type = [](const std::array<std::size_t, 4>& a) {
    return nlohmann::json{{"hexahedra", a[static_cast<int>(CellType::Hex)]},
                          {"prisms", a[static_cast<int>(CellType::Prism)]},
                          {"pyramids", a[static_cast<int>(CellType::Pyramid)]},
                          {"tetrahedra", a[static_cast<int>(CellType::Tet)]}};
  };
  nlohmann::json candidates = by_type(st.candidates);
  candidates.erase("tetrahedra");
  const nlohmann::json j = {
      {"ok", true},
      {"input", {{"vertices", s.input.mesh.points.size()}, {"tets", s.input.mesh.tets.size()}}},
      {"cells", by_type(st.cells)},
      {"candidates", candidates},
      {"hnbr", st.hnbr},
      {"hvol", st.hvol},
      {"scaled_jacobian",
       {{"variant", "verdict hex_scaled_jacobian: min over 8 corners and centre"},
        {"mean", st.sj_mean}, {"stddev", st.sj_stddev}, {"min", st.sj_min}}},
      {"hex_templates", templates},
      {"hexes_by_merged_slivers", slivers},
      {"merged_slivers", st.merged_slivers},
      {"timings_s",
       {{"tet_input", s.input.seconds}, {"adjacency", s.seconds_adjacency}, {"matching", s.seconds_matching},
        {"selection", s.seconds_selection}, {"assembly", s.seconds_assembly}, {"total", total}}},
      {"threads", oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism)},
  };
  io::AtomicFile file(path, force);
  file.write(j.dump(2) + "\n");
  file.commit();
}

int recombine(const RecombineArgs& a, Streams io) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path out(a.out);
  (void)io::format_from_path(out);  // throws a one-line UsageError for an unknown extension
  check_distinct_outputs({{"-o", out}, {"--report", a.report}});
  io::check_writable(out, a.force);
  if (!a.report.empty()) io::check_writable(a.report, a.force);
  graph::RecombineStageOptions opt;
  opt.params.prisms = !a.no_prisms;
  opt.params.pyramids = !a.no_pyramids;
  opt.params.max_angle_deviation_deg = a.max_angle;
  const graph::RecombineStage s =
      reporting_failure(a.report, a.force, a.in, [&] { return graph::run_recombine_stage(a.in, opt); });
  io::write_volume(out, s.result.mesh, io::WriteOptions{a.force});
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.report.empty()) write_report(a.report, s, total, a.force);
  const auto& st = s.result.stats;
  io.out << fmt::format("wrote {}: {} hexahedra, {} prisms, {} pyramids, {} tetrahedra (from {} tets)\n", out.string(),
                        st.cells[static_cast<int>(CellType::Hex)], st.cells[static_cast<int>(CellType::Prism)],
                        st.cells[static_cast<int>(CellType::Pyramid)], st.cells[static_cast<int>(CellType::Tet)],
                        s.input.mesh.tets.size());
  io.out << fmt::format("Hnbr {:.1f}%, Hvol {:.1f}%, scaled Jacobian mean {:.3f} sd {:.3f} min {:.3f}; matching {:.2f} s, "
                        "selection {:.2f} s\n",
                        100 * st.hnbr, 100 * st.hvol, st.sj_mean, st.sj_stddev, st.sj_min, s.seconds_matching,
                        s.seconds_selection);
  return 0;
}
}  // namespace

Action add_recombine_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("recombine", "Recombine the tets of a tet mesh into hexahedra, prisms and pyramids "
                                              "(template matching + greedy selection)");
  auto a = std::make_shared<RecombineArgs>();
  cmd->add_option("TETMESH", a->in, "Tet mesh (.mesh, .msh, .vtu, .node/.ele)")->required();
  cmd->add_option("-o,--output", a->out, "Output hex-dominant mesh (format by extension)")->required();
  cmd->add_option("--report", a->report, "Write cell counts, Hnbr, Hvol, scaled Jacobian, template use and times as JSON");
  cmd->add_flag("--force", a->force, "Overwrite outputs that exist");
  cmd->add_flag("--no-prisms", a->no_prisms, "Do not recombine prisms");
  cmd->add_flag("--no-pyramids", a->no_pyramids, "Do not recombine pyramids");
  cmd->add_option("--max-angle", a->max_angle,
                  "Largest deviation of a quad corner angle from 90 degrees, and largest fold of a quad (default 40)")
      ->check(number_in(1.0, 90.0));
  add_threads_option(*cmd, common);
  return [a, io]() { return recombine(*a, io); };
}

}  // namespace hexflow::apps
