#include "hexflow/graph/check_stage.h"

#include <chrono>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::graph {

double reference_volume(const std::filesystem::path& path) {
  if (io::is_surface_format(io::format_from_path(path))) {
    const TriSurface s = io::read_surface(path);
    const SurfaceCheck c = check_surface(s);
    if (!c.is_closed_solid_boundary())
      throw InputError(path.string(), {}, "the reference surface is not closed, manifold and oriented: it encloses "
                                           "no volume to compare with");
    return c.signed_volume;
  }
  const io::VolumeFile f = io::read_volume(path);
  if (f.mesh.num_cells() == 0) throw InputError(path.string(), {}, "the reference mesh has no cells");
  return census_cell_volumes(f.mesh).total_volume;
}

CheckRun check_mesh_file(const std::filesystem::path& mesh, const CheckOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::VolumeFile f = io::read_volume(mesh);
  if (f.mesh.num_cells() == 0) throw InputError(mesh.string(), {}, "no cells to check");
  CheckRun run;
  kernels::MeshCheckParams p;
  p.volume_tolerance = options.volume_tolerance;
  if (!options.reference.empty()) p.reference_volume = run.reference_volume = reference_volume(options.reference);
  TetMesh tets;
  if (!options.tets.empty()) {
    const io::VolumeFile t = io::read_volume(options.tets);
    if (t.mesh.tets.empty() || t.mesh.num_cells() != t.mesh.tets.size())
      throw InputError(options.tets.string(), {}, "the partition reference must be a tet mesh (with tets only)");
    tets = to_tet_mesh(t.mesh);
    p.reference_tets = &tets;
  }
  run.result = kernels::check_hexdom(f.mesh, p);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace hexflow::graph
