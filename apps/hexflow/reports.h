/// detail: JSON sections shared by the reports of several subcommands.
#pragma once
#include <nlohmann/json.hpp>

#include <exception>
#include <filesystem>
#include <string>

#include "hexflow/graph/check_stage.h"
#include "hexflow/graph/pipeline.h"
#include "hexflow/graph/pointset_stage.h"

namespace hexflow::apps {

nlohmann::json point_set_json(const graph::PointSetStage& s);
nlohmann::json frame_field_json(const kernels::FrameFieldResult& f);
nlohmann::json remesh_json(const kernels::RemeshResult& r);
nlohmann::json tprime_json(const kernels::TPrimeResult& t);
nlohmann::json recombine_json(const kernels::RecombineStats& s, const std::vector<std::string>& template_names);
nlohmann::json check_json(const kernels::MeshCheckResult& c);
nlohmann::json check_json(const graph::CheckRun& run);

/// "note: ..." naming the default hex size a coarse surface got (graph::SurfaceDefaultSize), with
/// a newline; "" where none was applied.
std::string coarse_surface_size_note(const graph::TetInput& input);

/// One row in the columns of the paper's Table I.
struct PaperRow {
  std::size_t vertices = 0;  ///< of the output mesh (referenced by a cell)
  double hnbr = 0, hvol = 0;  ///< percent
  double sj_avg = 0, sj_std = 0;
  std::array<double, 2> dist1{}, dist2{};  ///< [M -> dT, dT -> M], percent of the bbox diagonal
  double tet_input = 0, frame_field = 0, curl_correction = 0, pgp = 0, pointset = 0, refine = 0, tet2hex = 0,
         total = 0;
};
PaperRow paper_row(const graph::PipelineResult& r);

/// The whole pipeline: the keys of issue 8 (input, output, hausdorff, singular_tets, timings_s
/// in the paper's columns, peak_memory_bytes, threads, options), then every stage's details.
nlohmann::json pipeline_json(const graph::PipelineResult& r, const nlohmann::json& options);

/// The report of a run that failed: {"ok": false, "input", "error": the one-line message}, so
/// that a script reading the report never takes an older run's file for this one's (every
/// report of a run that worked has "ok": true). Errors writing it are swallowed: the run's own
/// error is the one to report.
void write_failure_report(const std::filesystem::path& path, bool force, const std::string& input,
                          const std::string& error) noexcept;

/// body(), writing the failure report if it throws and a report was asked for. Called after the
/// report's path was checked writable, so that it never replaces a file the user did not give up.
template <class F>
auto reporting_failure(const std::string& report, bool force, const std::string& input, F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    if (!report.empty()) write_failure_report(report, force, input, e.what());
    throw;
  }
}

}  // namespace hexflow::apps
