// Object File Format (Geomview OFF): "OFF", counts "nV nF nE", one vertex per line, then one
// face per line "k i0 ... ik-1" (0-based). Extra values on a line (colours of COFF, normals of
// NOFF) are ignored; polygons are fanned into triangles.
#include <fmt/format.h>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

// OFF, COFF, NOFF, CNOFF, STOFF... all start with 3 coordinates per vertex line; 4OFF and
// nOFF (other dimensions) do not.
bool is_3d_off_header(std::string_view t) {
  if (!t.ends_with("OFF")) return false;
  const std::string_view prefix = t.substr(0, t.size() - 3);
  return prefix.find_first_not_of("STCN") == std::string_view::npos;
}

}  // namespace

TriSurface read_off(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes bytes = detail::read_text_file(path, name);
  const std::string_view text = bytes.view();
  detail::TextScanner sc(text, name, /*hash_comments=*/true);
  if (sc.at_end()) sc.fail_at(1, "file is empty");
  std::string_view t = sc.next();
  if (!is_3d_off_header(t)) {
    if (t.ends_with("OFF")) sc.fail(fmt::format("'{}' files are not supported (expected 3D OFF)", detail::quote_token(t)));
    sc.fail(fmt::format("not an OFF file: expected 'OFF', found '{}'", detail::quote_token(t)));
  }
  if (sc.peek_on_line() == "BINARY") sc.fail("binary OFF files are not supported");
  // The counts may follow "OFF" on its line or come on the next one; the edge count is optional.
  const std::size_t nv = sc.declared_count("vertices", 6);
  const std::size_t nf = sc.declared_count("faces", 8);
  sc.next_on_line();  // the edge count, if present: OFF readers ignore it
  TriSurface s;
  s.points.resize(nv);
  sc.begin_section("the vertex list", nv);
  for (std::size_t i = 0; i < nv; ++i) {
    sc.set_read(i);
    const double x = sc.real("coordinate");
    const double y = sc.real("coordinate");
    const double z = sc.real("coordinate");
    s.points[i] = Vec3(x, y, z);
    sc.skip_line();
  }
  sc.end_section();
  s.tris.reserve(nf);
  sc.begin_section("the face list", nf);
  for (std::size_t i = 0; i < nf; ++i) {
    sc.set_read(i);
    const std::uint64_t k = sc.uint("number of face vertices");
    if (k < 3) sc.fail(fmt::format("face with {} vertices (needs at least 3)", k));
    sc.check_count(k, "face vertices", 2);
    if (s.tris.size() + (k - 2) > kMaxEntities) sc.fail(fmt::format("more than {} triangles", kMaxEntities));
    const index_t v0 = sc.index("vertex index", "vertex index", 0, nv);
    index_t prev = sc.index("vertex index", "vertex index", 0, nv);
    for (std::uint64_t j = 2; j < k; ++j) {
      const index_t v = sc.index("vertex index", "vertex index", 0, nv);
      s.tris.push_back({v0, prev, v});
      prev = v;
    }
    sc.skip_line();  // an optional face colour
  }
  sc.end_section();
  // More records than the header declares (a second shell left out of the count, say) would be
  // a part of the solid dropped without a word.
  if (!sc.at_end()) {
    sc.next();
    sc.fail(fmt::format("data after the {} faces the header declares (is its face count too small?)", nf));
  }
  return s;
}

void write_off(const fs::path& path, const TriSurface& surface, const WriteOptions& options) {
  detail::check_finite_points(surface.points, path.string());
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  w.put("OFF\n").uint(surface.points.size()).put(' ').uint(surface.tris.size()).put(" 0\n");
  for (const Vec3& p : surface.points) w.point(p).put('\n');
  for (const Tri& t : surface.tris) w.put("3 ").uint(t[0]).put(' ').uint(t[1]).put(' ').uint(t[2]).put('\n');
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
