// hexflow gen MODEL -o OUT: writes a catalog model as a surface or (tetrahedralized) volume.
#include <fmt/format.h>

#include "commands.h"
#include "hexflow/datasets/catalog.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/graph/tet_input.h"

namespace hexflow::apps {

namespace {
struct GenArgs {
  std::string model, out;
  double size = 0;
  bool force = false, list = false;
};

int gen(const GenArgs& a, Streams io) {
  if (a.list) {
    for (const auto& m : datasets::catalog())
      io.out << fmt::format("{:<12} {} (default size {})\n", m.name, m.description, m.default_size);
    return 0;
  }
  if (a.model.empty() || a.out.empty()) throw UsageError("gen needs MODEL and -o OUT (or --list)");
  const std::filesystem::path out(a.out);
  const io::MeshFormat fmt_out = io::format_from_path(out);
  io::check_writable(out, a.force);
  const datasets::ModelSurface model = datasets::make_model(a.model, a.size);
  const SurfaceCheck check = check_surface(model.surface);
  if (!check.is_closed_solid_boundary() || !(check.signed_volume > 0))
    throw InternalError("generated surface of '" + a.model + "' is not a solid boundary: " + check.first_problem(),
                        std::source_location::current());
  if (io::is_surface_format(fmt_out)) {
    io::write_surface(out, model.surface, io::WriteOptions{a.force});
    io.out << fmt::format("wrote {}: model {}, {} vertices, {} triangles, volume {:.10g}\n", out.string(), a.model,
                          model.surface.points.size(), model.surface.tris.size(), check.signed_volume);
    return 0;
  }
  throw UsageError("gen writes surfaces (.obj .off .stl) for now; tetrahedralize them with 'hexflow tetrahedralize'");
}
}  // namespace

Action add_gen_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("gen", "Generate a catalog model (see --list) as a closed surface");
  auto a = std::make_shared<GenArgs>();
  cmd->add_option("MODEL", a->model, "Catalog model name");
  cmd->add_option("-o,--output", a->out, "Output surface (.obj .off .stl)");
  cmd->add_option("--size", a->size, "Target surface edge length (default: the model's)")->check(CLI::PositiveNumber);
  cmd->add_flag("--list", a->list, "List the catalog");
  cmd->add_flag("--force", a->force, "Overwrite the output if it exists");
  add_threads_option(*cmd, common);
  return [a, io]() { return gen(*a, io); };
}

}  // namespace hexflow::apps
