#include "pipeline_runs.h"

#include <oneapi/tbb/global_control.h>

#include <fstream>
#include <iostream>

#include "hexflow/engine/errors.h"

namespace hexflow::bench {

std::array<double, 8> paper_times(const apps::PaperRow& r) {
  return {r.tet_input, r.frame_field, r.curl_correction, r.pgp, r.pointset, r.refine, r.tet2hex, r.total};
}

graph::PipelineResult run_once(const std::filesystem::path& input, double size, int threads, double surface_edge) {
  oneapi::tbb::global_control gc(oneapi::tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  graph::PipelineOptions o;
  o.size = size;
  o.input.surface_target_edge = surface_edge;
  return graph::run_pipeline(input, o);
}

void write_text(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  std::ofstream f(path);
  f << text;
  if (!f) throw OutputError(path + ": cannot write");
  std::cout << "wrote " << path << "\n";
}

}  // namespace hexflow::bench
