#include "hexflow/graph/size_field.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hexflow/engine/errors.h"

namespace hexflow::graph {

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(s);
  for (std::string p; std::getline(ss, p, sep);) parts.push_back(p);
  return parts;
}

bool parse_double(const std::string& s, double& out) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

std::vector<double> linear_field(const std::string& spec, const TetMesh& mesh) {
  const auto parts = split(spec, ':');
  double h0 = 0, h1 = 0;
  if (parts.size() != 4 || parts[1].size() != 1 || std::string("xyz").find(parts[1][0]) == std::string::npos ||
      !parse_double(parts[2], h0) || !parse_double(parts[3], h1) || !(h0 > 0) || !(h1 > 0))
    throw UsageError("size field '" + spec + "': expected linear:x|y|z:H0:H1 with positive H0, H1");
  const int axis = parts[1][0] - 'x';
  const BoundingBox box = bounding_box(mesh.points);
  const double lo = box.min[axis], len = box.max[axis] - box.min[axis];
  std::vector<double> h(mesh.points.size());
  for (std::size_t v = 0; v < h.size(); ++v) {
    const double t = len > 0 ? (mesh.points[v][axis] - lo) / len : 0;
    h[v] = h0 + t * (h1 - h0);
  }
  return h;
}

std::vector<double> file_field(const std::string& path, const TetMesh& mesh) {
  std::ifstream in(path);
  if (!in) throw InputError(path, {}, "cannot open the size field file");
  std::vector<double> h;
  std::string line;
  std::size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto c = line.find('#'); c != std::string::npos) line.resize(c);
    std::stringstream ss(line);
    for (std::string tok; ss >> tok;) {
      double x = 0;
      if (!parse_double(tok, x) || !(x > 0))
        throw InputError(path, FileLocation::line(lineno), "size '" + tok + "' is not a positive finite number");
      if (h.size() == mesh.points.size())
        throw InputError(path, FileLocation::line(lineno), "more sizes than the mesh's " +
                                                               std::to_string(mesh.points.size()) + " vertices");
      h.push_back(x);
    }
  }
  if (h.size() != mesh.points.size())
    throw InputError(path, FileLocation::line(lineno), std::to_string(h.size()) + " sizes for " +
                                                           std::to_string(mesh.points.size()) + " vertices");
  return h;
}
}  // namespace

std::vector<double> evaluate_size_field(const std::string& spec, const TetMesh& mesh,
                                        std::span<const index_t> file_vertex) {
  if (spec.starts_with("linear:")) return linear_field(spec, mesh);
  std::vector<double> h = file_field(spec, mesh);
  if (file_vertex.empty()) return h;
  HEXFLOW_ASSERT(file_vertex.size() == h.size());
  std::vector<double> renumbered(h.size());
  for (std::size_t v = 0; v < h.size(); ++v) renumbered[v] = h[file_vertex[v]];
  return renumbered;
}

}  // namespace hexflow::graph
