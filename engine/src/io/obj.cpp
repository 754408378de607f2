// Wavefront OBJ, geometry only: "v x y z" and "f" polygons (v, v/vt, v/vt/vn, v//vn corners,
// negative indices counted back from the last vertex read). Everything else is ignored.
#include <fmt/format.h>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

using detail::TextScanner;

// Vertex lines in the whole file, so that faces may use absolute indices of vertices that are
// defined further down (legal OBJ) and still be checked where they appear.
// The blanks are the scanner's (text_scanner.h), so both see the same vertex lines.
std::size_t count_vertex_lines(std::string_view text) {
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  std::size_t n = 0;
  std::size_t p = 0;
  while (p < text.size()) {
    while (p < text.size() && blank(text[p])) ++p;
    if (p + 1 < text.size() && text[p] == 'v' && blank(text[p + 1])) ++n;
    const std::size_t nl = text.find('\n', p);
    if (nl == std::string_view::npos) break;
    p = nl + 1;
  }
  return n;
}

double real_on_line(TextScanner& sc) {
  const std::string_view t = sc.next_on_line();
  if (t.empty()) sc.fail("vertex with fewer than 3 coordinates");
  double v;
  if (!detail::parse_double(t, v)) sc.fail(fmt::format("expected coordinate, found '{}'", detail::quote_token(t)));
  if (!std::isfinite(v)) sc.fail(fmt::format("non-finite coordinate '{}'", detail::quote_token(t)));
  return v;
}

// The vertex of one face corner "i", "i/t", "i/t/n" or "i//n", 0-based.
index_t corner_vertex(TextScanner& sc, std::string_view corner, std::size_t read_so_far, std::size_t total) {
  const std::string_view v = corner.substr(0, corner.find('/'));
  std::int64_t i;
  if (!detail::parse_int(v, i)) sc.fail(fmt::format("expected vertex index, found '{}'", detail::quote_token(corner)));
  if (i == 0) sc.fail("vertex index 0 (OBJ indices start at 1)");
  if (i > 0) {
    if (static_cast<std::uint64_t>(i) > total) sc.out_of_range("vertex index", static_cast<std::uint64_t>(i), 1, total);
    return static_cast<index_t>(i - 1);
  }
  // Relative: -1 is the last vertex read so far.
  if (static_cast<std::uint64_t>(-(i + 1)) >= read_so_far)
    sc.fail(fmt::format("relative vertex index {} with only {} vertices before it", i, read_so_far));
  return static_cast<index_t>(static_cast<std::int64_t>(read_so_far) + i);
}

}  // namespace

TriSurface read_obj(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes bytes = detail::read_text_file(path, name);
  std::string_view text = bytes.view();
  // A UTF-8 byte order mark (some Windows exporters write one) would hide the first statement.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  TextScanner sc(text, name, /*hash_comments=*/true);
  if (sc.at_end()) sc.fail_at(1, "file is empty");
  const std::size_t total = count_vertex_lines(text);
  if (total > kMaxEntities) sc.fail_at(1, fmt::format("{} vertices: more than the {} hexflow supports", total, kMaxEntities));
  TriSurface s;
  s.points.reserve(total);
  std::vector<index_t> poly;
  for (;;) {
    const std::string_view t = sc.next();
    if (t.empty()) break;
    if (t == "v") {
      const double x = real_on_line(sc);
      const double y = real_on_line(sc);
      const double z = real_on_line(sc);
      s.points.emplace_back(x, y, z);
      sc.skip_line();  // an optional w or vertex colour
    } else if (t == "f") {
      poly.clear();
      for (std::string_view c = sc.next_on_line(); !c.empty(); c = sc.next_on_line())
        poly.push_back(corner_vertex(sc, c, s.points.size(), total));
      if (poly.size() < 3) sc.fail(fmt::format("face with {} vertices (needs at least 3)", poly.size()));
      if (s.tris.size() + poly.size() - 2 > kMaxEntities)
        sc.fail(fmt::format("more than {} triangles", kMaxEntities));
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) s.tris.push_back({poly[0], poly[k], poly[k + 1]});
    } else {
      sc.skip_line();  // vt, vn, g, o, s, usemtl, mtllib, l, p, ...
    }
  }
  return s;
}

void write_obj(const fs::path& path, const TriSurface& surface, const WriteOptions& options) {
  detail::check_finite_points(surface.points, path.string());
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  for (const Vec3& p : surface.points) w.put("v ").point(p).put('\n');
  for (const Tri& t : surface.tris)
    w.put("f ").uint(std::uint64_t{t[0]} + 1).put(' ').uint(std::uint64_t{t[1]} + 1).put(' ').uint(std::uint64_t{t[2]} + 1).put('\n');
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
