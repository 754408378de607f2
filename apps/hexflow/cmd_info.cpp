// hexflow info FILE: counts, extent, edge length, volume, validity of a mesh or a surface.
#include <fmt/format.h>

#include "commands.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/self_intersection.h"
#include "hexflow/engine/tet_adjacency.h"

namespace hexflow::apps {

namespace {
std::string yes_no(bool b) { return b ? "yes" : "no"; }

void print_box(std::ostream& out, const BoundingBox& b) {
  out << fmt::format("bounding box:     [{:.6g}, {:.6g}, {:.6g}] .. [{:.6g}, {:.6g}, {:.6g}]\n", b.min.x(), b.min.y(),
                     b.min.z(), b.max.x(), b.max.y(), b.max.z());
}

void print_surface_check(std::ostream& out, const SurfaceCheck& c, const char* label, std::size_t triangles) {
  out << fmt::format("{:<18}{} triangles, {} edges, {} component(s)\n", label, triangles, c.num_edges, c.components);
  out << fmt::format("  closed:         {} ({} border edges)\n", yes_no(c.closed()), c.border_edges);
  out << fmt::format("  manifold:       {} ({} non-manifold edges, {} non-manifold vertices)\n", yes_no(c.manifold()),
                     c.nonmanifold_edges, c.nonmanifold_vertices);
  out << fmt::format("  oriented:       {} ({} inconsistent edges)\n", yes_no(c.oriented()), c.misoriented_edges);
  if (c.degenerate_triangles || c.duplicate_triangles)
    out << fmt::format("  defects:        {} degenerate, {} duplicate triangles\n", c.degenerate_triangles,
                       c.duplicate_triangles);
}

int info_surface(const std::filesystem::path& path, std::ostream& out) {
  const TriSurface s = io::read_surface(path);
  const SurfaceCheck c = check_surface(s);
  out << fmt::format("file:             {} ({} surface)\n", path.string(), io::format_name(io::format_from_path(path)));
  out << fmt::format("vertices:         {}\n", s.points.size());
  out << fmt::format("triangles:        {}\n", s.tris.size());
  print_box(out, bounding_box(s.points));
  out << fmt::format("average edge:     {:.6g}\n", average_edge_length(s));
  out << fmt::format("area:             {:.10g}\n", c.area);
  out << fmt::format("enclosed volume:  {:.10g}{}\n", c.signed_volume, c.closed() ? "" : " (open surface: meaningless)");
  print_surface_check(out, c, "surface:", s.tris.size());
  const SelfIntersections si = find_self_intersections(s);
  out << fmt::format("  intersecting:   {} pairs of triangles{}\n", si.count,
                     si.count ? fmt::format(" (first: {} and {})", si.examples[0].first, si.examples[0].second) : "");
  const bool solid = c.is_closed_solid_boundary() && c.signed_volume > 0 && si.count == 0;
  out << fmt::format("solid boundary:   {}{}\n", yes_no(solid),
                     c.is_closed_solid_boundary() && !(c.signed_volume > 0) ? " (oriented inwards)" : "");
  return 0;
}

int info_volume(const std::filesystem::path& path, std::ostream& out) {
  const io::VolumeFile file = io::read_volume(path);
  const HexDomMesh& m = file.mesh;
  out << fmt::format("file:             {} ({})\n", path.string(), io::format_name(io::format_from_path(path)));
  out << fmt::format("vertices:         {}\n", m.points.size());
  const char* plural[] = {"tetrahedra:", "hexahedra:", "prisms:", "pyramids:"};
  for (CellType t : kAllCellTypes)
    if (m.num_cells(t) || t == CellType::Tet) out << fmt::format("{:<18}{}\n", plural[int(t)], m.num_cells(t));
  if (!file.features.triangles.empty() || !file.features.ridges.empty() || !file.features.corners.empty())
    out << fmt::format("features:         {} triangles, {} edges, {} ridges, {} corners\n",
                       file.features.triangles.size(), file.features.edges.size(), file.features.ridges.size(),
                       file.features.corners.size());
  print_box(out, bounding_box(m.points));
  out << fmt::format("average edge:     {:.6g}\n", average_edge_length(m));
  const CellVolumeCensus census = census_cell_volumes(m);
  out << fmt::format("volume:           {:.10g}{}\n", census.total_volume,
                     m.num_cells() != m.tets.size() ? " (non-planar quad faces fanned from their centroids)" : "");
  if (m.num_cells() == 0) out << "warning:          the mesh has no cells\n";
  if (census.nonpositive && m.num_cells() != m.tets.size())
    out << fmt::format("non-positive:     {} cells (first: {} {})\n", census.nonpositive, cell_info(census.first_type).name,
                       census.first_index);

  if (!m.tets.empty()) {
    TetMesh tm;
    tm.points = m.points;
    tm.tets = m.tets;
    const TetOrientation o = classify_tets(tm);
    out << fmt::format("tet orientation:  {} positive, {} inverted, {} degenerate\n", o.positive, o.inverted, o.degenerate);
    if (o.inverted) out << fmt::format("  first inverted:   tetrahedron {}\n", o.first_inverted);
    if (o.degenerate) out << fmt::format("  first degenerate: tetrahedron {}\n", o.first_degenerate);
    if (m.num_cells() == m.tets.size() && o.degenerate == 0) {
      const TetAdjacency adj = build_tet_adjacency(tm);
      out << fmt::format("tet facets:       {} interior pairs, {} border, {} non-manifold\n",
                         (adj.opposite.size() - adj.num_border_facets - adj.num_nonmanifold_facets) / 2,
                         adj.num_border_facets, adj.num_nonmanifold_facets);
      const BoundarySurface b = extract_boundary(tm, adj);
      const SurfaceCheck c = check_surface(b.surface);
      print_surface_check(out, c, "boundary:", b.surface.tris.size());
      out << fmt::format("  enclosed volume: {:.10g}\n", c.signed_volume);
    }
  }
  out << fmt::format("unused vertices:  {}\n", count_unreferenced_vertices(m));
  return 0;
}
}  // namespace

Action add_info_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("info", "Print counts, bounding box, average edge length, volume and validity "
                                         "(orientation, closed/manifold boundary) of a mesh or surface");
  auto path = std::make_shared<std::string>();
  cmd->add_option("FILE", *path, "Mesh (.mesh .node/.ele .msh .vtu) or surface (.obj .off .stl)")->required();
  add_threads_option(*cmd, common);
  return [path, io]() {
    const std::filesystem::path p(*path);
    return io::is_surface_format(io::format_from_path(p)) ? info_surface(p, io.out) : info_volume(p, io.out);
  };
}

}  // namespace hexflow::apps
