// hexflow points INPUT -o P.xyz: stages 1-2 (frame field, curl correction, PGP, extraction).
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "validators.h"
#include "reports.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/graph/frames_stage.h"
#include "hexflow/graph/pointset_stage.h"

namespace hexflow::apps {

namespace {
struct PointsArgs {
  std::string in, out, report, size_field;
  double size = 0, gamma = 0.35, curl_tolerance = graph::PointSetOptions{}.curl_tolerance;
  bool no_curl = false, force = false, pgp_multigrid = true, curl_cgmn = true;
};

int points(const PointsArgs& a, Streams io) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path out(a.out);
  std::string ext = out.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool vtu = ext == ".vtu";
  if (!vtu && ext != ".xyz") throw UsageError(out.string() + ": the point set is written as .xyz or .vtu");
  check_distinct_outputs({{"-o", out}, {"--report", a.report}});
  io::check_writable(out, a.force);
  if (!a.report.empty()) io::check_writable(a.report, a.force);
  graph::FrameStageOptions fo;
  fo.size = a.size;
  fo.size_field = a.size_field;
  const graph::FrameStage fs = reporting_failure(a.report, a.force, a.in, [&] { return graph::run_frame_stage(a.in, fo); });
  graph::PointSetOptions po;
  po.gamma = a.gamma;
  po.curl_correction = !a.no_curl;
  po.curl_tolerance = a.curl_tolerance;
  po.pgp.multigrid = a.pgp_multigrid;
  po.curl_solver = a.curl_cgmn ? kernels::CurlSolver::Cgmn : kernels::CurlSolver::Cgls;
  po.compare_without_curl = !a.no_curl && !a.report.empty();  // the report gives both counts
  const kernels::FrameInput frames{fs.field.rotation, fs.field.size};
  const graph::PointSetStage ps = reporting_failure(a.report, a.force, a.in, [&] {
    return graph::run_point_set_stage(fs.input.mesh, fs.input.adjacency, frames, po);
  });
  if (vtu)
    graph::write_point_set_vtu(out, ps.points, a.force);
  else
    graph::write_point_set(out, ps.points, a.force);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!a.report.empty()) {
    nlohmann::json j = point_set_json(ps);
    j["ok"] = true;
    j["input"] = {{"vertices", fs.input.mesh.points.size()}, {"tets", fs.input.mesh.tets.size()}};
    j["curl_correction"]["tolerance"] = a.curl_tolerance;
    j["singularities"]["pgp_singular_tets_without_curl_correction"] =
        a.no_curl ? nlohmann::json(ps.pgp_singular_tets) : nlohmann::json(ps.pgp_singular_tets_without_curl);
    j["timings_s"] = {{"tet_input", fs.input.seconds},         {"frame_field", fs.seconds_frame_field},
                      {"curl_correction", ps.seconds_curl},   {"pgp", ps.seconds_pgp},
                      {"pointset", ps.seconds_extraction},    {"total", total}};
    j["threads"] = oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism);
    io::AtomicFile file(a.report, a.force);
    file.write(j.dump(2) + "\n");
    file.commit();
  }
  const auto& p = ps.points;
  io.out << fmt::format("wrote {}: {} points ({} on the boundary, {} only from singular tets) from {} tets\n",
                        out.string(), p.points.size(), p.boundary_points, p.singular_only_points,
                        fs.input.mesh.tets.size());
  io.out << fmt::format("singular tets: {} FF, {} PGP; curl correction {} CG its (residual {:.3g} -> {:.3g} clamped, "
                        "{} edges clamped); PGP {} CG its (residual {:.3g})\n",
                        ps.ff_singular_tets, ps.pgp_singular_tets, ps.curl.iterations, ps.curl.residual_solved,
                        ps.curl.residual_clamped, ps.curl.clamped_edges, ps.pgp.iterations, ps.pgp.residual);
  io.out << fmt::format("time: tet input {:.2f} s, frame field {:.2f} s, curl correction {:.2f} s, PGP {:.2f} s, "
                        "point set {:.2f} s\n",
                        fs.input.seconds, fs.seconds_frame_field, ps.seconds_curl, ps.seconds_pgp,
                        ps.seconds_extraction);
  io.out << coarse_surface_size_note(fs.input);
  if (!ps.pgp.converged)
    io.err << fmt::format("warning: PGP's CG stopped at residual {:.3g} after {} iterations\n", ps.pgp.residual,
                          ps.pgp.iterations);
  return 0;
}
}  // namespace

Action add_points_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("points", "Compute the point set P (stages 1-2: frame field, curl correction, PGP, "
                                           "extraction) and write it as .xyz or .vtu");
  auto a = std::make_shared<PointsArgs>();
  cmd->add_option("INPUT", a->in, "Tet mesh or closed surface")->required();
  cmd->add_option("-o,--output", a->out, "Output .xyz (x y z on_boundary regular) or .vtu (ParaView)")->required();
  cmd->add_option("--size", a->size, "Target hex edge length (default: the input's average edge length; for a surface whose "
                                     "triangles are long against the solid, a CAD export, half its volume / area)")
      ->check(positive_number());
  cmd->add_option("--size-field", a->size_field,
                  "Per-vertex size: 'linear:x|y|z:H0:H1' or a file with one size per vertex (overrides --size)");
  cmd->add_option("--gamma", a->gamma, "Curl-correction clamp: |c_ij| <= gamma |g_ij| (default 0.35)")
      ->check(number_in(0.0, 1e6));
  cmd->add_flag("--no-curl-correction", a->no_curl, "Skip the curl correction");
  add_curl_tolerance_option(*cmd, a->curl_tolerance);
  add_curl_solver_option(*cmd, a->curl_cgmn);
  add_pgp_solver_option(*cmd, a->pgp_multigrid);
  cmd->add_option("--report", a->report, "Write counts, residuals and times as JSON");
  cmd->add_flag("--force", a->force, "Overwrite outputs that exist");
  add_threads_option(*cmd, common);
  return [a, io]() { return points(*a, io); };
}

}  // namespace hexflow::apps
