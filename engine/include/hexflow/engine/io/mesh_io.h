/// Reading and writing meshes: Medit .mesh, TetGen .node/.ele, Gmsh .msh 4.1, VTK .vtu, and the
/// surface formats OBJ, OFF, STL. Every reader throws InputError naming the file and the line
/// (text) or byte offset (binary) of the first problem; every writer goes through AtomicFile.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/surface_mesh.h"

namespace hexflow::io {

namespace fs = std::filesystem;

enum class MeshFormat { Medit, TetGen, Gmsh, Vtu, Obj, Off, Stl };

/// Format from the extension (.mesh .node .ele .msh .vtu .obj .off .stl, case-insensitive);
/// throws UsageError naming the file for anything else.
MeshFormat format_from_path(const fs::path& path);
bool is_surface_format(MeshFormat format);  ///< OBJ, OFF, STL
const char* format_name(MeshFormat format);

/// What a Medit file may carry besides cells; kept so that a future stage can use the features.
struct MeshFeatures {
  std::vector<Tri> triangles;                    ///< boundary/interface triangles
  std::vector<std::array<index_t, 2>> edges;     ///< Edges section
  std::vector<index_t> ridges;                   ///< indices into edges (sharp edges)
  std::vector<VertId> corners;                   ///< Corners section
};

/// A volume mesh file: cells (any of the four types, hexflow vertex order) and features.
struct VolumeFile {
  HexDomMesh mesh;
  MeshFeatures features;
};

/// Readers of volume meshes. Indices are checked against the vertex count, coordinates must be
/// finite, declared counts must fit in the file. Cell orientation is NOT changed here.
VolumeFile read_medit(const fs::path& path);
VolumeFile read_tetgen(const fs::path& path);  ///< base.node + base.ele; path may name either or the base
VolumeFile read_gmsh(const fs::path& path);    ///< MSH 4.1 ASCII; lower-dimensional elements are ignored
VolumeFile read_vtu(const fs::path& path);     ///< ASCII VTU with linear tets/hexes/wedges/pyramids
VolumeFile read_volume(const fs::path& path);  ///< by extension

/// Readers of triangle surfaces; polygons are fanned into triangles, STL vertices are merged
/// by exact coordinates (first occurrence order).
TriSurface read_obj(const fs::path& path);
TriSurface read_off(const fs::path& path);
TriSurface read_stl(const fs::path& path);  ///< ASCII or binary, detected from the content
TriSurface read_surface(const fs::path& path);  ///< by extension (.obj .off .stl)

struct WriteOptions {
  bool overwrite = false;  ///< replace an existing file (the --force option)
};

/// Per-point and per-cell arrays for VTU output. Cells are numbered hexes, prisms, pyramids,
/// tets, in that order.
struct VtuArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  ///< #items x components
};
struct VtuFields {
  std::vector<VtuArray> point_data;
  std::vector<VtuArray> cell_data;
};

void write_medit(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options);
void write_gmsh(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options);
void write_vtu(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options,
               const VtuFields& fields = {});
/// Writes base.node and base.ele (tets only; GeometryError otherwise).
void write_tetgen(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options);
void write_volume(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options);  ///< by extension

void write_obj(const fs::path& path, const TriSurface& surface, const WriteOptions& options);
void write_off(const fs::path& path, const TriSurface& surface, const WriteOptions& options);
void write_stl(const fs::path& path, const TriSurface& surface, const WriteOptions& options);  ///< binary
void write_surface(const fs::path& path, const TriSurface& surface, const WriteOptions& options);  ///< by extension

}  // namespace hexflow::io
