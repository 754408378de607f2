// TetGen .node/.ele pairs. Numbering starts at the first node's id (0 or 1, TetGen's
// "firstnumber"); '#' starts a comment anywhere on a line.
//
// Orientation: TetGen 1.5 (Debian libtet1.5) writes tets with det(p1-p0, p2-p0, p3-p0) > 0,
// measured on its output for a cube (plain and "pq1.2a" refined) and for 500 random points:
// every tet positive. That is hexflow's convention, so tets are copied without permutation.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

using detail::TextScanner;

// Attribute columns beyond this are not a real TetGen file; bounds the record-size arithmetic.
constexpr std::uint64_t kMaxColumns = 1024;

struct TetGenPaths {
  fs::path node, ele;
};

// "mesh", "mesh.node" and "mesh.ele" all name the pair mesh.node + mesh.ele.
TetGenPaths tetgen_paths(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  fs::path base = path;
  if (ext == ".node" || ext == ".ele") base.replace_extension();
  return {fs::path(base.string() + ".node"), fs::path(base.string() + ".ele")};
}

std::uint64_t columns(TextScanner& sc, const char* what) {
  const std::uint64_t n = sc.uint(what);
  if (n > kMaxColumns) sc.fail(fmt::format("declares {} {}: not a TetGen file", n, what));
  return n;
}

// Returns the first node id (TetGen's firstnumber).
std::uint64_t read_nodes(std::string_view text, const std::string& file, std::vector<Vec3>& points) {
  TextScanner sc(text, file, /*hash_comments=*/true);
  if (sc.at_end()) sc.fail_at(1, "file is empty");
  const std::size_t n = sc.declared_count("nodes", 8);
  const std::uint64_t dim = sc.uint("dimension");
  if (dim != 3) sc.fail(fmt::format("dimension {}: only 3D .node files are supported", dim));
  const std::uint64_t nattr = columns(sc, "attributes per node");
  const std::uint64_t nmarker = sc.uint("number of boundary markers");
  if (nmarker > 1) sc.fail(fmt::format("expected 0 or 1 boundary markers, found {}", nmarker));
  sc.check_count(n, "nodes", 2 * (4 + nattr + nmarker));

  points.resize(n);
  std::uint64_t first = 0;
  sc.begin_section("the node list", n);
  for (std::size_t i = 0; i < n; ++i) {
    sc.set_read(i);
    const std::int64_t id = sc.integer("node id");
    if (i == 0) {
      if (id != 0 && id != 1) sc.fail(fmt::format("first node id {}: TetGen numbers nodes from 0 or 1", id));
      first = static_cast<std::uint64_t>(id);
    } else if (id != static_cast<std::int64_t>(first + i)) {
      sc.fail(fmt::format("node id {} out of sequence (expected {})", id, first + i));
    }
    const double x = sc.real("coordinate");
    const double y = sc.real("coordinate");
    const double z = sc.real("coordinate");
    points[i] = Vec3(x, y, z);
    for (std::uint64_t a = 0; a < nattr; ++a) sc.any_real("node attribute");
    if (nmarker) sc.integer("boundary marker");
  }
  sc.end_section();
  return first;
}

void read_elements(std::string_view text, const std::string& file, std::uint64_t first, std::size_t nv,
                   std::vector<Tet>& tets) {
  TextScanner sc(text, file, /*hash_comments=*/true);
  if (sc.at_end()) sc.fail_at(1, "file is empty");
  const std::size_t n = sc.declared_count("tetrahedra", 10);
  const std::uint64_t corners = sc.uint("nodes per tetrahedron");
  if (corners != 4 && corners != 10) sc.fail(fmt::format("expected 4 or 10 nodes per tetrahedron, found {}", corners));
  const std::uint64_t nattr = columns(sc, "attributes per tetrahedron");
  sc.check_count(n, "tetrahedra", 2 * (1 + corners + nattr));

  const std::string expected = fmt::format("{} node indices", corners);
  tets.reserve(n);
  sc.begin_section("the tetrahedron list", n);
  for (std::size_t i = 0; i < n; ++i) {
    sc.set_read(i);
    sc.integer("tetrahedron id");
    Tet& t = tets.emplace_back();
    for (int k = 0; k < 4; ++k) t[k] = sc.index(expected.c_str(), "node index", first, nv);
    // Quadratic tets list their 4 corners first; the edge midpoints are checked, then dropped.
    for (std::uint64_t k = 4; k < corners; ++k) sc.index(expected.c_str(), "node index", first, nv);
    for (std::uint64_t a = 0; a < nattr; ++a) sc.any_real("tetrahedron attribute");
  }
  sc.end_section();
}

}  // namespace

VolumeFile read_tetgen(const fs::path& path) {
  const TetGenPaths p = tetgen_paths(path);
  VolumeFile out;
  const std::string node_name = p.node.string();
  const std::string ele_name = p.ele.string();
  std::uint64_t first;
  {
    const detail::FileBytes bytes = detail::read_text_file(p.node, node_name);
    const std::string_view text = bytes.view();
    first = read_nodes(text, node_name, out.mesh.points);
  }
  const detail::FileBytes bytes = detail::read_text_file(p.ele, ele_name);
  const std::string_view text = bytes.view();
  read_elements(text, ele_name, first, out.mesh.points.size(), out.mesh.tets);
  return out;
}

void write_tetgen(const fs::path& path, const HexDomMesh& mesh, const WriteOptions& options) {
  const TetGenPaths p = tetgen_paths(path);
  if (!mesh.hexes.empty() || !mesh.prisms.empty() || !mesh.pyramids.empty())
    throw GeometryError(fmt::format("{}: TetGen files hold tetrahedra only; this mesh has {} hexahedra, {} prisms, {} pyramids",
                                    p.ele.string(), mesh.hexes.size(), mesh.prisms.size(), mesh.pyramids.size()));
  detail::check_finite_points(mesh.points, p.node.string());
  // Both files are opened before either is written, so an existing .ele stops us before the
  // .node is touched.
  AtomicFile node_file(p.node, options.overwrite);
  AtomicFile ele_file(p.ele, options.overwrite);
  {
    detail::TextWriter w(node_file);
    w.uint(mesh.points.size()).put("  3  0  0\n");
    for (std::size_t i = 0; i < mesh.points.size(); ++i) w.uint(i).put(' ').point(mesh.points[i]).put('\n');
    w.flush();
  }
  {
    detail::TextWriter w(ele_file);
    w.uint(mesh.tets.size()).put("  4  0\n");
    for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
      const Tet& t = mesh.tets[i];
      w.uint(i).put(' ').uint(t[0]).put(' ').uint(t[1]).put(' ').uint(t[2]).put(' ').uint(t[3]).put('\n');
    }
    w.flush();
  }
  node_file.commit();
  ele_file.commit();
}

}  // namespace hexflow::io
