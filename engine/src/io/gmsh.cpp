// Gmsh MSH 4.1 ASCII (Gmsh reference manual, "MSH file format"): $Nodes and $Elements come in
// entity blocks, node tags may be sparse, and every other section is skipped to its $End.
#include <fmt/format.h>

#include <algorithm>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

using detail::TextScanner;

// Nodes per element type (Gmsh manual, "MSH file format", element types 1-31, 92, 93); 0 for
// types we do not know, which are an error since their records cannot be skipped.
std::size_t gmsh_nodes_per_element(std::uint64_t type) {
  static constexpr std::uint8_t kNodes[] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1,
                                            8, 20, 15, 13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
  if (type < std::size(kNodes)) return kNodes[type];
  if (type == 92) return 64;
  if (type == 93) return 125;
  return 0;
}

// Node tag -> compact vertex id. Dense when the tags are nearly consecutive (the usual case),
// else a sorted table; both are sized by counts already checked against the file size.
class NodeMap {
 public:
  void init(std::size_t num_nodes, std::uint64_t max_tag) {
    dense_mode_ = max_tag <= 2 * std::uint64_t{num_nodes} + 1024;
    if (dense_mode_) dense_.assign(static_cast<std::size_t>(max_tag) + 1, kInvalid);
    else sorted_.reserve(num_nodes);
  }
  /// False if the tag was already used (dense mode; sparse duplicates are found by finish()).
  bool add(std::uint64_t tag, index_t id) {
    if (!dense_mode_) {
      sorted_.emplace_back(tag, id);
      return true;
    }
    if (dense_[tag] != kInvalid) return false;
    dense_[tag] = id;
    return true;
  }
  /// Sorts the sparse table; returns a duplicated tag, or 0 if none.
  std::uint64_t finish() {
    if (dense_mode_) return 0;
    std::sort(sorted_.begin(), sorted_.end());
    for (std::size_t i = 1; i < sorted_.size(); ++i)
      if (sorted_[i].first == sorted_[i - 1].first) return sorted_[i].first;
    return 0;
  }
  index_t find(std::uint64_t tag) const {
    if (dense_mode_) return tag < dense_.size() ? dense_[tag] : kInvalid;
    auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(tag, index_t{0}));
    return it != sorted_.end() && it->first == tag ? it->second : kInvalid;
  }

 private:
  bool dense_mode_ = true;
  std::vector<index_t> dense_;
  std::vector<std::pair<std::uint64_t, index_t>> sorted_;
};

class GmshReader {
 public:
  GmshReader(std::string_view text, std::string file) : sc_(text, std::move(file), /*hash_comments=*/false) {}

  VolumeFile read() {
    if (sc_.at_end()) sc_.fail_at(1, "file is empty");
    for (;;) {
      const std::string_view t = sc_.next();
      if (t.empty()) break;
      if (!have_format_ && t != "$MeshFormat")
        sc_.fail(fmt::format("not a Gmsh MSH file: expected '$MeshFormat', found '{}'", detail::quote_token(t)));
      if (t.size() < 2 || t[0] != '$' || t.substr(0, 4) == "$End")
        sc_.fail(fmt::format("expected a $Section, found '{}'", detail::quote_token(t)));
      if (t == "$MeshFormat") mesh_format();
      else if (t == "$Nodes") nodes();
      else if (t == "$Elements") elements();
      else skip(t);
    }
    return std::move(out_);
  }

 private:
  void mesh_format() {
    if (have_format_) sc_.fail("second $MeshFormat section");
    const std::string_view version = sc_.next();
    if (version.empty()) sc_.fail_eof("the MSH version");
    if (version.substr(0, 2) == "2." || version == "2")
      sc_.fail(fmt::format("MSH version {} is not supported (expected 4.1; re-export as MSH 4.1 ASCII)",
                           detail::quote_token(version)));
    if (version != "4.1")
      sc_.fail(fmt::format("MSH version {} is not supported (expected 4.1)", detail::quote_token(version)));
    const std::uint64_t file_type = sc_.uint("file type");
    if (file_type == 1) sc_.fail("binary MSH files are not supported (expected ASCII MSH 4.1)");
    if (file_type != 0) sc_.fail(fmt::format("unknown MSH file type {} (expected 0 for ASCII)", file_type));
    sc_.uint("data size");
    sc_.expect("$EndMeshFormat");
    have_format_ = true;
  }

  void nodes() {
    if (have_nodes_) sc_.fail("second $Nodes section");
    have_nodes_ = true;
    const std::size_t header_line = sc_.line();
    // A block header is 4 numbers (>= 8 bytes); a node is a tag and 3 coordinates (>= 8 bytes).
    const std::size_t blocks = sc_.declared_count("node blocks", 8);
    const std::size_t n = sc_.declared_count("nodes", 8);
    const std::uint64_t min_tag = sc_.uint("minimum node tag");
    const std::uint64_t max_tag = sc_.uint("maximum node tag");
    if (n > 0 && (min_tag < 1 || max_tag < min_tag || max_tag - min_tag < n - 1))
      sc_.fail(fmt::format("node tag range {}..{} cannot hold {} nodes", min_tag, max_tag, n));
    map_.init(n, max_tag);
    auto& pts = out_.mesh.points;
    pts.resize(n);
    std::size_t done = 0;
    sc_.begin_section("section $Nodes", n);
    for (std::size_t b = 0; b < blocks; ++b) {
      sc_.set_read(done);
      const std::uint64_t dim = sc_.uint("entity dimension");
      if (dim > 3) sc_.fail(fmt::format("entity dimension {} (expected 0 to 3)", dim));
      sc_.integer("entity tag");
      const std::uint64_t parametric = sc_.uint("parametric flag");
      if (parametric > 1) sc_.fail(fmt::format("parametric flag {} (expected 0 or 1)", parametric));
      const std::uint64_t m = sc_.uint("number of nodes in block");
      if (m > n - done) sc_.fail(fmt::format("node blocks hold more than the {} nodes declared", n));
      for (std::size_t j = 0; j < m; ++j) {
        sc_.set_read(done + j);
        const std::uint64_t tag = sc_.uint("node tag");
        if (tag < min_tag || tag > max_tag)
          sc_.fail(fmt::format("node tag {} outside the declared range {}..{}", tag, min_tag, max_tag));
        if (!map_.add(tag, static_cast<index_t>(done + j))) sc_.fail(fmt::format("duplicate node tag {}", tag));
      }
      // Nodes on curves and surfaces of a parametric block carry dim extra coordinates (u, v, w).
      const std::uint64_t extra = parametric ? dim : 0;
      for (std::size_t j = 0; j < m; ++j) {
        sc_.set_read(done + j);
        const double x = sc_.real("coordinate");
        const double y = sc_.real("coordinate");
        const double z = sc_.real("coordinate");
        pts[done + j] = Vec3(x, y, z);
        for (std::uint64_t k = 0; k < extra; ++k) sc_.real("parametric coordinate");
      }
      done += static_cast<std::size_t>(m);
    }
    sc_.set_read(done);
    if (done != n) sc_.fail(fmt::format("declares {} nodes but its blocks hold {}", n, done));
    sc_.expect("$EndNodes");
    sc_.end_section();
    if (const std::uint64_t dup = map_.finish()) sc_.fail_at(header_line, fmt::format("duplicate node tag {}", dup));
  }

  template <std::size_t N>
  void read_cells(std::size_t m, std::size_t done, CellType type, std::vector<std::array<index_t, N>>& dst) {
    const std::span<const std::uint8_t> perm = cell_info(type).to_gmsh;
    dst.reserve(dst.size() + m);
    for (std::size_t j = 0; j < m; ++j) {
      sc_.set_read(done + j);
      sc_.uint("element tag");
      std::array<index_t, N> c;
      for (std::size_t k = 0; k < N; ++k) c[perm[k]] = node();
      dst.push_back(c);
    }
  }

  index_t node() {
    const std::uint64_t tag = sc_.uint("node tag");
    const index_t id = map_.find(tag);
    if (id == kInvalid) [[unlikely]]
      sc_.fail(fmt::format("unknown node tag {}", tag));
    return id;
  }

  void elements() {
    if (!have_nodes_) sc_.fail("$Elements before $Nodes");
    const std::size_t blocks = sc_.declared_count("element blocks", 8);
    const std::size_t n = sc_.declared_count("elements", 4);
    sc_.uint("minimum element tag");
    sc_.uint("maximum element tag");
    std::size_t done = 0;
    sc_.begin_section("section $Elements", n);
    for (std::size_t b = 0; b < blocks; ++b) {
      sc_.set_read(done);
      const std::uint64_t dim = sc_.uint("entity dimension");
      if (dim > 3) sc_.fail(fmt::format("entity dimension {} (expected 0 to 3)", dim));
      sc_.integer("entity tag");
      const std::uint64_t type = sc_.uint("element type");
      const std::size_t nodes_per = gmsh_nodes_per_element(type);
      if (nodes_per == 0) sc_.fail(fmt::format("unknown element type {}", type));
      const std::uint64_t m64 = sc_.uint("number of elements in block");
      if (m64 > n - done) sc_.fail(fmt::format("element blocks hold more than the {} elements declared", n));
      const auto m = static_cast<std::size_t>(m64);
      sc_.check_count(m, "elements in the block", 2 * (1 + nodes_per));
      switch (type) {
        case 4: read_cells(m, done, CellType::Tet, out_.mesh.tets); break;
        case 5: read_cells(m, done, CellType::Hex, out_.mesh.hexes); break;
        case 6: read_cells(m, done, CellType::Prism, out_.mesh.prisms); break;
        case 7: read_cells(m, done, CellType::Pyramid, out_.mesh.pyramids); break;
        default:  // points, lines, faces and higher-order cells: checked, then dropped
          for (std::size_t j = 0; j < m; ++j) {
            sc_.set_read(done + j);
            sc_.uint("element tag");
            for (std::size_t k = 0; k < nodes_per; ++k) node();
          }
      }
      done += m;
    }
    sc_.set_read(done);
    if (done != n) sc_.fail(fmt::format("declares {} elements but its blocks hold {}", n, done));
    sc_.expect("$EndElements");
    sc_.end_section();
  }

  // $PhysicalNames, $Entities, $Periodic, $NodeData... : nothing we keep; skipped to their end.
  void skip(std::string_view section) {
    const std::string end = fmt::format("$End{}", section.substr(1));
    sc_.begin_section(fmt::format("section {}", section), TextScanner::kUncounted);
    for (;;) {
      const std::string_view t = sc_.next();
      if (t.empty()) sc_.fail_eof(end.c_str());
      if (t == end) break;
    }
    sc_.end_section();
  }

  TextScanner sc_;
  VolumeFile out_;
  NodeMap map_;
  bool have_format_ = false;
  bool have_nodes_ = false;
};

template <std::size_t N>
void write_block(detail::TextWriter& w, CellType type, const std::vector<std::array<index_t, N>>& cells,
                 std::size_t& tag) {
  if (cells.empty()) return;
  const CellInfo& info = cell_info(type);
  w.put("3 1 ").uint(info.gmsh_type).put(' ').uint(cells.size()).put('\n');
  for (const auto& c : cells) {
    w.uint(tag++);
    for (std::size_t k = 0; k < N; ++k) w.put(' ').uint(std::uint64_t{c[info.to_gmsh[k]]} + 1);
    w.put('\n');
  }
}

}  // namespace

VolumeFile read_gmsh(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes bytes = detail::read_file_bytes(path, name);
  const std::string_view text = bytes.view();
  return GmshReader(text, name).read();
}

void write_gmsh(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options) {
  detail::check_finite_points(mesh.points, path.string());
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  const std::size_t nv = mesh.points.size();
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  if (nv > 0) {
    lo = hi = mesh.points[0];
    for (const Vec3& p : mesh.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  w.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  // One volume entity holding everything, no physical groups, no bounding surfaces.
  w.put("$Entities\n0 0 0 1\n1 ").point(lo).put(' ').point(hi).put(" 0 0\n$EndEntities\n");
  w.put("$Nodes\n");
  if (nv == 0) {
    w.put("0 0 0 0\n");
  } else {
    w.put("1 ").uint(nv).put(" 1 ").uint(nv).put("\n3 1 0 ").uint(nv).put('\n');
    for (std::size_t i = 1; i <= nv; ++i) w.uint(i).put('\n');
    for (const Vec3& p : mesh.points) w.point(p).put('\n');
  }
  w.put("$EndNodes\n$Elements\n");
  const std::size_t ne = mesh.num_cells();
  std::size_t blocks = 0;
  for (CellType t : kAllCellTypes) blocks += mesh.num_cells(t) > 0;
  w.uint(blocks).put(' ').uint(ne).put(ne ? " 1 " : " 0 ").uint(ne).put('\n');
  std::size_t tag = 1;
  write_block(w, CellType::Hex, mesh.hexes, tag);
  write_block(w, CellType::Prism, mesh.prisms, tag);
  write_block(w, CellType::Pyramid, mesh.pyramids, tag);
  write_block(w, CellType::Tet, mesh.tets, tag);
  w.put("$EndElements\n");
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
