// hexflow frames INPUT -o FILE.vtu: stages 1 (tet input) and 2 (frame field), written for ParaView.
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
#include "hexflow/graph/frames_stage.h"

namespace hexflow::apps {

namespace {
struct FramesArgs {
  std::string in, out, report, size_field;
  double size = 0;
  bool force = false;
};

void write_report(const std::filesystem::path& path, const graph::FrameStage& s, double total, bool force) {
  const auto& f = s.field;
  const nlohmann::json j = {
      {"ok", true},
      {"input", {{"vertices", s.input.mesh.points.size()}, {"tets", s.input.mesh.tets.size()},
                 {"from_surface", s.input.from_surface}}},
      {"frame_field",
       {{"normal_vertices", f.num_normal_vertices}, {"locked_vertices", f.num_locked_vertices},
        {"singular_tets", f.singular_tets.size()}, {"energy_initial", f.energy_initial},
        {"energy_final", f.energy_final}, {"rounds", f.rounds}, {"cg_iterations", f.cg_iterations},
        {"cg_residual", f.cg_residual}}},
      {"timings_s", {{"tet_input", s.input.seconds}, {"frame_field", s.seconds_frame_field}, {"total", total}}},
      {"threads", oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism)},
  };
  io::AtomicFile file(path, force);
  file.write(j.dump(2) + "\n");
  file.commit();
}

int frames(const FramesArgs& a, Streams io) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path out(a.out);
  if (io::format_from_path(out) != io::MeshFormat::Vtu) throw UsageError(out.string() + ": frames are written as .vtu");
  check_distinct_outputs({{"-o", out}, {"--report", a.report}});
  io::check_writable(out, a.force);
  if (!a.report.empty()) io::check_writable(a.report, a.force);
  graph::FrameStageOptions opt;
  opt.size = a.size;
  opt.size_field = a.size_field;
  const graph::FrameStage s = reporting_failure(a.report, a.force, a.in, [&] { return graph::run_frame_stage(a.in, opt); });
  io::write_vtu(out, to_hexdom(s.input.mesh), io::WriteOptions{a.force},
                graph::frame_field_vtu(s.field, s.input.mesh.tets.size()));
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.report.empty()) write_report(a.report, s, total, a.force);
  const auto& f = s.field;
  io.out << fmt::format("wrote {}: {} vertices ({} on smooth boundary, {} on features), {} tets, {} FF-singular\n",
                        out.string(), s.input.mesh.points.size(), f.num_normal_vertices, f.num_locked_vertices,
                        s.input.mesh.tets.size(), f.singular_tets.size());
  io.out << fmt::format("energy {:.6g} -> {:.6g} in {} rounds, {} CG iterations; tet input {:.2f} s, frame field {:.2f} s\n",
                        f.energy_initial, f.energy_final, f.rounds, f.cg_iterations, s.input.seconds,
                        s.seconds_frame_field);
  io.out << coarse_surface_size_note(s.input);
  return 0;
}
}  // namespace

Action add_frames_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("frames", "Compute the boundary-aligned frame field (stage 1) and write it as .vtu "
                                           "(scaled axes per vertex, FF-singular tets as cell data)");
  auto a = std::make_shared<FramesArgs>();
  cmd->add_option("INPUT", a->in, "Tet mesh or closed surface")->required();
  cmd->add_option("-o,--output", a->out, "Output .vtu")->required();
  cmd->add_option("--size", a->size, "Target hex edge length (default: the input's average edge length; for a surface whose "
                                     "triangles are long against the solid, a CAD export, half its volume / area)")
      ->check(positive_number());
  cmd->add_option("--size-field", a->size_field,
                  "Per-vertex size: 'linear:x|y|z:H0:H1' or a file with one size per vertex (overrides --size)");
  cmd->add_option("--report", a->report, "Write counts, energies, iterations and times as JSON");
  cmd->add_flag("--force", a->force, "Overwrite outputs that exist");
  add_threads_option(*cmd, common);
  return [a, io]() { return frames(*a, io); };
}

}  // namespace hexflow::apps
