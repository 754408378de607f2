// hexflow check MESH [--ref INPUT] [--tets TPRIME]: validates a hex-dominant mesh; exit 1 on any violation.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "commands.h"
#include "validators.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/graph/check_stage.h"
#include "reports.h"

namespace hexflow::apps {

namespace {
struct CheckArgs {
  std::string mesh, ref, tets, report;
  double volume_tolerance = 0.05;
  double epsilon = 0.2, size = 0;
  bool enforce_distance = false;
  bool force = false;
};

int check(const CheckArgs& a, Streams io) {
  // The report must not replace a file being checked.
  for (const auto& [what, input] : {std::pair<const char*, const std::string&>{"the mesh", a.mesh}, {"--ref", a.ref}, {"--tets", a.tets}})
    check_distinct_outputs({{what, input}, {"--report", a.report}});
  if (!a.report.empty()) io::check_writable(a.report, a.force);
  graph::CheckOptions o;
  o.reference = a.ref;
  o.tets = a.tets;
  o.epsilon = a.epsilon;
  o.size = a.size;
  o.enforce_distance = a.enforce_distance;
  o.volume_tolerance = a.volume_tolerance;
  const graph::CheckRun run = graph::check_mesh_file(a.mesh, o);
  const auto& r = run.result;
  if (!a.report.empty()) {
    io::AtomicFile file(a.report, a.force);
    file.write(check_json(run).dump(2) + "\n");
    file.commit();
  }
  auto cells = [&](CellType t) { return r.cells[static_cast<std::size_t>(t)]; };
  io.out << fmt::format("cells: {} hexahedra, {} prisms, {} pyramids, {} tetrahedra; {} vertices ({} unused)\n",
                        cells(CellType::Hex), cells(CellType::Prism), cells(CellType::Pyramid), cells(CellType::Tet),
                        r.vertices, r.unreferenced_vertices);
  io.out << fmt::format("faces: {} interior pairs, {} quads against two triangles; boundary {} triangles, {} quads\n",
                        r.interior_faces, r.quad_triangle_pairs, r.boundary_triangles, r.boundary_quads);
  if (run.reference_volume)
    io.out << fmt::format("volume: {:.10g} (reference {:.10g}, relative difference {:.3g}, tolerance {:.3g})\n",
                          r.volume, *run.reference_volume,
                          std::abs(r.volume - *run.reference_volume) / std::abs(*run.reference_volume),
                          a.volume_tolerance);
  else
    io.out << fmt::format("volume: {:.10g}\n", r.volume);
  if (run.distances)
    io.out << fmt::format("boundary ({}): {:.6g} from the reference's, the reference's {:.6g} from it (Hausdorff, {} + "
                          "{} samples {:.3g} apart); bound {:.6g}{}\n",
                          run.boundary_of_tets ? "as the tets' border" : "quads fanned from their centroids",
                          run.distances->to_reference, run.distances->from_reference, run.distances->samples,
                          run.distances->reference_samples, run.distances->spacing, run.max_distance,
                          run.distance_enforced
                              ? std::string()
                              : fmt::format(" (not enforced: give --tets or --epsilon; above {:.6g}, twice the cell size, it fails)",
                                            run.gross_distance));
  if (r.partition) {
    const auto& q = *r.partition;
    io.out << fmt::format("partition: {} reference tets ({} flat on a shared quad); volume as tets {:.10g} against "
                          "{:.10g} (relative difference {:.3g})\n",
                          q.tets, q.shared_slivers, q.partition_volume, q.tet_volume,
                          std::abs(q.partition_volume - q.tet_volume) / std::max(std::abs(q.tet_volume), 1e-300));
  }
  if (r.ok()) {
    io.out << fmt::format("{}: ok\n", a.mesh);
    return 0;
  }
  // One line per kind of violation, then the verdict on stderr.
  for (std::size_t k = 0; k < kernels::kNumViolations; ++k)
    if (r.violations[k].count)
      io.out << fmt::format("  {} x{}: first {}\n", kernels::violation_name(static_cast<kernels::Violation>(k)),
                            r.violations[k].count, r.violations[k].first);
  io.err << fmt::format("error: {}: check failed: {}\n", a.mesh, r.summary());
  return 1;
}
}  // namespace

Action add_check_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("check", "Validate a hex-dominant mesh: positive cells (every corner), conformity "
                                          "(a quad against two triangles tolerated), no forbidden configuration, "
                                          "closed boundary, volume against --ref, partition of --tets; exit 1 on "
                                          "any violation");
  auto a = std::make_shared<CheckArgs>();
  cmd->add_option("MESH", a->mesh, "Hex-dominant mesh (.mesh .msh .vtu)")->required();
  cmd->add_option("--ref", a->ref, "Input it was made from (tet mesh or closed surface): compare the volumes");
  cmd->add_option("--tets", a->tets,
                  "Tet mesh the cells were recombined from (hexflow mesh --dump DIR writes DIR/tprime.mesh): check that "
                  "every tet lies in exactly one cell and that each cell's tets tile it (volume to 1e-9)");
  cmd->add_option("--volume-tolerance", a->volume_tolerance,
                  "Relative volume difference allowed against --ref (default 0.05: the output's boundary "
                  "approximates the input's within epsilon x the size, which moves the volume at coarse sizes)")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--epsilon", a->epsilon,
                  "With --ref: the boundary and the reference's must lie within epsilon x size of each other "
                  "(default 0.2, as hexflow mesh; enforced when given, or with --tets, where the boundary "
                  "measured is T's border)")
      ->check(number_in(1e-6, 10.0))
      ->each([a](const std::string&) { a->enforce_distance = true; });
  cmd->add_option("--size", a->size,
                  "With --ref: the size epsilon multiplies (default: hexflow mesh's default size for the "
                  "reference: its average edge length, a CAD export's half volume / area)")
      ->check(positive_number());
  cmd->add_option("--report", a->report, "Write the counts and violations as JSON");
  cmd->add_flag("--force", a->force, "Overwrite the report if it exists");
  add_threads_option(*cmd, common);
  return [a, io]() { return check(*a, io); };
}

}  // namespace hexflow::apps
