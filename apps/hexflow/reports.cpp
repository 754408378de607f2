#include "reports.h"

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include "hexflow/engine/io/atomic_file.h"

namespace hexflow::apps {

nlohmann::json point_set_json(const graph::PointSetStage& s) {
  const auto& c = s.curl;
  const auto& p = s.pgp;
  const auto& x = s.points;
  return {
      {"curl_correction",
       {{"closure_rows", c.closure_rows}, {"boundary_rows", c.boundary_rows}, {"curl_before", c.curl_before},
        {"residual_solved", c.residual_solved}, {"residual_clamped", c.residual_clamped},
        {"clamped_edges", c.clamped_edges}, {"cg_iterations", c.iterations}, {"converged", c.converged},
        {"solver", c.solver == kernels::CurlSolver::Cgmn ? "cgmn" : "cgls"}, {"sweep_colours", c.sweep_colours}}},
      {"pgp",
       {{"locked_unknowns", p.locked_unknowns}, {"component_locks", p.component_locks},
        {"unreliable_vertices", p.unreliable_vertices}, {"cg_iterations", p.iterations},
        {"cg_residual", p.residual}, {"converged", p.converged},
        {"solver", p.multigrid_levels.empty() ? "jacobi" : "multigrid"}, {"multigrid_levels", p.multigrid_levels},
        {"jacobi_fallback", p.jacobi_fallback}}},
      {"singularities",
       {{"ff_singular_triangles", s.ff_singular_triangles}, {"pgp_singular_triangles", s.pgp_singular_triangles},
        {"ff_singular_tets", s.ff_singular_tets}, {"pgp_singular_tets", s.pgp_singular_tets}}},
      {"points",
       {{"count", x.points.size()}, {"candidates", x.candidates}, {"boundary", x.boundary_points},
        {"singular_only", x.singular_only_points}, {"degenerate_tets", x.degenerate_tets},
        {"oversized_tets", x.oversized_tets}, {"merge_tolerance", x.merge_tolerance}}},
  };
}

nlohmann::json frame_field_json(const kernels::FrameFieldResult& f) {
  return {{"normal_vertices", f.num_normal_vertices}, {"locked_vertices", f.num_locked_vertices},
          {"singular_tets", f.singular_tets.size()},  {"energy_initial", f.energy_initial},
          {"energy_final", f.energy_final},           {"rounds", f.rounds},
          {"cg_iterations", f.cg_iterations},         {"cg_residual", f.cg_residual}};
}

namespace {
nlohmann::json hausdorff_json(const kernels::HausdorffDistances& d) {
  return {{"dist1", d.dist1}, {"dist2", d.dist2}, {"dist1_rel", d.dist1_rel}, {"dist2_rel", d.dist2_rel}};
}
}  // namespace

nlohmann::json remesh_json(const kernels::RemeshResult& r) {
  return {{"h", r.h},
          {"epsilon", r.epsilon},
          {"bbox_diagonal", r.bbox_diagonal},
          {"hausdorff_before", hausdorff_json(r.before)},
          {"hausdorff_after", hausdorff_json(r.after)},
          {"converged", r.converged},
          {"boundary_points", r.boundary_points},
          {"duplicate_points", r.duplicate_points},
          {"refinement_points", r.refinement_points},
          {"repair_points", r.repair_points},
          {"repaired_defects", r.repaired_defects},
          {"repair_rounds", r.repair_rounds},
          {"degenerate_flips", r.degenerate_flips},
          {"unused_seeds", r.unused_seeds},
          {"rounds", r.rounds},
          {"triangles", r.triangles}};
}

nlohmann::json tprime_json(const kernels::TPrimeResult& t) {
  return {{"vertices", t.mesh.points.size()},       {"tets", t.mesh.tets.size()},
          {"border_vertices", t.border_vertices},   {"interior_points", t.interior_points},
          {"removed_interior", t.removed_interior}, {"removed_outside", t.removed_outside},
          {"steiner_points", t.steiner_points},     {"unused_points", t.unused_points},
          {"flat_tets", t.flat_tets},               {"switches", t.switches}};
}

nlohmann::json recombine_json(const kernels::RecombineStats& s, const std::vector<std::string>& template_names) {
  nlohmann::json use = nlohmann::json::object();
  for (std::size_t k = 0; k < s.hex_template_use.size() && k < template_names.size(); ++k)
    use[template_names[k]] = s.hex_template_use[k];
  auto cells = [&](CellType t) { return s.cells[static_cast<std::size_t>(t)]; };
  return {{"hexes", cells(CellType::Hex)},
          {"prisms", cells(CellType::Prism)},
          {"pyramids", cells(CellType::Pyramid)},
          {"tets", cells(CellType::Tet)},
          {"hnbr", s.hnbr},
          {"hvol", s.hvol},
          {"scaled_jacobian", {{"mean", s.sj_mean}, {"stddev", s.sj_stddev}, {"min", s.sj_min}}},
          {"merged_slivers", s.merged_slivers},
          {"hex_template_use", use}};
}

nlohmann::json check_json(const kernels::MeshCheckResult& c) {
  nlohmann::json v = nlohmann::json::object();
  for (std::size_t k = 0; k < kernels::kNumViolations; ++k)
    if (c.violations[k].count)
      v[kernels::violation_name(static_cast<kernels::Violation>(k))] = {{"count", c.violations[k].count},
                                                                         {"first", c.violations[k].first}};
  nlohmann::json partition = nullptr;
  if (c.partition) {
    const auto& q = *c.partition;
    partition = {{"reference_tets", q.tets},
                 {"shared_slivers", q.shared_slivers},
                 {"reference_volume", q.tet_volume},
                 {"volume_as_tets", q.partition_volume},
                 {"relative_difference", std::abs(q.partition_volume - q.tet_volume) / std::max(std::abs(q.tet_volume), 1e-300)}};
  }
  return {{"ok", c.ok()},
          {"volume", c.volume},
          {"partition", partition},
          {"interior_faces", c.interior_faces},
          {"quad_triangle_pairs", c.quad_triangle_pairs},
          {"boundary_triangles", c.boundary_triangles},
          {"boundary_quads", c.boundary_quads},
          {"unreferenced_vertices", c.unreferenced_vertices},
          {"violations", v}};
}

nlohmann::json check_json(const graph::CheckRun& run) {
  nlohmann::json j = check_json(run.result);
  const auto& c = run.result.cells;
  j["cells"] = {{"hexahedra", c[static_cast<std::size_t>(CellType::Hex)]},
                {"prisms", c[static_cast<std::size_t>(CellType::Prism)]},
                {"pyramids", c[static_cast<std::size_t>(CellType::Pyramid)]},
                {"tetrahedra", c[static_cast<std::size_t>(CellType::Tet)]}};
  j["vertices"] = run.result.vertices;
  j["reference_volume"] = run.reference_volume ? nlohmann::json(*run.reference_volume) : nlohmann::json(nullptr);
  j["boundary_distance"] = nullptr;
  if (run.distances)
    j["boundary_distance"] = {{"to_reference", run.distances->to_reference},
                              {"from_reference", run.distances->from_reference},
                              {"bound", run.max_distance},
                              {"measured_on", run.boundary_of_tets ? "tets" : "cells"},
                              {"enforced", run.distance_enforced},
                              {"samples", run.distances->samples},
                              {"reference_samples", run.distances->reference_samples},
                              {"sample_spacing", run.distances->spacing}};
  j["seconds"] = run.seconds;
  return j;
}

PaperRow paper_row(const graph::PipelineResult& r) {
  using graph::Stage;
  auto sec = [&](Stage s) { return r.seconds[static_cast<std::size_t>(s)]; };
  const auto& st = r.recombined.stats;
  PaperRow row;
  row.vertices = r.recombined.mesh.points.size() - r.check.unreferenced_vertices;
  row.hnbr = 100 * st.hnbr;
  row.hvol = 100 * st.hvol;
  row.sj_avg = st.sj_mean;
  row.sj_std = st.sj_stddev;
  // The paper's distances are in percent of the bounding-box diagonal (e.g. fusee 0.387 | 0.252).
  row.dist1 = {100 * r.remesh.before.dist1_rel, 100 * r.remesh.before.dist2_rel};
  row.dist2 = {100 * r.remesh.after.dist1_rel, 100 * r.remesh.after.dist2_rel};
  row.tet_input = sec(Stage::TetInput);
  row.frame_field = sec(Stage::FrameField);
  row.curl_correction = sec(Stage::CurlCorrection);
  row.pgp = sec(Stage::Pgp);
  row.pointset = sec(Stage::PointSet);
  row.refine = sec(Stage::Refinement);
  // The paper's "tet2hex" is T' and the recombination; writing and checking the file are not in it.
  row.tet2hex = sec(Stage::TPrime) + sec(Stage::Matching) + sec(Stage::Selection) + sec(Stage::Assembly);
  row.total = r.total_seconds;
  return row;
}

std::string coarse_surface_size_note(const graph::TetInput& input) {
  const graph::SurfaceDefaultSize& d = input.default_size;
  if (!(d.size > 0)) return {};
  return fmt::format("note: size {:.4g} by default: the surface's triangles (average edge {:.4g}) are long against "
                     "the solid (volume / area {:.4g}), so half that ratio{}; --size sets another\n",
                     d.size, d.average_edge, d.thickness,
                     d.tet_budget_bound ? fmt::format(", raised to stay near {:.0f} tets", graph::kCoarseSurfaceDefaultTets) : "");
}

nlohmann::json pipeline_json(const graph::PipelineResult& r, const nlohmann::json& options) {
  nlohmann::json j;
  j["ok"] = true;
  const PaperRow row = paper_row(r);
  const auto& st = r.recombined.stats;
  auto cells = [&](CellType t) { return st.cells[static_cast<std::size_t>(t)]; };
  j["input"] = {{"vertices", r.input.mesh.points.size()},
                {"tets", r.input.mesh.tets.size()},
                {"avg_edge", r.input_avg_edge},
                {"from_surface", r.input.from_surface},
                {"boundary_triangles", r.boundary_triangles}};
  if (r.input.from_surface) {
    j["input"]["steiner_points"] = r.input.steiner_points;
    j["input"]["steiner_cap"] = r.input.steiner_cap;
    j["input"]["quality_refinement_capped"] = r.input.steiner_cap && r.input.steiner_points >= r.input.steiner_cap;
    j["input"]["quality_refinement_dropped"] = r.input.quality_dropped;
    j["input"]["tetgen_switches"] = r.input.tetgen_switches;
    j["input"]["tetgen_retry_reason"] = r.input.tetgen_retry_reason;
    j["input"]["surface_split_to_target"] = r.input.split_surface;
    const graph::SurfaceDefaultSize& d = r.input.default_size;
    // The hex size a coarse surface got where none was given (null: its own edges made it).
    j["input"]["coarse_surface_default_size"] =
        d.size > 0 ? nlohmann::json{{"size", d.size}, {"thickness", d.thickness}, {"average_edge", d.average_edge},
                                    {"tet_budget_bound", d.tet_budget_bound}}
                   : nlohmann::json(nullptr);
  }
  j["output"] = {{"vertices", row.vertices},
                 {"hexahedra", cells(CellType::Hex)},
                 {"prisms", cells(CellType::Prism)},
                 {"pyramids", cells(CellType::Pyramid)},
                 {"tetrahedra", cells(CellType::Tet)},
                 {"hnbr", row.hnbr},
                 {"hvol", row.hvol},
                 {"sj_avg", st.sj_mean},
                 {"sj_std", st.sj_stddev},
                 {"sj_min", st.sj_min}};
  j["hausdorff"] = {{"dist1", {row.dist1[0], row.dist1[1]}},
                    {"dist2", {row.dist2[0], row.dist2[1]}},
                    {"unit", "percent of the bounding-box diagonal"},
                    {"bbox_diagonal", r.remesh.bbox_diagonal}};
  j["singular_tets"] = {{"ff", r.pointset.ff_singular_tets}, {"pgp", r.pointset.pgp_singular_tets}};
  j["timings_s"] = {{"tet_input", row.tet_input},     {"frame_field", row.frame_field},
                    {"curl_correction", row.curl_correction}, {"pgp", row.pgp},
                    {"pointset", row.pointset},       {"refine", row.refine},
                    {"tet2hex", row.tet2hex},         {"total", row.total}};
  nlohmann::json t;
  for (int s = 0; s < graph::kNumStages; ++s)
    t[graph::stage_name(static_cast<graph::Stage>(s))] = r.seconds[static_cast<std::size_t>(s)];
  j["stage_timings_s"] = t;
  // Inside the refinement and T' stages (issue 6's profile).
  j["substage_timings_s"] = {{"restricted_delaunay", r.remesh.restricted_delaunay_seconds},
                             {"hausdorff_distances", r.remesh.distance_seconds},
                             {"tetgen_t_prime", r.tprime.tetgen_seconds}};
  // The refinement's Delaunay slabs follow the thread count (the tets do not).
  j["delaunay_slabs"] = {{"slabs", r.remesh.delaunay_slabs},
                         {"merged_points", r.remesh.delaunay_merged_points},
                         {"fallback_rounds", r.remesh.delaunay_fallbacks}};
  j["peak_memory_bytes"] = r.peak_memory_bytes;
  j["threads"] = oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism);
  j["options"] = options;
  // The details of every stage.
  j["target_size"] = r.target_size;
  j["frame_field"] = frame_field_json(r.field);
  j["point_set"] = point_set_json(r.pointset);
  j["refinement"] = remesh_json(r.remesh);
  j["tprime"] = tprime_json(r.tprime);
  j["tprime"]["volume"] = r.tprime_volume;
  j["recombination"] = recombine_json(st, r.hex_template_names);
  j["recombination"]["candidates"] = r.candidates;
  j["check"] = check_json(r.check);
  return j;
}

void write_failure_report(const std::filesystem::path& path, bool force, const std::string& input,
                          const std::string& error) noexcept {
  try {
    const nlohmann::json j = {{"ok", false}, {"input", input}, {"error", error}};
    io::AtomicFile file(path, force);
    file.write(j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    file.commit();
  } catch (...) {
  }
}

}  // namespace hexflow::apps
