#include "reports.h"

#include <oneapi/tbb/global_control.h>

namespace hexflow::apps {

nlohmann::json point_set_json(const graph::PointSetStage& s) {
  const auto& c = s.curl;
  const auto& p = s.pgp;
  const auto& x = s.points;
  return {
      {"curl_correction",
       {{"closure_rows", c.closure_rows}, {"boundary_rows", c.boundary_rows}, {"curl_before", c.curl_before},
        {"residual_solved", c.residual_solved}, {"residual_clamped", c.residual_clamped},
        {"clamped_edges", c.clamped_edges}, {"cg_iterations", c.iterations}, {"converged", c.converged}}},
      {"pgp",
       {{"locked_unknowns", p.locked_unknowns}, {"component_locks", p.component_locks},
        {"unreliable_vertices", p.unreliable_vertices}, {"cg_iterations", p.iterations},
        {"cg_residual", p.residual}, {"converged", p.converged}}},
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

nlohmann::json pipeline_json(const graph::PipelineResult& r) {
  nlohmann::json j = point_set_json(r.pointset);
  j["input"] = {{"vertices", r.input.mesh.points.size()},
                {"tets", r.input.mesh.tets.size()},
                {"from_surface", r.input.from_surface},
                {"boundary_triangles", r.boundary_triangles}};
  j["target_size"] = r.target_size;
  j["frame_field"] = frame_field_json(r.field);
  j["refinement"] = remesh_json(r.remesh);
  j["tprime"] = tprime_json(r.tprime);
  j["recombination"] = recombine_json(r.recombined.stats, r.hex_template_names);
  j["recombination"]["candidates"] = r.candidates;
  j["output"] = {{"vertices", r.recombined.mesh.points.size()}, {"cells", r.recombined.mesh.num_cells()}};
  nlohmann::json t;
  for (int s = 0; s < graph::kNumStages; ++s)
    t[graph::stage_name(static_cast<graph::Stage>(s))] = r.seconds[static_cast<std::size_t>(s)];
  t["total"] = r.total_seconds;
  j["timings_s"] = t;
  auto sec = [&](graph::Stage s) { return r.seconds[static_cast<std::size_t>(s)]; };
  using graph::Stage;
  // The paper's Table I columns; its "tet2hex" is T' + matching + selection + output.
  j["paper_timings_s"] = {{"t_tet_input", sec(Stage::TetInput)},
                          {"t_frame_field", sec(Stage::FrameField)},
                          {"t_curl_correction", sec(Stage::CurlCorrection)},
                          {"t_pgp", sec(Stage::Pgp)},
                          {"t_pointset", sec(Stage::PointSet)},
                          {"t_refine", sec(Stage::Refinement)},
                          {"t_tet2hex", sec(Stage::TPrime) + sec(Stage::Matching) + sec(Stage::Selection) +
                                            sec(Stage::Output)},
                          {"t_total", r.total_seconds}};
  j["threads"] = oneapi::tbb::global_control::active_value(oneapi::tbb::global_control::max_allowed_parallelism);
  return j;
}

}  // namespace hexflow::apps
