// hexflow-bench-jittered: a stand-in for a large T' without running stages 1-2. TetGen's
// Delaunay tetrahedralization of an n x n x n lattice whose points are moved by up to
// +-jitter spacings (PGP's point sets are lattices warped by the field, and T' is their
// Delaunay mesh), written as Medit for `hexflow recombine`. n = 114, jitter 0.1: ~10.3 M tets.
#include <tetgen.h>  // TETLIBRARY comes from the TetGen::TetGen target

#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <random>
#include <string>

#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/tet_mesh.h"

namespace {
using namespace hexflow;

int usage() {
  fmt::print(stderr, "usage: hexflow-bench-jittered N JITTER OUT.mesh [--force]\n"
                     "  N points per side (N^3 points, about 7 N^3 tets), JITTER in [0, 0.5) lattice spacings\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4 && !(argc == 5 && std::string(argv[4]) == "--force")) return usage();
  char* end = nullptr;
  const long n = std::strtol(argv[1], &end, 10);
  if (*end != '\0' || n < 2 || n > 400) return usage();
  const double jitter = std::strtod(argv[2], &end);
  if (*end != '\0' || !(jitter >= 0 && jitter < 0.5)) return usage();
  try {
    tetgenio in, out;
    in.numberofpoints = static_cast<int>(n * n * n);
    in.pointlist = new REAL[3 * static_cast<std::size_t>(in.numberofpoints)];
    std::mt19937 rng(7);  // fixed: the same file every time
    std::uniform_real_distribution<double> u(-jitter, jitter);
    std::size_t k = 0;
    for (long z = 0; z < n; ++z)
      for (long y = 0; y < n; ++y)
        for (long x = 0; x < n; ++x) {
          in.pointlist[k++] = static_cast<double>(x) + u(rng);
          in.pointlist[k++] = static_cast<double>(y) + u(rng);
          in.pointlist[k++] = static_cast<double>(z) + u(rng);
        }
    char switches[] = "Q";  // Delaunay only: no refinement, no Steiner points
    tetrahedralize(switches, &in, &out);
    TetMesh mesh;
    for (int i = 0; i < out.numberofpoints; ++i)
      mesh.points.emplace_back(out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]);
    for (int i = 0; i < out.numberoftetrahedra; ++i) {
      const int* t = out.tetrahedronlist + 4 * i;
      mesh.tets.push_back({static_cast<index_t>(t[0]), static_cast<index_t>(t[1]), static_cast<index_t>(t[2]), static_cast<index_t>(t[3])});
    }
    orient_tets_positive(mesh);
    HexDomMesh hd;
    hd.points = std::move(mesh.points);
    hd.tets = std::move(mesh.tets);
    io::write_medit(argv[3], hd, {.overwrite = argc == 5});
    fmt::print("{}: {} points, {} tets\n", argv[3], hd.points.size(), hd.tets.size());
  } catch (const std::exception& e) {
    fmt::print(stderr, "hexflow-bench-jittered: {}\n", e.what());
    return 1;
  }
  return 0;
}
