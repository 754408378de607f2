// VTK XML UnstructuredGrid (.vtu), ASCII data arrays only. VTK's linear cell orders are
// hexflow's own (cell_tables.h), so cells are copied without permutation.
#include <fmt/format.h>

#include <optional>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "io/detail/xml_cursor.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

using detail::TextScanner;
using detail::XmlCursor;
using detail::XmlTag;

class VtuReader {
 public:
  VtuReader(std::string_view text, std::string file) : xml_(text, file), file_(std::move(file)) {}

  VolumeFile read() {
    XmlTag tag;
    if (!xml_.next_element(tag)) xml_.fail_at(1, "file is empty or holds no XML element");
    if (tag.name != "VTKFile") xml_.fail_at(tag.line, fmt::format("not a VTK XML file: first element is <{}>", tag.name));
    const std::string_view type = tag.attr("type").value_or("");
    if (type != "UnstructuredGrid")
      xml_.fail_at(tag.line, fmt::format("VTK file type '{}' is not supported (expected UnstructuredGrid)",
                                         detail::quote_token(type)));
    while (xml_.next_element(tag)) {
      if (tag.closing && tag.name == "Piece") {
        // A second Piece would be cells left out without a word: look for one first.
        const std::size_t end_line = tag.line;
        while (xml_.next_element(tag) && !(tag.closing && tag.name == "UnstructuredGrid") && tag.name != "AppendedData")
          if (!tag.closing && tag.name == "Piece") piece(tag);  // refuses it
        return finish(end_line);
      }
      if (tag.closing) {
        if (tag.name == parent_) parent_ = {};
        continue;
      }
      if (tag.name == "Piece") piece(tag);
      else if (tag.name == "Points" || tag.name == "Cells" || tag.name == "PointData" || tag.name == "CellData" ||
               tag.name == "FieldData") parent_ = tag.self_closing ? std::string_view{} : tag.name;
      else if (tag.name == "DataArray") data_array(tag);
      else if (tag.name == "AppendedData") xml_.fail_at(tag.line, "AppendedData before the end of the Piece");
    }
    xml_.fail_eof("the end of the Piece");
  }

 private:
  std::uint64_t count_attr(const XmlTag& tag, std::string_view key) {
    const auto v = tag.attr(key);
    std::uint64_t n;
    if (!v || !detail::parse_uint(*v, n))
      xml_.fail_at(tag.line, fmt::format("<{}> needs a numeric {} attribute", tag.name, key));
    return n;
  }

  void piece(const XmlTag& tag) {
    if (have_piece_) xml_.fail_at(tag.line, "more than one Piece: only single-piece VTU files are supported");
    have_piece_ = true;
    num_points_ = count_attr(tag, "NumberOfPoints");
    num_cells_ = count_attr(tag, "NumberOfCells");
    // Each point needs 3 numbers, each cell an offset, a type and at least one index: >= 2 bytes each.
    const std::size_t size = xml_.size();
    if (num_points_ > size / 6) xml_.fail_at(tag.line, fmt::format("declares {} points: more than the file can hold", num_points_));
    if (num_cells_ > size / 6) xml_.fail_at(tag.line, fmt::format("declares {} cells: more than the file can hold", num_cells_));
    if (num_points_ > kMaxEntities || num_cells_ > kMaxEntities)
      xml_.fail_at(tag.line, fmt::format("declares {} points and {} cells: more than the {} hexflow supports",
                                         num_points_, num_cells_, kMaxEntities));
  }

  void data_array(const XmlTag& tag) {
    const std::string_view name = tag.attr("Name").value_or("");
    enum class Kind { Skip, Points, Connectivity, Offsets, Types } kind = Kind::Skip;
    if (parent_ == "Points") kind = Kind::Points;
    else if (parent_ == "Cells" && name == "connectivity") kind = Kind::Connectivity;
    else if (parent_ == "Cells" && name == "offsets") kind = Kind::Offsets;
    else if (parent_ == "Cells" && name == "types") kind = Kind::Types;
    if (kind == Kind::Skip) return xml_.skip_content(tag);
    if (!have_piece_) xml_.fail_at(tag.line, "DataArray outside a Piece");
    const std::string_view format = tag.attr("format").value_or("ascii");
    const std::string label = kind == Kind::Points ? std::string("Points") : std::string(name);
    if (format != "ascii")
      xml_.fail_at(tag.line, fmt::format("DataArray '{}' is stored as '{}': only ASCII VTU files are supported",
                                         label, detail::quote_token(format)));
    if (kind == Kind::Points && tag.attr("NumberOfComponents").value_or("1") != "3")
      xml_.fail_at(tag.line, "Points DataArray must have NumberOfComponents=\"3\"");
    const auto [content, line] = xml_.content(tag);
    TextScanner sc(content, file_, /*hash_comments=*/false, line);
    sc.begin_section(fmt::format("DataArray '{}'", label), kind == Kind::Points ? num_points_ : num_cells_);
    switch (kind) {
      case Kind::Points: {
        points_.resize(static_cast<std::size_t>(num_points_));
        for (std::size_t i = 0; i < points_.size(); ++i) {
          sc.set_read(i);
          const double x = sc.real("coordinate");
          const double y = sc.real("coordinate");
          const double z = sc.real("coordinate");
          points_[i] = Vec3(x, y, z);
        }
        break;
      }
      case Kind::Offsets:
      case Kind::Types: {
        auto& dst = kind == Kind::Offsets ? offsets_ : types_;
        dst.resize(static_cast<std::size_t>(num_cells_));
        for (std::size_t i = 0; i < dst.size(); ++i) {
          sc.set_read(i);
          dst[i] = sc.uint(kind == Kind::Offsets ? "cell offset" : "cell type");
        }
        break;
      }
      case Kind::Connectivity:
        conn_.clear();
        conn_.reserve(std::min<std::size_t>(content.size() / 2, 4 * num_cells_));  // exact for tet meshes
        while (!sc.at_end()) conn_.push_back(sc.index("vertex index", "vertex index", 0, num_points_));
        have_conn_ = true;
        break;
      case Kind::Skip: break;
    }
    if (!sc.at_end()) {
      sc.next();
      sc.fail(fmt::format("DataArray '{}' holds more values than the Piece declares", label));
    }
  }

  [[noreturn]] void cell_error(std::size_t i, const std::string& message) const {
    throw InputError(file_, FileLocation::item("cell", i), message);
  }

  // Cross-array checks, then cells into the per-type arrays (file order kept within a type).
  VolumeFile finish(std::size_t line) {
    if (!have_piece_) xml_.fail_at(line, "</Piece> without <Piece>");
    if (num_points_ > 0 && points_.empty()) xml_.fail_at(line, "Piece has no Points array");
    if (num_cells_ > 0 && (offsets_.empty() || types_.empty() || !have_conn_))
      xml_.fail_at(line, "Piece lacks one of the Cells arrays connectivity, offsets, types");
    VolumeFile out;
    HexDomMesh& m = out.mesh;
    m.points = std::move(points_);
    std::size_t per_type[256] = {};
    for (std::uint64_t t : types_) ++per_type[t & 0xff];
    m.tets.reserve(per_type[10]);
    m.hexes.reserve(per_type[12]);
    m.prisms.reserve(per_type[13]);
    m.pyramids.reserve(per_type[14]);
    std::uint64_t begin = 0;
    for (std::size_t i = 0; i < offsets_.size(); ++i) {
      const std::uint64_t end = offsets_[i];
      if (end < begin || end > conn_.size())
        cell_error(i, fmt::format("offset {} out of range {}..{}", end, begin, conn_.size()));
      const std::span<const index_t> v(conn_.data() + begin, static_cast<std::size_t>(end - begin));
      const std::uint64_t type = types_[i];
      std::size_t want = 0;
      switch (type) {
        case 10: want = 4; break;
        case 12: want = 8; break;
        case 13: want = 6; break;
        case 14: want = 5; break;
        default:
          if (type >= 1 && type <= 9) break;  // vertices, lines, polygons: not volume cells
          cell_error(i, fmt::format("VTK cell type {} is not supported (expected tetra 10, hexahedron 12, wedge 13, "
                                    "pyramid 14, or a lower-dimensional linear cell)", type));
      }
      if (want && v.size() != want)
        cell_error(i, fmt::format("VTK cell type {} with {} vertices (expected {})", type, v.size(), want));
      if (type == 10) m.tets.push_back({v[0], v[1], v[2], v[3]});
      if (type == 12) m.hexes.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
      if (type == 13) m.prisms.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
      if (type == 14) m.pyramids.push_back({v[0], v[1], v[2], v[3], v[4]});
      begin = end;
    }
    if (begin != conn_.size())
      cell_error(offsets_.empty() ? 0 : offsets_.size() - 1,
                 fmt::format("last offset {} differs from the connectivity length {}", begin, conn_.size()));
    return out;
  }

  XmlCursor xml_;
  std::string file_;
  std::string_view parent_;
  bool have_piece_ = false;
  bool have_conn_ = false;
  std::uint64_t num_points_ = 0;
  std::uint64_t num_cells_ = 0;
  std::vector<Vec3> points_;
  std::vector<index_t> conn_;
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint64_t> types_;
};

std::string xml_escape(std::string_view s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      default: r += c;
    }
  }
  return r;
}

void write_arrays(detail::TextWriter& w, const char* section, const std::vector<VtuArray>& arrays, std::size_t items) {
  if (arrays.empty()) return;
  w.put("      <").put(section).put(">\n");
  for (const VtuArray& a : arrays) {
    HEXFLOW_ASSERT(a.components >= 1);
    const auto nc = static_cast<std::size_t>(a.components);
    HEXFLOW_ASSERT(a.values.size() == items * nc);
    w.put("        <DataArray type=\"Float64\" Name=\"").put(xml_escape(a.name)).put("\" NumberOfComponents=\"");
    w.uint(nc).put("\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < items; ++i) {
      for (std::size_t k = 0; k < nc; ++k) {
        if (k) w.put(' ');
        w.real(a.values[i * nc + k]);
      }
      w.put('\n');
    }
    w.put("        </DataArray>\n");
  }
  w.put("      </").put(section).put(">\n");
}

template <std::size_t N>
void write_connectivity(detail::TextWriter& w, const std::vector<std::array<index_t, N>>& cells) {
  for (const auto& c : cells) {
    for (std::size_t k = 0; k < N; ++k) w.put(k ? " " : "").uint(c[k]);
    w.put('\n');
  }
}

}  // namespace

VolumeFile read_vtu(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes bytes = detail::read_file_bytes(path, name);
  const std::string_view text = bytes.view();
  return VtuReader(text, name).read();
}

void write_vtu(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options, const VtuFields& fields) {
  detail::check_finite_points(mesh.points, path.string());
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  w.put("<?xml version=\"1.0\"?>\n");
  w.put("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
  w.put("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"").uint(mesh.points.size());
  w.put("\" NumberOfCells=\"").uint(mesh.num_cells()).put("\">\n");
  write_arrays(w, "PointData", fields.point_data, mesh.points.size());
  write_arrays(w, "CellData", fields.cell_data, mesh.num_cells());
  w.put("      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (const Vec3& p : mesh.points) w.point(p).put('\n');
  w.put("        </DataArray>\n      </Points>\n      <Cells>\n");
  w.put("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  write_connectivity(w, mesh.hexes);
  write_connectivity(w, mesh.prisms);
  write_connectivity(w, mesh.pyramids);
  write_connectivity(w, mesh.tets);
  w.put("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  std::uint64_t offset = 0;
  for (CellType t : kAllCellTypes) {  // hexes, prisms, pyramids, tets
    const std::uint64_t nv = cell_info(t).num_vertices;
    for (std::size_t i = 0; i < mesh.num_cells(t); ++i) w.uint(offset += nv).put('\n');
  }
  w.put("        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (CellType t : kAllCellTypes)
    for (std::size_t i = 0; i < mesh.num_cells(t); ++i) w.uint(cell_info(t).vtk_type).put('\n');
  w.put("        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
