#include "fuzz_support.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace hexflow::fuzz {

namespace {

// One folder per process: libFuzzer's -jobs/-workers run several at once.
struct Scratch {
  std::filesystem::path dir;
  Scratch() {
    dir = std::filesystem::temp_directory_path() / ("hexflow-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

Scratch& scratch() {
  static Scratch s;
  return s;
}

bool finite(const Vec3& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

template <class Cells>
void check_cells(const Cells& cells, std::size_t n) {
  for (const auto& c : cells)
    for (const index_t v : c) require(v < n, "a cell vertex out of range");
}

}  // namespace

std::filesystem::path scratch_file(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = scratch().dir / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  require(static_cast<bool>(out), "cannot write the scratch file");
  return p;
}

void require(bool cond, const char* what) {
  if (cond) return;
  std::fprintf(stderr, "hexflow fuzz: %s\n", what);
  std::abort();
}

void report_internal_error(const char* what) {
  std::fprintf(stderr, "hexflow fuzz: internal error: %s\n", what);
  std::abort();
}

void check_read(const io::VolumeFile& file) {
  const HexDomMesh& m = file.mesh;
  const std::size_t n = m.points.size();
  for (const Vec3& p : m.points) require(finite(p), "a non-finite coordinate was accepted");
  check_cells(m.tets, n);
  check_cells(m.hexes, n);
  check_cells(m.prisms, n);
  check_cells(m.pyramids, n);
  check_cells(file.features.triangles, n);
  check_cells(file.features.edges, n);
  for (const index_t r : file.features.ridges) require(r < file.features.edges.size(), "a ridge out of range");
  for (const VertId c : file.features.corners) require(c < n, "a corner out of range");
}

void check_read(const TriSurface& s) {
  for (const Vec3& p : s.points) require(finite(p), "a non-finite coordinate was accepted");
  check_cells(s.tris, s.points.size());
}

}  // namespace hexflow::fuzz
