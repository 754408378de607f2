// hexflow tetrahedralize SURFACE -o OUT: the paper's "tet input" stage on its own.
#include <fmt/format.h>

#include "commands.h"
#include "reports.h"
#include "validators.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/graph/tet_input.h"

namespace hexflow::apps {

namespace {
struct TetrahedralizeArgs {
  std::string in, out;
  double size = 0;
  double quality = 1.414;
  bool force = false;
};

int tetrahedralize(const TetrahedralizeArgs& a, Streams io) {
  const std::filesystem::path in(a.in), out(a.out);
  if (!io::is_surface_format(io::format_from_path(in)))
    throw UsageError(in.string() + ": expected a closed surface (.obj .off .stl)");
  if (io::is_surface_format(io::format_from_path(out)))
    throw UsageError(out.string() + ": the output must be a volume mesh (.mesh .msh .vtu .node)");
  io::check_writable(out, a.force);  // before the heavy work
  graph::TetInputOptions opt;
  opt.surface_target_edge = a.size;
  opt.surface_quality = a.quality;
  const graph::TetInput t = graph::load_tet_input(in, opt);
  io::write_volume(out, to_hexdom(t.mesh), io::WriteOptions{a.force});
  io.out << fmt::format("wrote {}: {} vertices, {} tetrahedra from {} triangles (target edge {:.6g}, {} Steiner points, "
                        "{:.3f} s)\n",
                        out.string(), t.mesh.points.size(), t.mesh.tets.size(), t.surface_triangles, t.target_edge,
                        t.steiner_points, t.seconds);
  io.out << coarse_surface_size_note(t);
  if (t.split_surface)
    io.out << fmt::format("note: the surface was split down to the target edge (longest edges halved, flips within "
                          "its planes) and kept as it is (TetGen's own splits of long edges can leave an invalid boundary)\n");
  if (t.steiner_cap && t.steiner_points >= t.steiner_cap)
    io.out << fmt::format("note: TetGen's quality refinement stopped at its cap of {} Steiner points (small angles "
                          "in the surface); some tets may exceed the radius-edge bound {}\n",
                          t.steiner_cap, a.quality);
  if (!t.tetgen_retry_reason.empty())
    io.out << fmt::format("note: TetGen was run again (its first mesh's boundary: {}); kept its run with switches {}{}\n",
                          t.tetgen_retry_reason, t.tetgen_switches,
                          t.quality_dropped ? ", without the quality refinement" : "");
  return 0;
}
}  // namespace

Action add_tetrahedralize_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("tetrahedralize", "Tetrahedralize the solid bounded by a closed, manifold, "
                                                   "outward-oriented surface with TetGen ");
  auto a = std::make_shared<TetrahedralizeArgs>();
  cmd->add_option("SURFACE", a->in, "Closed surface (.obj .off .stl)")->required();
  cmd->add_option("-o,--output", a->out, "Output tet mesh (.mesh .msh .vtu .node)")->required();
  cmd->add_option("--size", a->size, "Target tet edge length (default: the surface's average edge length; where its triangles "
                                     "are long against the solid, a CAD export, half its volume / area)")
      ->check(positive_number());
  cmd->add_option("--quality", a->quality, "TetGen radius-edge ratio bound (0: no quality refinement)")
      ->capture_default_str()
      ->check(number_in(0.0, 100.0));
  cmd->add_flag("--force", a->force, "Overwrite the output if it exists");
  add_threads_option(*cmd, common);
  return [a, io]() { return tetrahedralize(*a, io); };
}

}  // namespace hexflow::apps
