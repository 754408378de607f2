// The pipeline's tet input: the Morton renumbering it applies (for cache-friendly stages) keeps
// the mesh, and keeps the errors and the per-vertex inputs in the file's numbering.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <random>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/hexdom_mesh.h"
#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/engine/spatial_order.h"
#include "hexflow/graph/size_field.h"
#include "hexflow/graph/tet_input.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

// A grid with its vertices and tets shuffled, as meshers number them.
TetMesh shuffled_grid(unsigned seed) {
  TetMesh g = datasets::make_structured_grid(6, 5, 4, 0.25);
  std::mt19937 rng(seed);
  std::vector<index_t> perm(g.points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  TetMesh s;
  s.points.resize(g.points.size());
  for (std::size_t v = 0; v < perm.size(); ++v) s.points[perm[v]] = g.points[v];
  s.tets = g.tets;
  for (Tet& t : s.tets)
    for (index_t& v : t) v = perm[v];
  std::shuffle(s.tets.begin(), s.tets.end(), rng);
  return s;
}

graph::TetInput load(const std::filesystem::path& file, bool renumber) {
  graph::TetInputOptions o;
  o.renumber = renumber;
  return graph::load_tet_input(file, o);
}

std::string error_of(const std::filesystem::path& file, bool renumber) {
  try {
    load(file, renumber);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TetInput, RenumberedMeshIsTheFileMeshAlongAMortonCurve) {
  test::TempDir dir;
  const TetMesh file = shuffled_grid(1);
  io::write_volume(dir / "m.mesh", to_hexdom(file), {});
  const graph::TetInput in = load(dir / "m.mesh", true);
  const TetMesh& m = in.mesh;
  ASSERT_EQ(m.points.size(), file.points.size());
  ASSERT_EQ(m.tets.size(), file.tets.size());
  ASSERT_EQ(in.file_vertex.size(), m.points.size());
  std::vector<index_t> seen(in.file_vertex.begin(), in.file_vertex.end());
  std::sort(seen.begin(), seen.end());
  for (std::size_t v = 0; v < seen.size(); ++v) ASSERT_EQ(seen[v], v);
  for (std::size_t v = 0; v < m.points.size(); ++v) ASSERT_EQ(m.points[v], file.points[in.file_vertex[v]]);
  // Vertices in Morton order of the box.
  const MortonCoder code(bounding_box(m.points));
  for (std::size_t v = 1; v < m.points.size(); ++v) ASSERT_LE(code(m.points[v - 1]), code(m.points[v])) << v;
  // The same tets, corner order (so orientation) kept.
  auto in_file_numbers = [&](Tet t) {
    for (index_t& v : t) v = in.file_vertex[v];
    return t;
  };
  std::vector<Tet> a, b = file.tets;
  for (const Tet& t : m.tets) a.push_back(in_file_numbers(t));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
  // The adjacency handed on is the renumbered mesh's.
  const TetAdjacency adj = build_tet_adjacency(m);
  EXPECT_EQ(in.adjacency.opposite, adj.opposite);
  // Without renumbering the file's numbering stays.
  const graph::TetInput plain = load(dir / "m.mesh", false);
  EXPECT_TRUE(plain.file_vertex.empty());
  EXPECT_EQ(plain.mesh.points, file.points);
  EXPECT_EQ(plain.mesh.tets, file.tets);
}

TEST(TetInput, RenumberingDoesNotDependOnThreadCount) {
  test::TempDir dir;
  io::write_volume(dir / "m.mesh", to_hexdom(shuffled_grid(2)), {});
  auto at = [&](int threads) {
    oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return load(dir / "m.mesh", true);
  };
  const graph::TetInput one = at(1), many = at(4);
  EXPECT_EQ(one.mesh.points, many.mesh.points);
  EXPECT_EQ(one.mesh.tets, many.mesh.tets);
  EXPECT_EQ(one.file_vertex, many.file_vertex);
}

// Two inverted tets, the file's first one late on the Morton curve: the error names the file's
// first, as without renumbering; the same for a flat tet.
TEST(TetInput, RenumberedErrorsNameTheFilesTets) {
  test::TempDir dir;
  TetMesh m = datasets::make_structured_grid(6, 5, 4, 0.25);
  std::reverse(m.tets.begin(), m.tets.end());  // the file's first tets are the far corner's
  TetMesh inverted = m;
  for (std::size_t t : {std::size_t{3}, inverted.tets.size() - 2}) std::swap(inverted.tets[t][2], inverted.tets[t][3]);
  io::write_volume(dir / "inv.mesh", to_hexdom(inverted), {});
  const std::string plain = error_of(dir / "inv.mesh", false);
  EXPECT_NE(plain.find("tetrahedron 3:"), std::string::npos) << plain;
  EXPECT_EQ(error_of(dir / "inv.mesh", true), plain);
  // (The renumbered mesh's own first inverted tet is another one: the file's numbering is kept
  // on purpose.)
  TetMesh renumbered = renumber_along_morton(inverted).mesh;
  std::string own;
  try {
    graph::validate_tet_mesh(renumbered, "inv.mesh");
  } catch (const InputError& e) {
    own = e.what();
  }
  EXPECT_EQ(own.find("tetrahedron 3:"), std::string::npos) << own;
  EXPECT_NE(own.find("inverted"), std::string::npos) << own;

  TetMesh flat = m;
  const Tet far = flat.tets[5], near = flat.tets[flat.tets.size() - 1];
  flat.tets[5] = {far[0], far[1], far[2], far[0]};
  flat.tets[flat.tets.size() - 1] = {near[0], near[1], near[2], near[1]};
  io::write_volume(dir / "flat.mesh", to_hexdom(flat), {});
  const std::string flat_plain = error_of(dir / "flat.mesh", false);
  EXPECT_NE(flat_plain.find("tetrahedron 5:"), std::string::npos) << flat_plain;
  EXPECT_EQ(error_of(dir / "flat.mesh", true), flat_plain);
}

// A size file lists the file's vertices; the renumbered mesh gets each vertex's own size.
TEST(TetInput, SizeFileFollowsTheRenumbering) {
  test::TempDir dir;
  const TetMesh file = shuffled_grid(3);
  io::write_volume(dir / "m.mesh", to_hexdom(file), {});
  auto size_at = [](const Vec3& p) { return 0.1 + p.x() + 2 * p.y() + 4 * p.z(); };
  {
    std::ofstream sizes(dir / "sizes.txt");
    sizes.precision(17);
    for (const Vec3& p : file.points) sizes << size_at(p) << "\n";
  }
  const graph::TetInput in = load(dir / "m.mesh", true);
  const std::vector<double> h = graph::evaluate_size_field((dir / "sizes.txt").string(), in.mesh, in.file_vertex);
  ASSERT_EQ(h.size(), in.mesh.points.size());
  for (std::size_t v = 0; v < h.size(); ++v) ASSERT_DOUBLE_EQ(h[v], size_at(in.mesh.points[v])) << v;
}

}  // namespace
}  // namespace hexflow
