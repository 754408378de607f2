// Big Medit sections are parsed in parallel chunks (io/detail/parallel_records.h): the same mesh
// as the serial reader whatever the layout of the records over lines, and the same errors, at
// the same lines.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "hexflow/datasets/structured_grid.h"
#include "hexflow/engine/errors.h"
#include "hexflow/engine/io/mesh_io.h"
#include "support/temp_dir.h"

namespace hexflow {
namespace {

// 43,706 vertices and 240,000 tets: both sections above the parallel threshold.
const TetMesh& grid() {
  static const TetMesh g = datasets::make_structured_grid(40, 40, 25, 0.1);
  return g;
}

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

// The grid as Medit text. messy: records split over lines and several on a line, comments,
// CRLF line ends, tabs, '+' on references. edit(section, record, tokens) may change a record.
std::string medit_text(bool messy, const std::function<void(char, std::size_t, std::vector<std::string>&)>& edit = {}) {
  std::mt19937 rng(9);
  std::string s = "MeshVersionFormatted 2\nDimension 3\n";
  const char* nl = messy ? "\r\n" : "\n";
  auto section = [&](char kind, const char* name, std::size_t n, auto&& tokens_of) {
    s += std::string(name) + nl + std::to_string(n) + nl;
    for (std::size_t r = 0; r < n; ++r) {
      std::vector<std::string> tok = tokens_of(r);
      if (edit) edit(kind, r, tok);
      for (std::size_t k = 0; k < tok.size(); ++k) {
        s += tok[k];
        if (!messy) {
          s += k + 1 < tok.size() ? " " : nl;
          continue;
        }
        switch (rng() % 12) {
          case 0: s += nl; break;
          case 1: s += " # a comment\n"; break;
          case 2: s += "\t"; break;
          case 3: s += nl + std::string("# a comment line") + nl; break;
          default: s += " "; break;
        }
      }
      if (messy && rng() % 3 == 0) s += nl;
    }
  };
  section('v', "Vertices", grid().points.size(), [&](std::size_t r) {
    const Vec3& p = grid().points[r];
    return std::vector<std::string>{number(p.x()), number(p.y()), number(p.z()), messy && r % 7 == 0 ? "+3" : "0"};
  });
  s += nl;
  section('t', "Tetrahedra", grid().tets.size(), [&](std::size_t r) {
    std::vector<std::string> t;
    for (index_t v : grid().tets[r]) t.push_back(std::to_string(v + 1));
    t.push_back("1");
    return t;
  });
  s += std::string(nl) + "End" + nl;
  return s;
}

TEST(MeditParallel, ReadsTheSameMeshWhateverTheLayout) {
  test::TempDir dir;
  for (bool messy : {false, true}) {
    test::write_file(dir / "g.mesh", medit_text(messy));
    const io::VolumeFile f = io::read_medit(dir / "g.mesh");
    EXPECT_EQ(f.mesh.points, grid().points) << messy;
    EXPECT_EQ(f.mesh.tets, grid().tets) << messy;
  }
}

std::string error_reading(const std::filesystem::path& p) {
  try {
    io::read_medit(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Errors deep in a big section: the serial reader's message at the record's line (plain layout:
// vertex r on line 5 + r, tet r on line 8 + #vertices + r).
TEST(MeditParallel, ErrorsNameTheSameLineAsTheSerialReader) {
  test::TempDir dir;
  const std::size_t nv = grid().points.size();
  const std::filesystem::path p = dir / "bad.mesh";
  auto expect = [&](const std::function<void(char, std::size_t, std::vector<std::string>&)>& edit, std::size_t line,
                    const std::string& message) {
    test::write_file(p, medit_text(false, edit));
    const std::string what = error_reading(p);
    EXPECT_NE(what.find(p.string() + ": line " + std::to_string(line) + ": " + message), std::string::npos) << what;
  };
  expect([](char k, std::size_t r, auto& t) { if (k == 't' && r == 100000) t[2] = "x"; }, 8 + nv + 100000,
         "expected 4 vertex indices, found 'x'");
  expect([](char k, std::size_t r, auto& t) { if (k == 't' && r == 200000) t[1] = "999999"; }, 8 + nv + 200000,
         "vertex index 999999 out of range 1..43706");
  expect([](char k, std::size_t r, auto& t) { if (k == 'v' && r == 40000) t[1] = "nan"; }, 5 + 40000,
         "non-finite coordinate 'nan'");
  expect([](char k, std::size_t r, auto& t) { if (k == 'v' && r == 33000) t[3] = "1.5"; }, 5 + 33000,
         "expected vertex reference, found '1.5'");
  // A record one token short: every later token shifts, and the last record takes 'End' (on the
  // line after the blank one that ends the section).
  expect([](char k, std::size_t r, auto& t) { if (k == 't' && r == 150000) t.pop_back(); }, 8 + nv + 240000 + 1,
         "expected cell reference, found 'End'");
  // Cut inside the tets, short of the last 20 k (the declared count still fits in what is left).
  std::string text = medit_text(false);
  text.resize(text.find("\n", text.size() - 500000) + 1);
  test::write_file(p, text);
  EXPECT_NE(error_reading(p).find("file ends inside section Tetrahedra (read "), std::string::npos) << error_reading(p);
}

// Line numbers continue right after a section parsed in parallel (messy layout: counted lines).
TEST(MeditParallel, LinesAfterAParallelSectionStayRight) {
  test::TempDir dir;
  std::string text = medit_text(true);
  text.resize(text.rfind("End"));
  text += "Polyhedra\n0\n";
  std::size_t line = 1;
  for (char c : text.substr(0, text.rfind("Polyhedra"))) line += c == '\n';
  test::write_file(dir / "k.mesh", text);
  const std::string what = error_reading(dir / "k.mesh");
  EXPECT_NE(what.find(": line " + std::to_string(line) + ": unknown keyword 'Polyhedra'"), std::string::npos) << what;
}

}  // namespace
}  // namespace hexflow
