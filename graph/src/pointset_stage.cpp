#include "hexflow/graph/pointset_stage.h"

#include <fmt/format.h>

#include <chrono>

#include "hexflow/engine/io/atomic_file.h"
#include "hexflow/kernels/pointset/param_singularities.h"

namespace hexflow::graph {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
std::size_t count_set(const std::vector<std::uint8_t>& v) {
  std::size_t n = 0;
  for (auto x : v) n += x ? 1 : 0;
  return n;
}
}  // namespace

ParamSupport prepare_param_support(const TetMesh& mesh, const TetAdjacency& adjacency,
                                   const kernels::FrameInput& frames) {
  kernels::check_frames(frames, mesh.points);
  ParamSupport s{mesh, adjacency, build_mesh_edges(mesh), {}, {}, {}, 0};
  s.triangles = kernels::build_mesh_triangles(mesh, adjacency, s.edges);
  s.transport = kernels::compute_edge_transport(mesh.points, s.edges, frames);
  s.ff_singular = kernels::ff_singular_triangles(s.triangles, s.transport.rotation);
  s.mean_edge = mean_edge_length(s.edges, mesh.points);
  return s;
}

namespace {
// PGP-singular triangles of (R, t) and the per-tet facet masks of both singularity kinds.
struct SingularMasks {
  std::vector<std::uint8_t> pgp_triangles, ff_tets, pgp_tets;
};
SingularMasks singular_masks(const ParamSupport& s, const std::vector<kernels::IVec3>& translation) {
  SingularMasks m;
  m.pgp_triangles = kernels::pgp_singular_triangles(s.triangles, s.transport.rotation, translation, s.ff_singular);
  const std::size_t nt = s.mesh.tets.size();
  m.ff_tets = kernels::singular_facet_mask(s.triangles, nt, s.ff_singular);
  m.pgp_tets = kernels::singular_facet_mask(s.triangles, nt, m.pgp_triangles);
  return m;
}
}  // namespace

std::size_t count_pgp_singular_tets(const ParamSupport& s, const std::vector<kernels::IVec3>& translation) {
  const SingularMasks m = singular_masks(s, translation);
  std::size_t n = 0;
  for (std::size_t t = 0; t < m.ff_tets.size(); ++t) n += (!m.ff_tets[t] && m.pgp_tets[t]) ? 1 : 0;
  return n;
}

void run_curl_step(ParamSupport& s, const kernels::FrameInput& frames, const PointSetOptions& o, PointSetStage& out) {
  if (o.compare_without_curl) {  // not timed with the stage: a diagnostic
    const kernels::PgpResult plain = kernels::compute_pgp(s.mesh.points, s.edges, s.triangles, frames, s.transport, o.pgp);
    out.pgp_singular_tets_without_curl = static_cast<std::int64_t>(count_pgp_singular_tets(s, plain.translation));
  }
  const auto t0 = std::chrono::steady_clock::now();
  kernels::CurlCorrectionParams p;
  p.gamma = o.curl_correction ? o.gamma : 0.0;
  p.tolerance = o.curl_tolerance;
  p.solver = o.curl_solver;
  out.curl = kernels::compute_curl_correction(s.mesh.points, s.edges, s.triangles, frames, s.transport, s.ff_singular, p);
  kernels::apply_curl_correction(s.transport, out.curl);
  out.seconds_curl = seconds_since(t0);
}

void run_pgp_step(const ParamSupport& s, const kernels::FrameInput& frames, const PointSetOptions& o, PointSetStage& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.pgp = kernels::compute_pgp(s.mesh.points, s.edges, s.triangles, frames, s.transport, o.pgp);
  out.seconds_pgp = seconds_since(t0);
}

void run_extraction_step(const ParamSupport& s, const PointSetOptions& o, PointSetStage& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const SingularMasks sm = singular_masks(s, out.pgp.translation);
  const std::size_t nt = s.mesh.tets.size();
  std::vector<std::uint8_t> mask(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    mask[t] = sm.ff_tets[t] | sm.pgp_tets[t];
    out.ff_singular_tets += sm.ff_tets[t] ? 1 : 0;
    out.pgp_singular_tets += (!sm.ff_tets[t] && sm.pgp_tets[t]) ? 1 : 0;
  }
  out.ff_singular_triangles = count_set(s.ff_singular);
  out.pgp_singular_triangles = count_set(sm.pgp_triangles);
  const kernels::Parameterization param{s.transport, out.pgp.translation, out.pgp.u, mask};
  out.points = kernels::extract_points(s.mesh, s.adjacency, s.edges, param, s.mean_edge, o.extraction);
  out.seconds_extraction = seconds_since(t0);
}

PointSetStage run_point_set_stage(const TetMesh& mesh, const TetAdjacency& adjacency,
                                  const kernels::FrameInput& frames, const PointSetOptions& options) {
  PointSetStage out;
  const auto t0 = std::chrono::steady_clock::now();
  ParamSupport s = prepare_param_support(mesh, adjacency, frames);
  const double prep = seconds_since(t0);
  run_curl_step(s, frames, options, out);
  out.seconds_curl += prep;  // the support (edges, triangles, R, g) is counted with the curl step
  run_pgp_step(s, frames, options, out);
  run_extraction_step(s, options, out);
  return out;
}

void write_point_set_vtu(const std::filesystem::path& path, const kernels::PointSet& points, bool force) {
  io::AtomicFile file(path, force);
  const std::size_t n = points.points.size();
  std::string text = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
      "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
      n, n);
  auto flush = [&] {
    if (text.size() > (1u << 20)) {
      file.write(text);
      text.clear();
    }
  };
  for (const Vec3& x : points.points) {
    text += fmt::format("{:.17g} {:.17g} {:.17g}\n", x.x(), x.y(), x.z());
    flush();
  }
  text += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    text += fmt::format("{}\n", k);
    flush();
  }
  text += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) {
    text += fmt::format("{}\n", k + 1);
    flush();
  }
  text += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";  // 1 = VTK_VERTEX
  for (std::size_t k = 0; k < n; ++k) {
    text += "1\n";
    flush();
  }
  text += "</DataArray>\n</Cells>\n<PointData>\n";
  for (const auto& [name, bit] : {std::pair{"on_boundary", kernels::kPointOnBoundary}, std::pair{"regular", kernels::kPointRegular}}) {
    text += fmt::format("<DataArray type=\"UInt8\" Name=\"{}\" format=\"ascii\">\n", name);
    for (std::size_t k = 0; k < n; ++k) {
      text += (points.flags[k] & bit) ? "1\n" : "0\n";
      flush();
    }
    text += "</DataArray>\n";
  }
  text += "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  file.write(text);
  file.commit();
}

void write_point_set(const std::filesystem::path& path, const kernels::PointSet& points, bool force) {
  io::AtomicFile file(path, force);
  std::string text = "# hexflow point set: x y z on_boundary regular\n";
  for (std::size_t k = 0; k < points.points.size(); ++k) {
    const Vec3& x = points.points[k];
    text += fmt::format("{:.17g} {:.17g} {:.17g} {} {}\n", x.x(), x.y(), x.z(),
                        (points.flags[k] & kernels::kPointOnBoundary) ? 1 : 0,
                        (points.flags[k] & kernels::kPointRegular) ? 1 : 0);
    if (text.size() > (1u << 20)) {
      file.write(text);
      text.clear();
    }
  }
  file.write(text);
  file.commit();
}

}  // namespace hexflow::graph
