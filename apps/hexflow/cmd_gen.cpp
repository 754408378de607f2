// hexflow gen MODEL -o OUT: writes a catalog model as a closed surface or a TetGen tet mesh.
#include <fmt/format.h>

#include "commands.h"
#include "validators.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/datasets/model_tets.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::apps {

namespace {
struct GenArgs {
  std::string model, out;
  double size = 0;
  std::size_t tets = 0;
  double quality = 1.414;
  bool force = false, list = false;
};

int gen(const GenArgs& a, Streams io) {
  if (a.list) {
    for (const auto& m : datasets::all_models())
      io.out << fmt::format("{:<13} {} (default size {})\n", m.name, m.description, m.default_size);
    return 0;
  }
  if (a.model.empty() || a.out.empty()) throw UsageError("gen needs MODEL and -o OUT (or --list)");
  if (a.size > 0 && a.tets > 0) throw UsageError("gen takes --size or --tets, not both");
  const std::filesystem::path out(a.out);
  const io::MeshFormat fmt_out = io::format_from_path(out);
  if (io::is_surface_format(fmt_out) && a.tets > 0)
    throw UsageError(out.string() + ": --tets needs a volume output (.mesh .node .msh .vtu)");
  io::check_writable(out, a.force);  // before the heavy work

  if (io::is_surface_format(fmt_out)) {
    // make_model checks the CSG parts' surfaces itself; check every model here again.
    const datasets::ModelSurface model = datasets::make_model(a.model, a.size);
    const SurfaceCheck check = check_surface(model.surface);
    if (!check.is_closed_solid_boundary() || !(check.signed_volume > 0))
      throw InternalError("generated surface of '" + a.model + "' is not a solid boundary: " + check.first_problem(),
                          std::source_location::current());
    io::write_surface(out, model.surface, io::WriteOptions{a.force});
    io.out << fmt::format("wrote {}: model {}, {} vertices, {} triangles, volume {:.10g}\n", out.string(), a.model,
                          model.surface.points.size(), model.surface.tris.size(), check.signed_volume);
    return 0;
  }

  datasets::ModelTetsParams p;
  p.size = a.size;
  p.target_tets = a.tets;
  p.radius_edge_ratio = a.quality;
  const datasets::ModelTets r = datasets::make_model_tets(a.model, p);
  io::write_volume(out, to_hexdom(r.mesh), io::WriteOptions{a.force});
  io.out << fmt::format("wrote {}: model {}, {} vertices, {} tetrahedra, size {:.6g} ({} TetGen run{}), "
                        "surface {} triangles, volume {:.10g}\n",
                        out.string(), a.model, r.mesh.points.size(), r.mesh.tets.size(), r.size, r.runs.size(),
                        r.runs.size() == 1 ? "" : "s", r.model.surface.tris.size(), total_volume(r.mesh));
  return 0;
}
}  // namespace

Action add_gen_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("gen", "Generate a catalog model (see --list) as a closed surface or a tet mesh");
  auto a = std::make_shared<GenArgs>();
  cmd->add_option("MODEL", a->model, "Catalog model name");
  cmd->add_option("-o,--output", a->out, "Output: surface (.obj .off .stl) or tet mesh (.mesh .node .msh .vtu)");
  cmd->add_option("--size", a->size, "Target edge length (default: the model's)")->check(positive_number());
  cmd->add_option("--tets", a->tets, "Target tet count (volume outputs; the result is within 20%)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{400'000'000}));
  cmd->add_option("--quality", a->quality, "TetGen radius-edge ratio bound (0: no quality refinement)")
      ->capture_default_str()
      ->check(number_in(0.0, 100.0));
  cmd->add_flag("--list", a->list, "List the catalog");
  cmd->add_flag("--force", a->force, "Overwrite the output if it exists");
  add_threads_option(*cmd, common);
  return [a, io]() { return gen(*a, io); };
}

}  // namespace hexflow::apps
