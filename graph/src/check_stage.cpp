#include "hexflow/graph/check_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/hexdom_boundary.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/graph/default_size.h"

namespace hexflow::graph {

Reference read_reference(const std::filesystem::path& path) {
  Reference ref;
  if (io::is_surface_format(io::format_from_path(path))) {
    ref.boundary = io::read_surface(path);
    const SurfaceCheck c = check_surface(ref.boundary);
    if (!c.is_closed_solid_boundary())
      throw InputError(path.string(), {}, "the reference surface is not closed, manifold and oriented: it encloses "
                                           "no volume to compare with");
    ref.volume = c.signed_volume;
    ref.average_edge = hexflow::average_edge_length(ref.boundary);
    const double coarse = coarse_surface_default_size(ref.boundary).size;
    ref.default_size = coarse > 0 ? coarse : ref.average_edge;
    return ref;
  }
  const io::VolumeFile f = io::read_volume(path);
  if (f.mesh.num_cells() == 0) throw InputError(path.string(), {}, "the reference mesh has no cells");
  ref.volume = census_cell_volumes(f.mesh).total_volume;
  ref.boundary = hexdom_boundary_surface(f.mesh);
  ref.average_edge = hexflow::average_edge_length(f.mesh);
  ref.default_size = ref.average_edge;
  return ref;
}

CheckRun check_mesh_file(const std::filesystem::path& mesh, const CheckOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::VolumeFile f = io::read_volume(mesh);
  if (f.mesh.num_cells() == 0) throw InputError(mesh.string(), {}, "no cells to check");
  CheckRun run;
  kernels::MeshCheckParams p;
  p.volume_tolerance = options.volume_tolerance;
  p.self_intersection = true;
  TetMesh tets;
  if (!options.tets.empty()) {
    const io::VolumeFile t = io::read_volume(options.tets);
    if (t.mesh.tets.empty() || t.mesh.num_cells() != t.mesh.tets.size())
      throw InputError(options.tets.string(), {}, "the partition reference must be a tet mesh (with tets only)");
    tets = to_tet_mesh(t.mesh);
    p.reference_tets = &tets;
  }
  if (!options.reference.empty()) {
    const Reference ref = read_reference(options.reference);
    p.reference_volume = run.reference_volume = ref.volume;
    const double h = options.size > 0 ? options.size : ref.default_size;
    run.max_distance = options.epsilon * h;
    if (!(run.max_distance > 0) || !std::isfinite(run.max_distance))
      throw InputError(options.reference.string(), {}, "no positive distance bound from epsilon x size");
    // With T' the cells are measured as the unions of their tets (the partition check proves
    // they are): T's border triangles, the surface the refinement bounded. Without it the
    // quads are fanned from their centroids, and their warp adds to the distance.
    run.boundary_of_tets = !options.tets.empty();
    const TriSurface boundary = run.boundary_of_tets ? hexdom_boundary_surface(to_hexdom(tets)) : hexdom_boundary_surface(f.mesh);
    run.distances = kernels::surface_distances(boundary, ref.boundary, run.max_distance);
    run.distance_enforced = options.enforce_distance || run.boundary_of_tets;
    // Not enforced (the fans of warped quads add to the distance), a boundary more than two
    // cells away still fails: that is another part, or this one moved or scaled. The cells'
    // own size counts too: a mesh made coarser than the reference's default is not wrong.
    run.gross_distance = 2 * std::max(h, average_edge_length(f.mesh));
    p.boundary = kernels::MeshCheckParams::BoundaryDistance{
        run.distances->to_reference, run.distances->from_reference,
        run.distance_enforced ? run.max_distance : std::max(run.max_distance, run.gross_distance), !run.distance_enforced};
  }
  run.result = kernels::check_hexdom(f.mesh, p);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace hexflow::graph
