// Medit ASCII .mesh (the libMeshb "GMF" text form): keyword sections, 1-based indices, a
// reference number after every record. Keywords are case-sensitive, as in libMeshb.
#include <fmt/format.h>

#include <cmath>
#include <string_view>

#include "io/detail/parallel_records.h"
#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

using detail::TextScanner;

// Sections read only to be skipped: numeric fields per record in 3D (libMeshb keyword table).
struct SkippedSection {
  std::string_view name;
  int fields;
};
constexpr SkippedSection kSkipped[] = {
    {"RequiredTriangles", 1},      {"RequiredQuadrilaterals", 1},        {"Normals", 3},
    {"Tangents", 3},               {"NormalAtVertices", 2},              {"TangentAtVertices", 2},
    {"TangentAtEdgeVertices", 3},  {"NormalAtTriangleVertices", 3},      {"NormalAtQuadrilateralVertices", 4},
};

const char* plural(CellType type) {
  switch (type) {
    case CellType::Tet: return "tetrahedra";
    case CellType::Hex: return "hexahedra";
    case CellType::Prism: return "prisms";
    case CellType::Pyramid: return "pyramids";
  }
  return "cells";
}

bool looks_numeric(std::string_view t) {
  double v;
  return detail::parse_double(t, v);
}

class MeditReader {
 public:
  MeditReader(std::string_view text, std::string file) : sc_(text, std::move(file), /*hash_comments=*/true) {}

  VolumeFile read() {
    if (sc_.at_end()) sc_.fail_at(1, "file is empty");
    header();
    for (;;) {
      const std::string_view kw = sc_.next();
      if (kw.empty() || kw == "End") break;
      section(kw);
    }
    return std::move(out_);
  }

 private:
  void header() {
    const std::string_view t = sc_.next();
    if (t != "MeshVersionFormatted")
      sc_.fail(fmt::format("not a Medit file: expected 'MeshVersionFormatted', found '{}'", detail::quote_token(t)));
    // 1 and 2 differ in binary files only (float vs double); 3 and 4 widen binary integers.
    const std::uint64_t version = sc_.uint("format version");
    if (version < 1 || version > 4) sc_.fail(fmt::format("unsupported MeshVersionFormatted {} (expected 1 to 4)", version));
  }

  void section(std::string_view kw) {
    if (kw == "Dimension") return dimension();
    if (kw == "Vertices") return vertices();
    if (!have_dim_) sc_.fail(fmt::format("section {} before Dimension", kw));
    if (kw == "Tetrahedra") return cells(kw, CellType::Tet, out_.mesh.tets);
    if (kw == "Hexahedra") return cells(kw, CellType::Hex, out_.mesh.hexes);
    if (kw == "Prisms" || kw == "Pentahedra") return cells(kw, CellType::Prism, out_.mesh.prisms);
    if (kw == "Pyramids") return cells(kw, CellType::Pyramid, out_.mesh.pyramids);
    if (kw == "Triangles") return faces(kw, &out_.features.triangles);
    if (kw == "Quadrilaterals") return faces<4>(kw, nullptr);
    if (kw == "Edges") return faces(kw, &out_.features.edges);
    if (kw == "Corners") return indices(kw, "vertex index", nv(kw), &out_.features.corners);
    if (kw == "RequiredVertices") return indices(kw, "vertex index", nv(kw), nullptr);
    if (kw == "Ridges") return indices(kw, "edge index", out_.features.edges.size(), &out_.features.ridges);
    if (kw == "RequiredEdges") return indices(kw, "edge index", out_.features.edges.size(), nullptr);
    if (kw == "AngleOfCornerBound") {  // a single value, no count
      sc_.real("angle");
      return;
    }
    for (const SkippedSection& s : kSkipped)
      if (kw == s.name) return skip(kw, s.fields);
    if (looks_numeric(kw))
      sc_.fail(fmt::format("expected a section keyword, found '{}' (more records than the section declared?)",
                           detail::quote_token(kw)));
    sc_.fail(fmt::format("unknown keyword '{}'", detail::quote_token(kw)));
  }

  void dimension() {
    const std::uint64_t d = sc_.uint("dimension");
    if (d != 3) sc_.fail(fmt::format("Dimension {}: only 3D meshes are supported", d));
    have_dim_ = true;
  }

  std::size_t nv(std::string_view kw) const {
    if (!have_vertices_) sc_.fail(fmt::format("section {} before Vertices", kw));
    return out_.mesh.points.size();
  }

  void vertices() {
    if (!have_dim_) sc_.fail("section Vertices before Dimension");
    if (have_vertices_) sc_.fail("second Vertices section");
    have_vertices_ = true;
    const std::size_t n = sc_.declared_count("vertices", 8);
    auto& pts = out_.mesh.points;
    pts.resize(n);
    sc_.begin_section("section Vertices", n);
    if (n >= detail::kParallelRecords) {
      const auto done = detail::parse_records(sc_.rest(), sc_.classes(), n, 4, [&](std::size_t r, std::size_t f, std::string_view t) {
        if (f == 3) {
          std::int64_t ref;
          return detail::parse_int(t, ref);
        }
        double x;
        if (!detail::parse_double(t, x) || !std::isfinite(x)) return false;
        pts[r][static_cast<Eigen::Index>(f)] = x;
        return true;
      });
      if (done) {
        sc_.advance(done->bytes, done->lines);
        sc_.end_section();
        return;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      sc_.set_read(i);
      const double x = sc_.real("coordinate");
      const double y = sc_.real("coordinate");
      const double z = sc_.real("coordinate");
      pts[i] = Vec3(x, y, z);
      sc_.integer("vertex reference");
    }
    sc_.end_section();
  }

  // Cells keep their file order; Medit's order is Gmsh's, so prisms go through to_gmsh.
  template <std::size_t N>
  void cells(std::string_view kw, CellType type, std::vector<std::array<index_t, N>>& dst) {
    const std::size_t nverts = nv(kw);
    const std::size_t n = sc_.declared_count(plural(type), 2 * (N + 1));
    const std::span<const std::uint8_t> perm = cell_info(type).to_gmsh;
    const std::string expected = fmt::format("{} vertex indices", N);
    sc_.begin_section(fmt::format("section {}", kw), n);
    if (n >= detail::kParallelRecords) {
      const std::size_t first = dst.size();
      dst.resize(first + n);
      const auto done = detail::parse_records(sc_.rest(), sc_.classes(), n, N + 1, [&](std::size_t r, std::size_t f, std::string_view t) {
        if (f == N) {
          std::int64_t ref;
          return detail::parse_int(t, ref);
        }
        std::uint64_t v;
        if (!detail::parse_uint(t, v) || v < 1 || v > nverts) return false;
        dst[first + r][perm[f]] = static_cast<index_t>(v - 1);
        return true;
      });
      if (done) {
        sc_.advance(done->bytes, done->lines);
        sc_.end_section();
        return;
      }
      dst.resize(first);  // the serial reader names what was wrong
    }
    dst.reserve(dst.size() + n);  // reserve, not resize: no zero-filling of 160 MB for 10 M tets
    for (std::size_t i = 0; i < n; ++i) {
      sc_.set_read(i);
      std::array<index_t, N> c;
      for (std::size_t k = 0; k < N; ++k) c[perm[k]] = sc_.index(expected.c_str(), "vertex index", 1, nverts);
      sc_.integer("cell reference");
      dst.push_back(c);
    }
    sc_.end_section();
  }

  // Triangles, quadrilaterals and edges: N vertex indices and a reference; kept if dst is set.
  template <std::size_t N>
  void faces(std::string_view kw, std::vector<std::array<index_t, N>>* dst) {
    const std::size_t nverts = nv(kw);
    const std::size_t n = sc_.declared_count(N == 2 ? "edges" : N == 3 ? "triangles" : "quadrilaterals", 2 * (N + 1));
    const std::string expected = fmt::format("{} vertex indices", N);
    if (dst) dst->reserve(dst->size() + n);
    sc_.begin_section(fmt::format("section {}", kw), n);
    for (std::size_t i = 0; i < n; ++i) {
      sc_.set_read(i);
      std::array<index_t, N> f;
      for (std::size_t k = 0; k < N; ++k) f[k] = sc_.index(expected.c_str(), "vertex index", 1, nverts);
      sc_.integer("reference");
      if (dst) dst->push_back(f);
    }
    sc_.end_section();
  }

  // One index per record (corners, ridges, required entities), in 1..range.
  void indices(std::string_view kw, const char* noun, std::size_t range, std::vector<index_t>* dst) {
    const std::size_t n = sc_.declared_count("entries", 2);
    if (dst) dst->reserve(dst->size() + n);
    sc_.begin_section(fmt::format("section {}", kw), n);
    for (std::size_t i = 0; i < n; ++i) {
      sc_.set_read(i);
      const index_t v = sc_.index(noun, noun, 1, range);
      if (dst) dst->push_back(v);
    }
    sc_.end_section();
  }

  void skip(std::string_view kw, int fields) {
    const std::size_t n = sc_.declared_count("entries", 2 * static_cast<std::size_t>(fields));
    sc_.begin_section(fmt::format("section {}", kw), n);
    for (std::size_t i = 0; i < n; ++i) {
      sc_.set_read(i);
      for (int k = 0; k < fields; ++k) sc_.any_real("number");
    }
    sc_.end_section();
  }

  TextScanner sc_;
  VolumeFile out_;
  bool have_dim_ = false;
  bool have_vertices_ = false;
};

template <std::size_t N>
void write_cells(detail::TextWriter& w, const char* keyword, CellType type, const std::vector<std::array<index_t, N>>& cells) {
  if (cells.empty()) return;
  const std::span<const std::uint8_t> perm = cell_info(type).to_gmsh;
  w.put('\n').put(keyword).put('\n').uint(cells.size()).put('\n');
  for (const auto& c : cells) {
    for (std::size_t k = 0; k < N; ++k) w.uint(std::uint64_t{c[perm[k]]} + 1).put(' ');
    w.put("1\n");
  }
}

}  // namespace

VolumeFile read_medit(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes bytes = detail::read_text_file(path, name);
  const std::string_view text = bytes.view();
  return MeditReader(text, name).read();
}

void write_medit(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options) {
  detail::check_finite_points(mesh.points, path.string());
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  w.put("MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n").uint(mesh.points.size()).put('\n');
  for (const Vec3& p : mesh.points) w.point(p).put(" 0\n");
  write_cells(w, "Tetrahedra", CellType::Tet, mesh.tets);
  write_cells(w, "Hexahedra", CellType::Hex, mesh.hexes);
  write_cells(w, "Prisms", CellType::Prism, mesh.prisms);
  write_cells(w, "Pyramids", CellType::Pyramid, mesh.pyramids);
  w.put("\nEnd\n");
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
