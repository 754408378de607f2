// STL, ASCII or binary. Binary is recognised by its exact size (84 + 50 n bytes, n at byte
// 80), which also catches binary files whose header happens to start with "solid". Corners
// are merged into vertices by exact coordinates, numbered by first occurrence.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cfloat>
#include <cstring>
#include <unordered_map>

#include "io/detail/text_scanner.h"
#include "io/detail/text_writer.h"
#include "hexflow/engine/io/mesh_io.h"

namespace hexflow::io {

namespace {

constexpr std::size_t kHeader = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kRecord = 50;  // normal, 3 corners (12 floats), uint16 attribute

std::uint32_t load_le32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
}

void store_le32(char* p, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) p[k] = static_cast<char>((v >> (8 * k)) & 0xffu);
}

// Exact-coordinate vertex merging; -0 and +0 are the same point.
class VertexMerger {
 public:
  explicit VertexMerger(std::size_t expected) { ids_.reserve(expected); }
  index_t add(const Vec3& p, TriSurface& s) {
    const Key key{std::bit_cast<std::uint64_t>(p.x() + 0.0), std::bit_cast<std::uint64_t>(p.y() + 0.0),
                  std::bit_cast<std::uint64_t>(p.z() + 0.0)};
    const auto [it, inserted] = ids_.try_emplace(key, static_cast<index_t>(s.points.size()));
    if (inserted) s.points.push_back(p);
    return it->second;
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = k[0] * 0x9E3779B97F4A7C15ull;
      h = (h ^ (h >> 29) ^ k[1]) * 0xBF58476D1CE4E5B9ull;
      h = (h ^ (h >> 32) ^ k[2]) * 0x94D049BB133111EBull;
      return static_cast<std::size_t>(h ^ (h >> 31));
    }
  };
  std::unordered_map<Key, index_t, Hash> ids_;
};

TriSurface read_binary(std::string_view bytes, const std::string& file, std::size_t n) {
  if (n > kMaxEntities)
    throw InputError(file, FileLocation::byte(80), fmt::format("declares {} triangles: more than the {} hexflow supports", n, kMaxEntities));
  TriSurface s;
  s.tris.resize(n);
  VertexMerger merge(n / 2 + 16);  // closed surfaces have about half as many vertices as triangles
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t rec = kHeader + kRecord * i;
    for (int c = 0; c < 3; ++c) {
      double xyz[3];
      for (int k = 0; k < 3; ++k) {
        const std::size_t at = rec + 12 + 12 * static_cast<std::size_t>(c) + 4 * static_cast<std::size_t>(k);
        const float f = std::bit_cast<float>(load_le32(bytes.data() + at));
        if (!std::isfinite(f))
          throw InputError(file, FileLocation::byte(at), fmt::format("non-finite coordinate '{}' in triangle {}", f, i));
        xyz[k] = f;
      }
      s.tris[i][c] = merge.add(Vec3(xyz[0], xyz[1], xyz[2]), s);
    }
  }
  return s;
}

bool keyword_is(std::string_view t, std::string_view word) {  // case-insensitive: "FACET" exists
  if (t.size() != word.size()) return false;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(t[i])) != word[i]) return false;
  return true;
}

void expect_keyword(detail::TextScanner& sc, std::string_view word) {
  const std::string_view t = sc.next();
  if (keyword_is(t, word)) return;
  if (t.empty()) sc.fail_eof(fmt::format("'{}'", word).c_str());
  sc.fail(fmt::format("expected '{}', found '{}'", word, detail::quote_token(t)));
}

TriSurface read_ascii(std::string_view text, const std::string& file) {
  detail::TextScanner sc(text, file, /*hash_comments=*/false);
  TriSurface s;
  VertexMerger merge(text.size() / 200);  // ~250 bytes per ASCII facet
  while (!sc.at_end()) {
    expect_keyword(sc, "solid");
    sc.skip_line();  // the solid's name
    for (;;) {
      const std::string_view t = sc.next();
      if (t.empty()) sc.fail_eof("'endsolid'");
      if (keyword_is(t, "endsolid")) {
        sc.skip_line();
        break;
      }
      if (!keyword_is(t, "facet")) sc.fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", detail::quote_token(t)));
      expect_keyword(sc, "normal");
      for (int k = 0; k < 3; ++k) sc.any_real("normal component");  // recomputed by users; often junk
      expect_keyword(sc, "outer");
      expect_keyword(sc, "loop");
      Tri tri;
      for (int c = 0; c < 3; ++c) {
        expect_keyword(sc, "vertex");
        const double x = sc.real("coordinate");
        const double y = sc.real("coordinate");
        const double z = sc.real("coordinate");
        tri[c] = merge.add(Vec3(x, y, z), s);
      }
      expect_keyword(sc, "endloop");
      expect_keyword(sc, "endfacet");
      if (s.tris.size() >= kMaxEntities) sc.fail(fmt::format("more than {} triangles", kMaxEntities));
      s.tris.push_back(tri);
    }
  }
  return s;
}

bool starts_with_solid(std::string_view bytes) {
  const std::size_t p = bytes.find_first_not_of(" \t\r\n");
  return p != std::string_view::npos && keyword_is(bytes.substr(p, 5), "solid");
}

}  // namespace

TriSurface read_stl(const fs::path& path) {
  const std::string name = path.string();
  const detail::FileBytes file_bytes = detail::read_file_bytes(path, name);
  const std::string_view bytes = file_bytes.view();
  if (bytes.empty()) throw InputError(name, FileLocation::byte(0), "file is empty");
  // An ASCII file may begin with a UTF-8 byte order mark (a binary one is told by its size first).
  std::string_view text = bytes;
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  if (bytes.size() >= kHeader) {
    const std::uint64_t n = load_le32(bytes.data() + 80);
    if (kHeader + kRecord * n == bytes.size()) return read_binary(bytes, name, static_cast<std::size_t>(n));
    // A NUL byte near the start means binary, even if the header says "solid".
    const bool looks_binary = std::memchr(bytes.data(), '\0', std::min<std::size_t>(bytes.size(), 512)) != nullptr;
    if (looks_binary)
      throw InputError(name, FileLocation::byte(80),
                       fmt::format("binary STL declares {} triangles ({} bytes) but the file has {} bytes", n,
                                   kHeader + kRecord * n, bytes.size()));
    if (!starts_with_solid(text))
      throw InputError(name, FileLocation::byte(0),
                       "not an STL file: text without a 'solid' header, and its size is no binary STL's");
  } else if (!starts_with_solid(text)) {
    throw InputError(name, FileLocation::byte(0),
                     fmt::format("not an STL file: {} bytes is too short for binary STL and there is no 'solid' header",
                                 bytes.size()));
  }
  return read_ascii(text, name);
}

namespace {
// Two used vertices that differ as doubles and round to the same 32-bit point (the first pair
// in rounded-position order), or {kInvalid, kInvalid}. STL stores each triangle's corners as
// floats, and readers weld equal ones: such a pair is merged, the surface changed.
std::array<index_t, 2> vertices_merged_by_floats(const TriSurface& surface) {
  std::vector<std::uint8_t> used(surface.points.size(), 0);
  for (const Tri& t : surface.tris)
    for (index_t v : t)
      if (v < used.size()) used[v] = 1;
  std::vector<std::pair<std::array<float, 3>, index_t>> rounded;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) {
      const Vec3& p = surface.points[v];
      rounded.push_back({{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())}, static_cast<index_t>(v)});
    }
  std::sort(rounded.begin(), rounded.end());
  for (std::size_t k = 1; k < rounded.size(); ++k)
    if (rounded[k].first == rounded[k - 1].first &&
        surface.points[rounded[k].second] != surface.points[rounded[k - 1].second])
      return {rounded[k - 1].second, rounded[k].second};
  return {kInvalid, kInvalid};
}
}  // namespace

void write_stl(const fs::path& path, const TriSurface& surface, const WriteOptions& options) {
  detail::check_finite_points(surface.points, path.string());
  for (std::size_t i = 0; i < surface.points.size(); ++i)
    if (surface.points[i].cwiseAbs().maxCoeff() > FLT_MAX)
      throw GeometryError(fmt::format("{}: vertex {} does not fit in STL's 32-bit floats; not written", path.string(), i));
  if (surface.tris.size() > 0xffffffffu)
    throw GeometryError(fmt::format("{}: {} triangles do not fit in binary STL", path.string(), surface.tris.size()));
  if (const auto [a, b] = vertices_merged_by_floats(surface); a != kInvalid)
    throw GeometryError(fmt::format("{}: vertices {} and {} round to the same point in STL's 32-bit floats (the "
                                    "surface would change); not written (.off and .obj keep doubles)",
                                    path.string(), a, b));
  AtomicFile file(path, options.overwrite);
  detail::TextWriter w(file);
  char header[kHeader];
  std::memset(header, ' ', 80);
  std::memcpy(header, "hexflow binary STL", 18);  // never "solid...", which suggests ASCII
  store_le32(header + 80, static_cast<std::uint32_t>(surface.tris.size()));
  w.put(std::string_view(header, kHeader));
  char rec[kRecord];
  auto put_vec = [&](char* at, const Vec3& v) {
    for (int k = 0; k < 3; ++k) store_le32(at + 4 * k, std::bit_cast<std::uint32_t>(static_cast<float>(v[k])));
  };
  for (const Tri& t : surface.tris) {
    const Vec3& a = surface.points[t[0]];
    const Vec3& b = surface.points[t[1]];
    const Vec3& c = surface.points[t[2]];
    Vec3 nrm = (b - a).cross(c - a);
    const double len = nrm.norm();
    nrm = len > 0 && std::isfinite(len) ? Vec3(nrm / len) : Vec3::Zero();
    put_vec(rec, nrm);
    put_vec(rec + 12, a);
    put_vec(rec + 24, b);
    put_vec(rec + 36, c);
    rec[48] = rec[49] = 0;
    w.put(std::string_view(rec, kRecord));
  }
  w.flush();
  file.commit();
}

}  // namespace hexflow::io
