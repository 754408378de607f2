#include "hexflow/graph/tet_input.h"

#include <chrono>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"

namespace hexflow::graph {

std::size_t validate_tet_mesh(TetMesh& mesh, const std::string& file, TetAdjacency* adjacency) {
  if (mesh.tets.empty()) throw InputError(file, {}, "the mesh has no tetrahedra");
  if (const std::size_t v = first_out_of_range(mesh.points); v < mesh.points.size())
    throw InputError(file, FileLocation::item("vertex", v),
                     "coordinate beyond +-1e100 (rescale the model: exact predicates need headroom)");
  TetOrientation o = classify_tets(mesh);
  if (o.degenerate)
    throw InputError(file, FileLocation::item("tetrahedron", o.first_degenerate),
                     "degenerate (flat or repeated-vertex) tetrahedron; " + std::to_string(o.degenerate) +
                         " in all");
  // The majority orientation is the file's convention: a mesh written with the opposite
  // convention is reoriented; tets disagreeing with the majority are inverted.
  std::size_t flipped = 0;
  if (o.inverted > o.positive) {
    for (Tet& t : mesh.tets) std::swap(t[2], t[3]);
    flipped = mesh.tets.size();
    o = classify_tets(mesh);
  }
  if (o.inverted)
    throw InputError(file, FileLocation::item("tetrahedron", o.first_inverted),
                     "inverted tetrahedron (orientation opposite to the rest of the mesh); " +
                         std::to_string(o.inverted) + " in all");
  TetAdjacency adj = build_tet_adjacency(mesh);
  if (adj.num_nonmanifold_facets) {
    FacetId f = 0;
    while (adj.opposite[f] != kNonManifold) ++f;
    throw InputError(file, FileLocation::item("tetrahedron", tet_of(f)),
                     "overlapping tets: " + std::to_string(adj.num_nonmanifold_facets) +
                         " facets shared by three or more tetrahedra, or by two on the same side");
  }
  // Every later stage walks dT as a 2-manifold (boundary frames, restricted Delaunay): parts
  // touching along an edge or at a vertex are refused here, before any of them runs.
  const BoundarySurface border = extract_boundary(mesh, adj);
  const SurfaceCheck boundary = check_surface(border.surface);
  if (!boundary.manifold()) {
    // Named by a vertex of the file: the first edge, else the first vertex, where parts touch.
    const index_t v = boundary.nonmanifold_edges ? boundary.first_nonmanifold_edge[0] : boundary.first_nonmanifold_vertex;
    throw InputError(file, FileLocation::item("vertex", border.volume_vertex[v]),
                     "the boundary is not a manifold surface (" + std::to_string(boundary.nonmanifold_edges) +
                         " edges and " + std::to_string(boundary.nonmanifold_vertices) +
                         " vertices where parts of the solid touch, this one the first): separate or merge them");
  }
  // Parts that overlap or touch without sharing vertices (two components pushed into each
  // other, a face duplicated instead of shared) leave a boundary that crosses itself: no stage
  // can remesh it (TetGen may not even return on it).
  if (const SelfIntersections si = find_self_intersections(border.surface); si.count)
    throw InputError(file, FileLocation::item("vertex", border.volume_vertex[border.surface.tris[si.examples[0].first][0]]),
                     "the boundary intersects itself (" + std::to_string(si.count) +
                         " pairs of boundary triangles cross or touch): parts of the mesh overlap or touch without "
                         "sharing vertices");
  if (adjacency) *adjacency = std::move(adj);
  return flipped;
}

TetInput load_tet_input(const std::filesystem::path& path, const TetInputOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  TetInput in;
  const io::MeshFormat format = io::format_from_path(path);
  if (io::is_surface_format(format)) {
    const TriSurface surface = io::read_surface(path);
    kernels::TetrahedralizeParams params;
    params.target_edge = options.surface_target_edge;
    params.max_default_edge = options.surface_max_default_edge;
    if (options.surface_default_size_tets > 0 && params.target_edge <= 0 && params.max_default_edge <= 0) {
      in.default_size = coarse_surface_default_size(surface, options.surface_default_size_tets);
      params.max_default_edge = in.default_size.size;
    }
    params.max_tets = options.surface_max_tets;
    params.radius_edge_ratio = options.surface_quality;
    kernels::TetrahedralizeResult r;
    try {
      r = kernels::tetrahedralize_surface(surface, params);
    } catch (const GeometryError& e) {
      throw GeometryError(path.string() + ": " + e.what());
    } catch (const ResourceError& e) {
      throw ResourceError(path.string() + ": " + e.what());
    }
    in.mesh = std::move(r.mesh);
    in.from_surface = true;
    in.surface_triangles = surface.tris.size();
    in.target_edge = r.target_edge;
    in.steiner_points = r.steiner_points;
    in.steiner_cap = r.steiner_cap;
    in.tetgen_switches = r.switches;
    in.quality_dropped = r.quality_dropped;
    in.tetgen_retry_reason = r.retry_reason;
    in.split_surface = r.split_surface;
  } else {
    const HexDomMesh m = io::read_volume(path).mesh;
    if (m.num_cells() != m.tets.size())
      throw InputError(path.string(), {},
                       "the mesh holds " + std::to_string(m.num_cells() - m.tets.size()) +
                           " hexahedra, prisms or pyramids: a tetrahedral mesh is needed");
    in.mesh = to_tet_mesh(m);
  }
  if (!options.renumber) {
    in.flipped_tets = validate_tet_mesh(in.mesh, path.string(), &in.adjacency);
  } else {
    TetMesh file_order = std::move(in.mesh);
    MortonRenumbering r = renumber_along_morton(file_order);
    in.mesh = std::move(r.mesh);
    in.file_vertex = std::move(r.old_vertex);
    try {
      in.flipped_tets = validate_tet_mesh(in.mesh, path.string(), &in.adjacency);
    } catch (const InputError&) {
      // The same check in the file's numbering, so that the error names its first bad tet or
      // vertex as the file numbers them (a failing check on one numbering fails on the other).
      validate_tet_mesh(file_order, path.string(), nullptr);
      throw;
    }
  }
  in.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return in;
}

}  // namespace hexflow::graph
