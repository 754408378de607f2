// One test per kind of bad input: the right exception type, naming the file and the line
// (text formats) or byte offset (binary STL) of the problem, with a specific message.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>

#include <chrono>
#include <csignal>
#include <functional>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

template <class E>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// Writes `content` to dir/name, reads it with `read`, and checks the InputError: file name,
// location ("line 7", "byte 80") and message fragment.
template <class Reader>
void expect_input_error(const TempDir& dir, const std::string& name, const std::string& content, Reader read,
                        const std::string& where, const std::string& message) {
  const fs::path p = dir / name;
  test::write_file(p, content);
  const std::string what = error_of<InputError>([&] { read(p); });
  EXPECT_TRUE(contains(what, p.string() + ": " + where + ": ")) << name;
  EXPECT_TRUE(contains(what, message)) << name;
}

const auto medit = [](const fs::path& p) { io::read_medit(p); };
const auto gmsh = [](const fs::path& p) { io::read_gmsh(p); };
const auto vtu = [](const fs::path& p) { io::read_vtu(p); };
const auto tetgen = [](const fs::path& p) { io::read_tetgen(p); };
const auto obj = [](const fs::path& p) { io::read_obj(p); };
const auto off = [](const fs::path& p) { io::read_off(p); };
const auto stl = [](const fs::path& p) { io::read_stl(p); };

const std::string kMeditHead = "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";

// ---- Medit

TEST(IoErrors, MeditEmpty) { TempDir d; expect_input_error(d, "e.mesh", "", medit, "line 1", "file is empty"); }

TEST(IoErrors, MeditTruncatedInVertices) {
  TempDir d;
  expect_input_error(d, "t.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0.000 0.000 0.000 0\n1.000 0.000 0.000 0\n0.000 1",
                     medit,
                     "line 7", "file ends inside section Vertices (read 2 of 4)");
}

TEST(IoErrors, MeditTruncatedInTetrahedra) {
  TempDir d;
  expect_input_error(d, "t.mesh", kMeditHead + "Tetrahedra\n3\n1 2 3 4 10000\n1 2 3 4 10000\n1 2\n", medit, "line 13",
                     "file ends inside section Tetrahedra (read 2 of 3)");
}

TEST(IoErrors, MeditWrongCount) {
  TempDir d;
  expect_input_error(d, "c.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\nTetrahedra\n", medit,
                     "line 7", "expected coordinate, found 'Tetrahedra'");
  expect_input_error(d, "c2.mesh", kMeditHead + "Tetrahedra\n1\n1 2 3 4 0\n1 2 3 4 0\nEnd\n", medit, "line 12",
                     "expected a section keyword, found '1'");
}

TEST(IoErrors, MeditNonNumericIndex) {
  TempDir d;
  expect_input_error(d, "n.mesh", kMeditHead + "Tetrahedra\n1\n1 2 x 4 0\n", medit, "line 11",
                     "expected 4 vertex indices, found 'x'");
}

TEST(IoErrors, MeditIndexOutOfRange) {
  TempDir d;
  expect_input_error(d, "z.mesh", kMeditHead + "Tetrahedra\n1\n0 2 3 4 0\n", medit, "line 11",
                     "vertex index 0 out of range 1..4");
  expect_input_error(d, "o.mesh", kMeditHead + "Hexahedra\n1\n1 2 3 4 1 2 3\n5 0\n", medit, "line 12",
                     "vertex index 5 out of range 1..4");
}

TEST(IoErrors, MeditNonFiniteCoordinates) {
  TempDir d;
  expect_input_error(d, "nan.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 nan 0 0\n", medit, "line 5",
                     "non-finite coordinate 'nan'");
  expect_input_error(d, "inf.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 -inf 0\n", medit, "line 5",
                     "non-finite coordinate '-inf'");
  expect_input_error(d, "big.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n1e999 0 0 0\n", medit, "line 5",
                     "non-finite coordinate '1e999'");
}

TEST(IoErrors, MeditHugeCountFailsFast) {
  TempDir d;
  const auto start = std::chrono::steady_clock::now();
  expect_input_error(d, "h.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n3000000000\n0 0 0 0\n", medit, "line 4",
                     "declares 3000000000 vertices: more than the file can hold");
  expect_input_error(d, "h2.mesh", kMeditHead + "Tetrahedra 99999999999999999999999\n", medit, "line 9",
                     "expected number of tetrahedra, found '99999999999999999999999'");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(IoErrors, MeditUnknownKeyword) {
  TempDir d;
  expect_input_error(d, "k.mesh", kMeditHead + "\n\nPolyhedra\n0\n", medit, "line 11", "unknown keyword 'Polyhedra'");
  expect_input_error(d, "case.mesh", kMeditHead + "tetrahedra\n0\n", medit, "line 9", "unknown keyword 'tetrahedra'");
}

TEST(IoErrors, MeditHeader) {
  TempDir d;
  expect_input_error(d, "h.mesh", "\n\nsolid x\n", medit, "line 3", "not a Medit file");
  expect_input_error(d, "d.mesh", "MeshVersionFormatted 2\nDimension 2\n", medit, "line 2", "only 3D meshes");
}

// ---- Gmsh

const std::string kGmshHead = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
const std::string kGmshNodes = "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n";  // lines 4-15

TEST(IoErrors, GmshEmpty) { TempDir d; expect_input_error(d, "e.msh", "  \n", gmsh, "line 1", "file is empty"); }

TEST(IoErrors, GmshVersions) {
  TempDir d;
  expect_input_error(d, "v2.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", gmsh, "line 2", "MSH version 2.2 is not supported");
  expect_input_error(d, "v4.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n", gmsh, "line 2", "MSH version 4 is not supported");
  expect_input_error(d, "bin.msh", "$MeshFormat\n4.1 1 8\n\x01\0\0\0\n$EndMeshFormat\n", gmsh, "line 2",
                     "binary MSH files are not supported");
  expect_input_error(d, "no.msh", "$Nodes\n", gmsh, "line 1", "not a Gmsh MSH file");
}

TEST(IoErrors, GmshTruncatedInNodes) {
  TempDir d;
  expect_input_error(d, "t.msh", kGmshHead + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0.000 0.000 0.000\n1.000 0", gmsh, "line 12",
                     "file ends inside section $Nodes (read 1 of 4)");
}

TEST(IoErrors, GmshTruncatedInSkippedSection) {
  TempDir d;
  expect_input_error(d, "t.msh", kGmshHead + "$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n", gmsh, "line 6",
                     "file ends inside section $Entities");
}

TEST(IoErrors, GmshUnknownNodeTag) {
  TempDir d;
  expect_input_error(d, "u.msh", kGmshHead + kGmshNodes + "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 9\n$EndElements\n",
                     gmsh, "line 19", "unknown node tag 9");
}

TEST(IoErrors, GmshUnknownElementType) {
  TempDir d;
  expect_input_error(d, "u.msh", kGmshHead + kGmshNodes + "$Elements\n1 1 1 1\n3 1 99 1\n1 1 2 3 4\n$EndElements\n",
                     gmsh, "line 18", "unknown element type 99");
}

TEST(IoErrors, GmshWrongCounts) {
  TempDir d;
  expect_input_error(d, "c.msh", kGmshHead + "$Nodes\n1 3 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n", gmsh, "line 6",
                     "node blocks hold more than the 3 nodes declared");
  expect_input_error(d, "h.msh", kGmshHead + "$Nodes\n1 3000000000 1 3000000000\n", gmsh, "line 5",
                     "declares 3000000000 nodes: more than the file can hold");
  expect_input_error(d, "x.msh", kGmshHead + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 zero 0\n$EndNodes\n", gmsh, "line 8",
                     "expected coordinate, found 'zero'");
}

// ---- VTU

std::string vtu_file(const std::string& points, const std::string& conn, const std::string& format = "ascii") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n"
         "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<Points>\n"
         "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"" + format + "\">\n" + points +
         "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n" + conn +
         "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n4\n</DataArray>\n"
         "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n10\n</DataArray>\n</Cells>\n</Piece>\n"
         "</UnstructuredGrid>\n</VTKFile>\n";
}
const std::string kVtuPoints = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";  // lines 7-10

TEST(IoErrors, VtuEmpty) { TempDir d; expect_input_error(d, "e.vtu", "", vtu, "line 1", "file is empty"); }

TEST(IoErrors, VtuBinaryArray) {
  TempDir d;
  expect_input_error(d, "b.vtu", vtu_file("AAAAAAAA\n", "0 1 2 3\n", "binary"), vtu, "line 6",
                     "DataArray 'Points' is stored as 'binary': only ASCII VTU files are supported");
}

TEST(IoErrors, VtuTruncatedPoints) {
  TempDir d;
  expect_input_error(d, "t.vtu", vtu_file("0 0 0\n1 0 0\n0 1\n", "0 1 2 3\n"), vtu, "line 9",
                     "file ends inside DataArray 'Points' (read 2 of 4)");
}

TEST(IoErrors, VtuIndexOutOfRangeAndNan) {
  TempDir d;
  expect_input_error(d, "r.vtu", vtu_file(kVtuPoints, "0 1\n2 4\n"), vtu, "line 16", "vertex index 4 out of range 0..3");
  expect_input_error(d, "n.vtu", vtu_file("0 0 0\n1 0 0\n0 NaN 0\n0 0 1\n", "0 1 2 3\n"), vtu, "line 9",
                     "non-finite coordinate 'NaN'");
}

TEST(IoErrors, VtuNotUnstructuredAndTruncatedXml) {
  TempDir d;
  expect_input_error(d, "p.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">\n", vtu, "line 2",
                     "VTK file type 'PolyData' is not supported");
  const std::string full = vtu_file(kVtuPoints, "0 1 2 3\n");
  expect_input_error(d, "cut.vtu", full.substr(0, full.find("<Cells>")), vtu, "line 12", "file ends where");
}

// A second Piece would be cells dropped without a word: refused at its tag.
TEST(IoErrors, VtuSecondPieceRefused) {
  TempDir d;
  std::string two = vtu_file(kVtuPoints, "0 1 2 3\n");
  const std::string piece = two.substr(two.find("<Piece"), two.find("</Piece>\n") + 9 - two.find("<Piece"));
  two.insert(two.find("</UnstructuredGrid>"), piece);  // the copy from line 25 on
  expect_input_error(d, "two.vtu", two, vtu, "line 25", "more than one Piece");
  // One Piece still reads (the scan after it stops at </UnstructuredGrid>).
  test::write_file(d / "one.vtu", vtu_file(kVtuPoints, "0 1 2 3\n"));
  EXPECT_EQ(io::read_vtu(d / "one.vtu").mesh.tets.size(), 1u);
}

// ---- TetGen

TEST(IoErrors, TetGenEleIndexOutOfRange) {
  TempDir d;
  test::write_file(d / "a.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  expect_input_error(d, "a.ele", "1 4 0\n# comment line\n0 0 1 2 4\n", tetgen, "line 3", "node index 4 out of range 0..3");
  test::write_file(d / "b.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  expect_input_error(d, "b.ele", "1 4 0\n1 0 1 2 3\n", tetgen, "line 2", "node index 0 out of range 1..4");
}

TEST(IoErrors, TetGenTruncatedNodeAndMissingEle) {
  TempDir d;
  expect_input_error(d, "t.node", "4 3 0 0\n0 0.000 0.000 0.000\n1 1.000 0.000 0.000\n2 0.5", tetgen, "line 4",
                     "file ends inside the node list (read 2 of 4)");
  test::write_file(d / "m.node", "1 3 0 0\n0 0 0 0\n");
  const std::string what = error_of<InputError>([&] { io::read_tetgen(d / "m"); });
  EXPECT_TRUE(contains(what, (d / "m.ele").string() + ": cannot open file"));
  expect_input_error(d, "s.node", "2 3 0 0\n0 0 0 0\n2 1 0 0\n", tetgen, "line 3", "node id 2 out of sequence (expected 1)");
  expect_input_error(d, "e.node", "", tetgen, "line 1", "file is empty");
  test::write_file(d / "e2.node", "1 3 0 0\n0 0 0 0\n");
  expect_input_error(d, "e2.ele", "\n", tetgen, "line 1", "file is empty");
}

// ---- OBJ, OFF

TEST(IoErrors, ObjBadFaces) {
  TempDir d;
  expect_input_error(d, "r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n", obj, "line 5", "vertex index 4 out of range 1..3");
  expect_input_error(d, "z.obj", "v 0 0 0\nf 0 1 1\n", obj, "line 2", "vertex index 0");
  expect_input_error(d, "x.obj", "v 0 0 0\nf 1 a 1\n", obj, "line 2", "expected vertex index, found 'a'");
  expect_input_error(d, "neg.obj", "v 0 0 0\nf -1 -2 -1\n", obj, "line 2", "relative vertex index -2");
  expect_input_error(d, "two.obj", "v 0 0 0\nv 1 1 1\nf 1 2\n", obj, "line 3", "face with 2 vertices");
  expect_input_error(d, "v2.obj", "v 0 0\nv 1 1 1\n", obj, "line 1", "vertex with fewer than 3 coordinates");
  expect_input_error(d, "inf.obj", "# c\nv 0 inf 0\n", obj, "line 2", "non-finite coordinate 'inf'");
  expect_input_error(d, "e.obj", "\n\n", obj, "line 1", "file is empty");
}

// A UTF-8 byte order mark and form feeds as blanks: the vertex lines the faces count are the
// ones the reader reads (a BOM used to hide vertex 1 and shift every index after it).
TEST(IoErrors, ObjByteOrderMarkAndFormFeeds) {
  TempDir d;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  test::write_file(d / "bom.obj", "\xEF\xBB\xBF" + tri);
  const TriSurface s = io::read_obj(d / "bom.obj");
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_EQ(s.points[0], Vec3(0, 0, 0));
  EXPECT_EQ(s.points[1], Vec3(1, 0, 0));
  test::write_file(d / "ff.obj", "v\f0 0 0\nv 1 0 0\n\fv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(io::read_obj(d / "ff.obj").points.size(), 3u);
}

TEST(IoErrors, OffBadInput) {
  TempDir d;
  expect_input_error(d, "t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", off, "line 4", "file ends inside the vertex list (read 2 of 3)");
  expect_input_error(d, "r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", off, "line 6", "vertex index 3 out of range 0..2");
  expect_input_error(d, "h.off", "OFF\n3000000000 1 0\n", off, "line 2", "declares 3000000000 vertices: more than the file can hold");
  expect_input_error(d, "n.off", "PLY\n", off, "line 1", "not an OFF file");
  expect_input_error(d, "e.off", "# only a comment\n", off, "line 1", "file is empty");
  expect_input_error(d, "k.off", "OFF\n1 1\n0 0 0\n99999999999 0 0 0\n", off, "line 4",
                     "declares 99999999999 face vertices: more than the file can hold");
  // Faces past the declared count (a second shell left out of it) are refused, not dropped.
  expect_input_error(d, "x.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# c\n3 0 2 1\n", off, "line 8",
                     "data after the 1 faces the header declares");
}

// ---- STL

std::string binary_stl(std::uint32_t declared, std::size_t records) {
  std::string b(80, ' ');
  for (int k = 0; k < 4; ++k) b += static_cast<char>((declared >> (8 * k)) & 0xff);
  b += std::string(50 * records, '\0');
  return b;
}

TEST(IoErrors, StlBinaryWrongSize) {
  TempDir d;
  expect_input_error(d, "w.stl", binary_stl(3, 2), stl, "byte 80",
                     "binary STL declares 3 triangles (234 bytes) but the file has 184 bytes");
}

TEST(IoErrors, StlBinaryNonFinite) {
  TempDir d;
  std::string b = binary_stl(2, 2);
  const std::size_t at = 84 + 50 + 12 + 4;  // second triangle, first corner, y
  const unsigned char nan_bits[4] = {0x00, 0x00, 0xc0, 0x7f};
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<char>(nan_bits[k]);
  expect_input_error(d, "n.stl", b, stl, "byte 150", "non-finite coordinate 'nan' in triangle 1");
}

// An ASCII STL after a UTF-8 byte order mark reads; a long text file that is not STL is called
// that, not a binary STL of the wrong size.
TEST(IoErrors, StlByteOrderMarkAndOtherText) {
  TempDir d;
  std::string ascii = "solid x\n";
  for (int k = 0; k < 3; ++k)
    ascii += "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  ascii += "endsolid x\n";
  test::write_file(d / "bom.stl", "\xEF\xBB\xBF" + ascii);
  EXPECT_EQ(io::read_stl(d / "bom.stl").tris.size(), 3u);
  expect_input_error(d, "off.stl", "OFF\n" + std::string(200, '#') + "\n", stl, "byte 0",
                     "not an STL file: text without a 'solid' header");
}

TEST(IoErrors, StlAsciiAndShortFiles) {
  TempDir d;
  expect_input_error(d, "e.stl", "", stl, "byte 0", "file is empty");
  expect_input_error(d, "s.stl", "hello", stl, "byte 0", "not an STL file");
  expect_input_error(d, "t.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0", stl, "line 5",
                     "file ends where coordinate was expected");
  expect_input_error(d, "k.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                     "endloop\nendfacet\nfacets\n", stl, "line 9", "expected 'facet' or 'endsolid', found 'facets'");
}

// ---- Formats and outputs

// A millimetre cube at 1e7: its corners are distinct doubles but one 32-bit float point. STL
// would merge them (a readable file of zero volume): refused, naming the file and the vertices.
TEST(IoErrors, StlWriteRefusesVerticesMergedByFloats) {
  TempDir d;
  TriSurface s;
  for (int k = 0; k < 8; ++k) s.points.push_back(Vec3(1e7 + 1e-3 * (k & 1), 1e-3 * (k >> 1 & 1), 1e-3 * (k >> 2)));
  s.tris = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const std::string what = error_of<GeometryError>([&] { io::write_stl(d / "m.stl", s, {}); });
  EXPECT_TRUE(contains(what, (d / "m.stl").string() + ": vertices 0 and 1 round to the same point"));
  EXPECT_FALSE(fs::exists(d / "m.stl"));
  io::write_off(d / "m.off", s, {});  // doubles: kept
  EXPECT_EQ(io::read_off(d / "m.off").points[1], s.points[1]);
}

TEST(IoErrors, UnknownExtensionAndWrongKind) {
  const std::string what = error_of<UsageError>([] { io::read_volume("dir/m.xyz"); });
  EXPECT_EQ(what, "dir/m.xyz: unknown mesh format '.xyz' (expected .mesh, .node, .ele, .msh, .vtu, .obj, .off, .stl)");
  EXPECT_TRUE(contains(error_of<UsageError>([] { io::read_volume("s.stl"); }), "s.stl: STL is a surface format"));
  EXPECT_TRUE(contains(error_of<UsageError>([] { io::read_surface("m.mesh"); }), "m.mesh: Medit is a volume mesh format"));
  EXPECT_TRUE(contains(error_of<UsageError>([] { io::write_volume("m.obj", {}, {}); }), "m.obj: OBJ is a surface"));
  EXPECT_TRUE(contains(error_of<UsageError>([] { io::format_from_path("noext"); }), "noext: no file extension"));
}

// A pipe would block the reader in open() for ever, a device has no end: refused at once.
TEST(IoErrors, SpecialFilesAreRefused) {
  TempDir d;
  ASSERT_EQ(::mkfifo((d / "p.off").c_str(), 0600), 0);
  EXPECT_TRUE(contains(error_of<InputError>([&] { io::read_off(d / "p.off"); }), "is not a regular file"));
  fs::create_symlink("/dev/zero", d / "z.stl");
  EXPECT_TRUE(contains(error_of<InputError>([&] { io::read_stl(d / "z.stl"); }), (d / "z.stl").string() + ": is not a regular file"));
}

TEST(IoErrors, MissingInputFile) {
  TempDir d;
  EXPECT_TRUE(contains(error_of<InputError>([&] { io::read_medit(d / "none.mesh"); }),
                       (d / "none.mesh").string() + ": cannot open file: No such file or directory"));
}

TEST(IoErrors, ExistingOutputIsKept) {
  TempDir d;
  const fs::path p = d / "out.mesh";
  test::write_file(p, "precious bytes");
  const HexDomMesh m = datasets::make_hex_grid(1, 1, 1);
  EXPECT_EQ(error_of<OutputError>([&] { io::write_medit(p, m, {}); }),
            p.string() + ": already exists (use --force to overwrite)");
  EXPECT_EQ(error_of<OutputError>([&] { io::check_writable(p, false); }),
            p.string() + ": already exists (use --force to overwrite)");
  EXPECT_EQ(test::read_file(p), "precious bytes");
  // TetGen: an existing .ele stops the write before the .node is created.
  test::write_file(d / "t.ele", "keep");
  EXPECT_TRUE(contains(error_of<OutputError>([&] { io::write_tetgen(d / "t", to_hexdom(datasets::make_structured_grid(1, 1, 1)), {}); }),
                       "t.ele: already exists"));
  EXPECT_FALSE(fs::exists(d / "t.node"));
  EXPECT_EQ(std::distance(fs::directory_iterator(d.path()), fs::directory_iterator()), 2);
}

TEST(IoErrors, OutputIntoMissingFolder) {
  TempDir d;
  const fs::path p = d / "nope" / "x.mesh";
  EXPECT_EQ(error_of<OutputError>([&] { io::write_medit(p, {}, {}); }),
            p.string() + ": cannot create file: No such file or directory");
  EXPECT_TRUE(contains(error_of<OutputError>([&] { io::check_writable(p, true); }), "cannot create file"));
}

TEST(IoErrors, TetGenRejectsNonTets) {
  TempDir d;
  EXPECT_TRUE(contains(error_of<GeometryError>([&] { io::write_tetgen(d / "h", datasets::make_hex_grid(1, 1, 1), {}); }),
                       "TetGen files hold tetrahedra only"));
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(IoErrors, UncommittedFileLeavesNothing) {
  TempDir d;
  {
    io::AtomicFile f(d / "a.mesh", false);
    f.write("partial");
    EXPECT_EQ(entries(d.path()), 1u);  // the temporary
  }
  EXPECT_EQ(entries(d.path()), 0u);
}

// A write that fails half-way (here: the file-size limit, as a full disk would) throws
// OutputError and leaves neither the target nor a temporary file.
TEST(IoErrors, FailedWriteLeavesNoTempFile) {
  TempDir d;
  const HexDomMesh m = to_hexdom(datasets::make_structured_grid(20, 20, 20));
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string what = error_of<OutputError>([&] { io::write_medit(d / "big.mesh", m, {}); });
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(contains(what, (d / "big.mesh").string() + ": write failed: File too large"));
  EXPECT_EQ(entries(d.path()), 0u);
}

}  // namespace
}  // namespace hexflow
