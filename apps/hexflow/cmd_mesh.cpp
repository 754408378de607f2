// hexflow mesh INPUT -o OUTPUT: the whole method (the flow graph of graph/pipeline.h).
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <iostream>

#include "commands.h"
#include "validators.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/graph/pipeline.h"
#include "progress.h"
#include "reports.h"

namespace hexflow::apps {

namespace {
struct MeshArgs {
  std::string in, out, report, size_field, dump;
  double size = 0, gamma = 0.35, epsilon = 0.2, curl_tolerance = graph::PointSetOptions{}.curl_tolerance, volume_tolerance = 0.05;
  std::uint64_t max_memory = 0;
  bool no_curl = false, no_prisms = false, no_pyramids = false, quiet = false, force = false, pgp_multigrid = true,
       curl_cgmn = true;
};

nlohmann::json options_json(const MeshArgs& a) {
  return {{"input", a.in},
          {"output", a.out},
          {"size", a.size > 0 ? nlohmann::json(a.size) : nlohmann::json("default")},
          {"size_field", a.size_field},
          {"gamma", a.gamma},
          {"curl_correction", !a.no_curl},
          {"curl_tolerance", a.curl_tolerance},
          {"curl_solver", a.curl_cgmn ? "cgmn" : "cgls"},
          {"pgp_solver", a.pgp_multigrid ? "multigrid" : "jacobi"},
          {"epsilon", a.epsilon},
          {"volume_tolerance", a.volume_tolerance},
          {"prisms", !a.no_prisms},
          {"pyramids", !a.no_pyramids},
          {"dump", a.dump},
          {"max_memory", a.max_memory}};
}

// The paper's Table I columns (one header line, one row), then counts, check and memory.
void print_summary(std::ostream& out, const MeshArgs& a, const graph::PipelineResult& r) {
  const PaperRow p = paper_row(r);
  const auto& s = r.recombined.stats;
  auto cells = [&](CellType t) { return s.cells[static_cast<std::size_t>(t)]; };
  const std::string model = std::filesystem::path(a.in).stem().string();
  out << fmt::format("{:<14} {:>9} {:>6} {:>6} {:>11} {:>13} {:>13} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n",
                     "model", "#vert", "Hnbr", "Hvol", "Q avg|std", "dist1", "dist2", "tet input", "FF", "CC", "PGP",
                     "pointset", "refine", "tet2hex", "total");
  out << fmt::format("{:<14} {:>9} {:>6.2f} {:>6.2f} {:>11} {:>13} {:>13} {:>9.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} "
                     "{:>8.2f} {:>8.2f} {:>8.2f}\n",
                     model.substr(0, 14), p.vertices, p.hnbr, p.hvol, fmt::format("{:.2f}|{:.2f}", p.sj_avg, p.sj_std),
                     fmt::format("{:.3f}|{:.3f}", p.dist1[0], p.dist1[1]),
                     fmt::format("{:.3f}|{:.3f}", p.dist2[0], p.dist2[1]), p.tet_input, p.frame_field,
                     p.curl_correction, p.pgp, p.pointset, p.refine, p.tet2hex, p.total);
  out << fmt::format("wrote {}: {} hexahedra, {} prisms, {} pyramids, {} tetrahedra; scaled Jacobian min {:.3f}; "
                     "check ok; peak memory {:.1f} MiB; {} threads\n",
                     a.out, cells(CellType::Hex), cells(CellType::Prism), cells(CellType::Pyramid),
                     cells(CellType::Tet), s.sj_min, static_cast<double>(r.peak_memory_bytes) / (1 << 20),
                     oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism));
  out << coarse_surface_size_note(r.input);
  out << "(dist: Hausdorff M->dT|dT->M before (dist1) and after (dist2) the refinement, % of the bounding-box "
         "diagonal; times in seconds)\n";
}

int mesh(const MeshArgs& a, Streams io) {
  const std::filesystem::path out(a.out);
  const io::MeshFormat fmt_out = io::format_from_path(out);
  if (io::is_surface_format(fmt_out) || fmt_out == io::MeshFormat::TetGen)
    throw UsageError(out.string() + ": the hex-dominant mesh is written as .mesh, .vtu or .msh");
  {
    std::vector<std::pair<std::string, std::filesystem::path>> outputs{{"-o", out}, {"--report", a.report}};
    if (!a.dump.empty())
      for (const char* f : {"frames.vtu", "points.xyz", "border.obj", "tprime.mesh"})
        outputs.emplace_back(std::string("--dump's ") + f, std::filesystem::path(a.dump) / f);
    check_distinct_outputs(outputs);
  }
  io::check_writable(out, a.force);
  if (!a.report.empty()) io::check_writable(a.report, a.force);

  graph::PipelineOptions o;
  o.size = a.size;
  o.size_field = a.size_field;
  o.pointset.gamma = a.gamma;
  o.pointset.curl_correction = !a.no_curl;
  o.pointset.curl_tolerance = a.curl_tolerance;
  o.pointset.pgp.multigrid = a.pgp_multigrid;
  o.pointset.curl_solver = a.curl_cgmn ? kernels::CurlSolver::Cgmn : kernels::CurlSolver::Cgls;
  o.epsilon = a.epsilon;
  o.check_input_volume_tolerance = a.volume_tolerance;
  o.recombine.prisms = !a.no_prisms;
  o.recombine.pyramids = !a.no_pyramids;
  o.output = out;
  o.dump_dir = a.dump;
  o.force = a.force;
  o.max_memory_bytes = static_cast<std::size_t>(a.max_memory);
  const bool terminal = io.out.rdbuf() == std::cout.rdbuf() && ::isatty(STDOUT_FILENO);
  Progress progress(io.out, terminal, a.quiet, graph::kNumStages);
  o.on_stage = [&](graph::Stage s, double sec) {
    if (sec < 0)
      progress.begin(static_cast<int>(s), graph::stage_name(s));
    else
      progress.end(static_cast<int>(s), graph::stage_name(s), sec);
  };
  const graph::PipelineResult r = reporting_failure(a.report, a.force, a.in, [&] { return graph::run_pipeline(a.in, o); });
  if (!a.report.empty()) {
    io::AtomicFile file(a.report, a.force);
    file.write(pipeline_json(r, options_json(a)).dump(2) + "\n");
    file.commit();
  }
  if (!a.quiet) print_summary(io.out, a, r);
  return 0;
}
}  // namespace

Action add_mesh_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("mesh", "Hex-dominant mesh of a solid: frame field, PGP point set, boundary "
                                         "remeshing, T', recombination (the whole method)");
  auto a = std::make_shared<MeshArgs>();
  cmd->add_option("INPUT", a->in, "Tet mesh (.mesh .node .msh .vtu) or closed surface (.off .obj .stl)")->required();
  cmd->add_option("-o,--output", a->out, "Output hex-dominant mesh (.mesh .vtu .msh)")->required();
  cmd->add_option("--size", a->size, "Target hex edge length (default: the input's average edge length; for a surface "
                                     "whose triangles are long against the solid, a CAD export, half its volume / area; "
                                     "a surface input is tetrahedralized at most at this size)")
      ->check(positive_number());
  cmd->add_option("--size-field", a->size_field,
                  "Per-vertex size: 'linear:x|y|z:H0:H1' or a file with one size per vertex (overrides --size)");
  cmd->add_option("--gamma", a->gamma, "Curl-correction clamp |c_ij| <= gamma |g_ij| (default 0.35)")
      ->check(number_in(0.0, 1e6));
  cmd->add_flag("--no-curl-correction", a->no_curl, "Skip the curl correction");
  add_curl_tolerance_option(*cmd, a->curl_tolerance);
  add_curl_solver_option(*cmd, a->curl_cgmn);
  add_pgp_solver_option(*cmd, a->pgp_multigrid);
  cmd->add_option("--epsilon", a->epsilon, "Boundary Hausdorff target, x the target size (default 0.2)")
      ->check(number_in(1e-3, 10.0));
  cmd->add_option("--volume-tolerance", a->volume_tolerance,
                  "The check fails the run (nothing written) if the output's volume differs from the input's by "
                  "more than this fraction (default 0.05; parts thinner than epsilon lose volume within it)")
      ->check(number_in(0.0, 1e6));
  cmd->add_flag("--no-prisms", a->no_prisms, "Do not recombine prisms");
  cmd->add_flag("--no-pyramids", a->no_pyramids, "Do not recombine pyramids");
  cmd->add_option("--report", a->report, "Write every stage's counts, distances and times as JSON");
  cmd->add_option("--dump", a->dump, "Folder for the intermediates: frames.vtu, points.xyz, border.obj, tprime.mesh");
  cmd->add_option("--max-memory", a->max_memory,
                  "Stop early (exit 1, nothing written) if the run would need more memory than this: bytes, or "
                  "with a suffix K, M, G, T (powers of 1024), e.g. 16G")
      ->transform(CLI::AsSizeValue(false))
      // After the transform: a count of bytes; 0 or a negative one would mean no limit at all.
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            std::uint64_t v = 0;
            const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
            return ec == std::errc{} && end == s.data() + s.size() && v > 0 ? std::string()
                                                                             : "must be a positive size, not '" + s + "'";
          },
          "SIZE"));
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing but errors");
  cmd->add_flag("--force", a->force, "Overwrite outputs that exist");
  add_threads_option(*cmd, common);
  return [a, io]() { return mesh(*a, io); };
}

}  // namespace hexflow::apps
