// hexflow-bench-core: the foundation's memory target. Writes a structured Kuhn grid of about
// --tets tetrahedra as Medit, then loads it, builds the facet adjacency and extracts the
// boundary, printing the time of each step and the peak resident memory.
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/info.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/surface_mesh.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/resources.h"

namespace {
using namespace hexflow;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int usage() {
  fmt::print(stderr,
             "usage: hexflow-bench-core gen FILE.mesh [--tets N (default 6000000)] [--threads N]\n"
             "       hexflow-bench-core load FILE.mesh [--threads N]\n"
             "gen writes a Kuhn grid; load reads it, builds the adjacency, extracts the boundary and reports\n"
             "times and the peak memory of that process alone.\n");
  return 2;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string mode = argv[1];
  const std::filesystem::path file = argv[2];
  double tets = 6e6;
  int threads = 0;
  for (int i = 3; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--tets") && has) tets = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads") && has) threads = std::atoi(argv[++i]);
    else return usage();
  }
  if (!(tets >= 6) || (mode != "gen" && mode != "load")) return usage();
  std::unique_ptr<oneapi::tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<oneapi::tbb::global_control>(oneapi::tbb::global_control::max_allowed_parallelism, threads);
  fmt::print("threads: {}\n", threads > 0 ? threads : oneapi::tbb::info::default_concurrency());

  if (mode == "gen") {
    const auto n = static_cast<index_t>(std::lround(std::cbrt(tets / 6)));
    const auto t = Clock::now();
    const TetMesh g = datasets::make_structured_grid(n, n, n);
    io::write_medit(file, to_hexdom(g), io::WriteOptions{true});
    fmt::print("generate + write {}^3 Kuhn grid: {} tets, {:.1f} MB, {:.2f} s\n", n, g.tets.size(),
               double(std::filesystem::file_size(file)) / 1e6, since(t));
    return 0;
  }

  auto t = Clock::now();
  const TetMesh m = to_tet_mesh(io::read_medit(file).mesh);
  const double t_read = since(t);
  t = Clock::now();
  const TetAdjacency adj = build_tet_adjacency(m);
  const double t_adj = since(t);
  t = Clock::now();
  const BoundarySurface b = extract_boundary(m, adj);
  const double t_bnd = since(t);
  const SurfaceCheck c = check_surface(b.surface);

  fmt::print("tets: {}  vertices: {}  border triangles: {}  closed: {}\n", m.tets.size(), m.points.size(),
             b.surface.tris.size(), c.closed() && c.manifold() ? "yes" : "no");
  fmt::print("read {:.2f} s, adjacency {:.2f} s, boundary {:.2f} s\n", t_read, t_adj, t_bnd);
  fmt::print("tets + adjacency: {:.1f} bytes/tet\n",
             double(m.tets.size() * sizeof(Tet) + adj.opposite.size() * sizeof(FacetId)) / double(m.tets.size()));
  fmt::print("peak RSS: {:.2f} GiB\n", double(peak_rss_bytes()) / double(1 << 30));
  return c.closed() && c.manifold() ? 0 : 1;
}
