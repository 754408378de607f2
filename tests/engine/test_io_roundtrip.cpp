// Every writer followed by its reader gives back the same mesh: points bit for bit, cells in
// the same order with the same vertex order. Also the readers' tolerated variants.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

using io::WriteOptions;
using test::TempDir;

// Awkward doubles: shortest round-trip output must reproduce each one exactly.
Vec3 jiggle(const Vec3& p, std::size_t i) {
  const double d = static_cast<double>(i);
  return p + Vec3(std::sqrt(2.0) * 1e-3 * d, 1.0 / (3.0 + d), std::ldexp(1.0, -40) * d);
}

// Two hexes, then a prism, a pyramid and the 6 tets of a cube, each on its own points.
HexDomMesh mixed_mesh() {
  HexDomMesh m = datasets::make_hex_grid(2, 1, 1);
  auto add = [&](const Vec3& p) {
    m.points.push_back(p);
    return static_cast<index_t>(m.points.size() - 1);
  };
  const Vec3 a(5, 0, 0);
  m.prisms.push_back({add(a + Vec3(0, 0, 0)), add(a + Vec3(0, 1, 0)), add(a + Vec3(1, 0, 0)), add(a + Vec3(0, 0, 1)),
                      add(a + Vec3(0, 1, 1)), add(a + Vec3(1, 0, 1))});
  const Vec3 b(8, 0, 0);
  m.pyramids.push_back({add(b), add(b + Vec3(1, 0, 0)), add(b + Vec3(1, 1, 0)), add(b + Vec3(0, 1, 0)),
                        add(b + Vec3(0.5, 0.5, 1))});
  const TetMesh cube = datasets::make_structured_grid(1, 1, 1, 1.0, Vec3(11, 0, 0));
  const auto base = static_cast<index_t>(m.points.size());
  for (const Vec3& p : cube.points) m.points.push_back(p);
  for (const Tet& t : cube.tets) m.tets.push_back({t[0] + base, t[1] + base, t[2] + base, t[3] + base});
  for (std::size_t i = 0; i < m.points.size(); ++i) m.points[i] = jiggle(m.points[i], i);
  m.points[0] = Vec3(-0.0, 1e-300, 123456789.123456789);  // signed zero, tiny and long values
  return m;
}

void expect_same_points(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[i][k]), std::bit_cast<std::uint64_t>(b[i][k])) << "point " << i;
}

void expect_same_mesh(const HexDomMesh& a, const HexDomMesh& b) {
  expect_same_points(a.points, b.points);
  EXPECT_EQ(a.hexes, b.hexes);
  EXPECT_EQ(a.prisms, b.prisms);
  EXPECT_EQ(a.pyramids, b.pyramids);
  EXPECT_EQ(a.tets, b.tets);
}

TEST(IoRoundTrip, Medit) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  io::write_medit(dir / "m.mesh", m, {});
  expect_same_mesh(m, io::read_medit(dir / "m.mesh").mesh);
}

TEST(IoRoundTrip, Gmsh) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  io::write_gmsh(dir / "m.msh", m, {});
  expect_same_mesh(m, io::read_gmsh(dir / "m.msh").mesh);
}

TEST(IoRoundTrip, Vtu) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  io::VtuFields fields;
  fields.point_data.push_back({"height", 1, std::vector<double>(m.points.size(), 0.5)});
  fields.cell_data.push_back({"frame <&\">", 3, std::vector<double>(3 * m.num_cells(), -1.25)});
  io::write_vtu(dir / "m.vtu", m, {}, fields);
  expect_same_mesh(m, io::read_vtu(dir / "m.vtu").mesh);
  const std::string text = test::read_file(dir / "m.vtu");
  EXPECT_NE(text.find("Name=\"height\" NumberOfComponents=\"1\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"frame &lt;&amp;&quot;&gt;\" NumberOfComponents=\"3\""), std::string::npos);
}

TEST(IoRoundTrip, TetGenAllPathForms) {
  TempDir dir;
  HexDomMesh m = to_hexdom(datasets::make_structured_grid(3, 2, 2, 0.1, Vec3(0.3, -7, 1e5)));
  io::write_tetgen(dir / "a", m, {});
  EXPECT_TRUE(std::filesystem::exists(dir / "a.node"));
  EXPECT_TRUE(std::filesystem::exists(dir / "a.ele"));
  for (const char* name : {"a", "a.node", "a.ele"}) expect_same_mesh(m, io::read_tetgen(dir / name).mesh);
  io::write_tetgen(dir / "b.ele", m, {});
  expect_same_mesh(m, io::read_volume(dir / "b.node").mesh);
}

TEST(IoRoundTrip, ByExtensionCaseInsensitive) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  for (const char* name : {"x.MESH", "x.Msh", "x.VTU"}) {
    io::write_volume(dir / name, m, {});
    expect_same_mesh(m, io::read_volume(dir / name).mesh);
  }
}

TEST(IoRoundTrip, EmptyMesh) {
  TempDir dir;
  const HexDomMesh empty;
  for (const char* name : {"e.mesh", "e.msh", "e.vtu", "e.node"}) {
    io::write_volume(dir / name, empty, {});
    const HexDomMesh back = io::read_volume(dir / name).mesh;
    EXPECT_EQ(back.points.size(), 0u) << name;
    EXPECT_EQ(back.num_cells(), 0u) << name;
  }
}

TEST(IoRoundTrip, WritersAreDeterministic) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  for (const char* ext : {".mesh", ".msh", ".vtu"}) {
    io::write_volume(dir / (std::string("p") + ext), m, {});
    io::write_volume(dir / (std::string("q") + ext), m, {});
    EXPECT_EQ(test::read_file(dir / (std::string("p") + ext)), test::read_file(dir / (std::string("q") + ext))) << ext;
  }
}

TEST(IoRoundTrip, OverwriteReplacesTheFile) {
  TempDir dir;
  const HexDomMesh m = mixed_mesh();
  test::write_file(dir / "m.mesh", "old content");
  io::write_medit(dir / "m.mesh", m, WriteOptions{.overwrite = true});
  expect_same_mesh(m, io::read_medit(dir / "m.mesh").mesh);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
}

// A closed octahedron whose vertices are numbered by first use, as the STL reader numbers them.
TriSurface octahedron() {
  TriSurface s;
  s.points = {{0, 0, 1.5}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {0.125, 0.25, -1.25}};
  s.tris = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}, {5, 2, 1}, {5, 3, 2}, {5, 4, 3}, {5, 1, 4}};
  return s;
}

void expect_same_surface(const TriSurface& a, const TriSurface& b) {
  expect_same_points(a.points, b.points);
  EXPECT_EQ(a.tris, b.tris);
}

TEST(IoRoundTrip, SurfacesObjOffStl) {
  TempDir dir;
  TriSurface s = octahedron();
  for (std::size_t i = 0; i < s.points.size(); ++i) s.points[i] = jiggle(s.points[i], i);
  io::write_obj(dir / "s.obj", s, {});
  expect_same_surface(s, io::read_obj(dir / "s.obj"));
  io::write_off(dir / "s.off", s, {});
  expect_same_surface(s, io::read_off(dir / "s.off"));
  // STL stores 32-bit floats: exact for float-representable coordinates only.
  const TriSurface f = octahedron();
  io::write_stl(dir / "s.stl", f, {});
  EXPECT_EQ(std::filesystem::file_size(dir / "s.stl"), 84u + 50u * f.tris.size());
  expect_same_surface(f, io::read_stl(dir / "s.stl"));
  expect_same_surface(f, io::read_surface(dir / "s.stl"));
}

TEST(IoRoundTrip, LargeMeditGridIsExact) {
  TempDir dir;
  const HexDomMesh m = to_hexdom(datasets::make_structured_grid(20, 20, 20, 0.37, Vec3(-1.1, 2.2, 3.3)));
  io::write_medit(dir / "g.mesh", m, {});
  expect_same_mesh(m, io::read_medit(dir / "g.mesh").mesh);
}

// ---- Readers accept the variants other tools write.

TEST(IoRead, MeditFeaturesCommentsAndSkippedSections) {
  TempDir dir;
  test::write_file(dir / "f.mesh",
                   "# a comment\nMeshVersionFormatted 1\nDimension\n3\nVertices\n4\n"
                   "0 0 0 1\n1 0 0 1   # trailing comment\n0 1 0 1\n0 0 1 1\n"
                   "Edges 2\n1 2 0\n2 3 0\nRidges 1\n2\nCorners 2\n1 4\nRequiredVertices 1 3\n"
                   "Triangles 1\n1 3 2 7\nQuadrilaterals 1\n1 2 3 4 0\nNormals 1\n0 0 1\nNormalAtVertices 1\n1 1\n"
                   "AngleOfCornerBound 45\nTetrahedra 1\n1 2 3 4 9\nEnd\ngarbage after End is ignored\n");
  const io::VolumeFile f = io::read_medit(dir / "f.mesh");
  EXPECT_EQ(f.mesh.tets, (std::vector<Tet>{{0, 1, 2, 3}}));
  EXPECT_EQ(f.features.triangles, (std::vector<Tri>{{0, 2, 1}}));
  EXPECT_EQ(f.features.edges, (std::vector<std::array<index_t, 2>>{{0, 1}, {1, 2}}));
  EXPECT_EQ(f.features.ridges, (std::vector<index_t>{1}));
  EXPECT_EQ(f.features.corners, (std::vector<VertId>{0, 3}));
}

TEST(IoRead, GmshSparseTagsParametricNodesAndSkippedSections) {
  TempDir dir;
  test::write_file(dir / "s.msh",
                   "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                   "$PhysicalNames\n1\n3 1 \"my volume $EndEntities\"\n$EndPhysicalNames\n"
                   "$Entities\n1 0 0 1\n1 0 0 0 0\n1 0 0 0 1 1 1 1 7 0\n$EndEntities\n"
                   "$Comments\nanything at all 1 2 3\n$EndComments\n"
                   "$Nodes\n3 5 10 5000\n"
                   "0 1 0 1\n10\n0 0 0\n"
                   "1 1 1 2\n20\n30\n1 0 0 0.5\n0 1 0 0.25\n"  // a parametric curve block: one u each
                   "3 1 0 2\n5000\n400\n0 0 1\n2 2 2\n"
                   "$EndNodes\n"
                   "$Elements\n3 3 1 3\n0 1 15 1\n1 10\n1 1 1 1\n2 10 20\n3 1 4 1\n3 10 20 30 5000\n$EndElements\n"
                   "$NodeData\n1\n\"a view\"\n1\n0.0\n3\n0\n1\n1\n10 3.5\n$EndNodeData\n");
  const HexDomMesh m = io::read_gmsh(dir / "s.msh").mesh;
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.points[3], Vec3(0, 0, 1));
  EXPECT_EQ(m.tets, (std::vector<Tet>{{0, 1, 2, 3}}));
}

TEST(IoRead, TetGenCommentsFirstNumberOneAndQuadraticTets) {
  TempDir dir;
  test::write_file(dir / "q.node", "# nodes\n5 3 1 1\n1 0 0 0 0.5 1\n2 1 0 0 0.5 0\n3 0 1 0 0.5 0 # c\n"
                                   "4 0 0 1 0.5 0\n5 1 1 1 0.5 0\n");
  test::write_file(dir / "q.ele", "1 10 1\n# a quadratic tet: corners first\n1 1 2 3 4 5 5 5 5 5 5 -3.5\n");
  const HexDomMesh m = io::read_tetgen(dir / "q.node").mesh;
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.tets, (std::vector<Tet>{{0, 1, 2, 3}}));
}

TEST(IoRead, ObjCornerFormsNegativeIndicesAndPolygons) {
  TempDir dir;
  test::write_file(dir / "p.obj", "# square and triangle\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0 1.0\n"
                                  "v 1 1 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                                  "f 1/1/1 2//1 3/1 4\nf -4 -3 -2\nf 1 3 5\nv 2 2 2\n");
  const TriSurface s = io::read_obj(dir / "p.obj");
  ASSERT_EQ(s.points.size(), 5u);
  EXPECT_EQ(s.tris, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 4}}));
}

TEST(IoRead, OffCountsOnHeaderLineCommentsAndPolygons) {
  TempDir dir;
  test::write_file(dir / "p.off", "OFF 4 2 0\n# vertices\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n3 0 2 1\n");
  const TriSurface s = io::read_off(dir / "p.off");
  EXPECT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.tris, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}, {0, 2, 1}}));
  test::write_file(dir / "c.off", "COFF\n3 1\n0 0 0 1 0 0 1\n1 0 0 1 0 0 1\n0 1 0 1 0 0 1\n3 0 1 2\n");
  EXPECT_EQ(io::read_off(dir / "c.off").tris.size(), 1u);
}

TEST(IoRead, AsciiStlMergesCornersInFirstOccurrenceOrder) {
  TempDir dir;
  test::write_file(dir / "a.stl", "  solid thing\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
                                  "  vertex 0 1 0\n endloop\nendfacet\nFACET NORMAL nan 0 0\nOUTER LOOP\nVERTEX 1 0 0\n"
                                  "VERTEX -0 0 0\nVERTEX 1 1 0\nENDLOOP\nENDFACET\nendsolid thing\nsolid b\nendsolid\n");
  const TriSurface s = io::read_stl(dir / "a.stl");
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.tris, (std::vector<Tri>{{0, 1, 2}, {1, 0, 3}}));
}

}  // namespace
}  // namespace hexflow
