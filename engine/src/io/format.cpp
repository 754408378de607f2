// Choosing a reader or writer from a file name.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

constexpr const char* kExpected = "(expected .mesh, .node, .ele, .msh, .vtu, .obj, .off, .stl)";

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void not_a_volume(const fs::path& path, MeshFormat f) {
  throw UsageError(fmt::format("{}: {} is a surface format; expected a volume mesh (.mesh, .node/.ele, .msh, .vtu)",
                               path.string(), format_name(f)));
}

[[noreturn]] void not_a_surface(const fs::path& path, MeshFormat f) {
  throw UsageError(fmt::format("{}: {} is a volume mesh format; expected a surface (.obj, .off, .stl)", path.string(),
                               format_name(f)));
}

}  // namespace

MeshFormat format_from_path(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".mesh") return MeshFormat::Medit;
  if (ext == ".node" || ext == ".ele") return MeshFormat::TetGen;
  if (ext == ".msh") return MeshFormat::Gmsh;
  if (ext == ".vtu") return MeshFormat::Vtu;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext.empty()) throw UsageError(fmt::format("{}: no file extension to tell the mesh format {}", path.string(), kExpected));
  throw UsageError(fmt::format("{}: unknown mesh format '{}' {}", path.string(), path.extension().string(), kExpected));
}

bool is_surface_format(MeshFormat format) {
  return format == MeshFormat::Obj || format == MeshFormat::Off || format == MeshFormat::Stl;
}

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::Medit: return "Medit";
    case MeshFormat::TetGen: return "TetGen";
    case MeshFormat::Gmsh: return "Gmsh";
    case MeshFormat::Vtu: return "VTU";
    case MeshFormat::Obj: return "OBJ";
    case MeshFormat::Off: return "OFF";
    case MeshFormat::Stl: return "STL";
  }
  return "unknown";
}

VolumeFile read_volume(const fs::path& path) {
  const MeshFormat f = format_from_path(path);
  switch (f) {
    case MeshFormat::Medit: return read_medit(path);
    case MeshFormat::TetGen: return read_tetgen(path);
    case MeshFormat::Gmsh: return read_gmsh(path);
    case MeshFormat::Vtu: return read_vtu(path);
    default: not_a_volume(path, f);
  }
}

TriSurface read_surface(const fs::path& path) {
  const MeshFormat f = format_from_path(path);
  TriSurface s;
  switch (f) {
    case MeshFormat::Obj: s = read_obj(path); break;
    case MeshFormat::Off: s = read_off(path); break;
    case MeshFormat::Stl: s = read_stl(path); break;
    default: not_a_surface(path, f);
  }
  // A well-formed file with no faces (or an OBJ of lines it ignores) is no surface of anything.
  if (s.tris.empty()) throw InputError(path.string(), {}, "no triangles: the surface is empty");
  return s;
}

void write_volume(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options) {
  const MeshFormat f = format_from_path(path);
  switch (f) {
    case MeshFormat::Medit: return write_medit(path, mesh, options);
    case MeshFormat::TetGen: return write_tetgen(path, mesh, options);
    case MeshFormat::Gmsh: return write_gmsh(path, mesh, options);
    case MeshFormat::Vtu: return write_vtu(path, mesh, options);
    default: not_a_volume(path, f);
  }
}

void write_surface(const fs::path& path, const TriSurface& surface, const WriteOptions& options) {
  const MeshFormat f = format_from_path(path);
  switch (f) {
    case MeshFormat::Obj: return write_obj(path, surface, options);
    case MeshFormat::Off: return write_off(path, surface, options);
    case MeshFormat::Stl: return write_stl(path, surface, options);
    default: not_a_surface(path, f);
  }
}

}  // namespace hexflow::io
