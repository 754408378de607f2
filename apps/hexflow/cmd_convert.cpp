// hexflow convert IN OUT: between mesh formats; a volume written to a surface format becomes its
// boundary.
#include <fmt/format.h>

#include "commands.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/hexdom_boundary.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/graph/tet_input.h"

namespace hexflow::apps {

namespace {
struct ConvertArgs {
  std::string in, out;
  bool force = false;
};

int convert(const ConvertArgs& a, Streams io) {
  const std::filesystem::path in(a.in), out(a.out);
  const io::MeshFormat fin = io::format_from_path(in), fout = io::format_from_path(out);
  io::check_writable(out, a.force);
  const io::WriteOptions wo{a.force};
  if (io::is_surface_format(fin)) {
    if (!io::is_surface_format(fout))
      throw UsageError(in.string() + " is a surface; use 'hexflow tetrahedralize' to make a volume mesh of it");
    const TriSurface s = io::read_surface(in);
    io::write_surface(out, s, wo);
    io.out << fmt::format("wrote {}: {} vertices, {} triangles\n", out.string(), s.points.size(), s.tris.size());
    return 0;
  }
  const io::VolumeFile file = io::read_volume(in);
  const HexDomMesh& m = file.mesh;
  if (m.tets.empty() && m.hexes.empty() && m.prisms.empty() && m.pyramids.empty())
    throw GeometryError(in.string() + ": the mesh has no volume cells (tetrahedra, hexahedra, prisms or pyramids): nothing to convert");
  if (io::is_surface_format(fout) && !(m.hexes.empty() && m.prisms.empty() && m.pyramids.empty())) {
    // A hex-dominant mesh: its unshared faces, quads fanned around their centroids (exact for
    // a warped quad), the vertices compacted to those used.
    const CellVolumeCensus census = census_cell_volumes(m);
    if (census.nonpositive)
      throw GeometryError(fmt::format("{}: {} cells have non-positive volume (first: {} {}): its boundary would not bound a solid",
                                      in.string(), census.nonpositive, cell_info(census.first_type).name, census.first_index));
    const TriSurface fan = hexdom_boundary_surface(m);
    TriSurface b;
    std::vector<index_t> id(fan.points.size(), kInvalid);
    for (const Tri& t : fan.tris) {
      Tri u;
      for (int k = 0; k < 3; ++k) {
        index_t& v = id[t[k]];
        if (v == kInvalid) {
          v = b.num_vertices();
          b.points.push_back(fan.points[t[k]]);
        }
        u[k] = v;
      }
      b.tris.push_back(u);
    }
    io::write_surface(out, b, wo);
    io.out << fmt::format("wrote the boundary of {} to {}: {} vertices, {} triangles (quads fanned around their centroids)\n",
                          in.string(), out.string(), b.points.size(), b.tris.size());
    return 0;
  }
  if (io::is_surface_format(fout)) {
    TetMesh tm = to_tet_mesh(m);
    TetAdjacency adjacency;
    graph::validate_tet_mesh(tm, in.string(), &adjacency);  // a boundary of broken tets would be garbage
    const BoundarySurface b = extract_boundary(tm, adjacency);
    io::write_surface(out, b.surface, wo);
    io.out << fmt::format("wrote the boundary of {} to {}: {} vertices, {} triangles\n", in.string(), out.string(),
                          b.surface.points.size(), b.surface.tris.size());
    return 0;
  }
  const CellVolumeCensus census = census_cell_volumes(m);
  if (census.nonpositive)
    io.err << fmt::format("hexflow: warning: {}: {} cells have non-positive volume (first: {} {}); written as they are\n",
                          in.string(), census.nonpositive, cell_info(census.first_type).name, census.first_index);
  io::write_volume(out, m, wo);
  io.out << fmt::format("wrote {}: {} vertices, {} hexahedra, {} prisms, {} pyramids, {} tetrahedra\n", out.string(),
                        m.points.size(), m.hexes.size(), m.prisms.size(), m.pyramids.size(), m.tets.size());
  return 0;
}
}  // namespace

Action add_convert_command(CLI::App& app, CommonOptions& common, Streams io) {
  auto* cmd = app.add_subcommand("convert", "Convert a mesh or surface between formats (by extension); a volume "
                                            "mesh written as .obj/.off/.stl becomes its boundary surface");
  auto a = std::make_shared<ConvertArgs>();
  cmd->add_option("IN", a->in, "Input file")->required();
  cmd->add_option("OUT", a->out, "Output file (.mesh .msh .vtu .node .obj .off .stl)")->required();
  cmd->add_flag("--force", a->force, "Overwrite OUT if it exists");
  add_threads_option(*cmd, common);
  return [a, io]() { return convert(*a, io); };
}

}  // namespace hexflow::apps
