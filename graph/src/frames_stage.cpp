#include "hexflow/graph/frames_stage.h"

#include <chrono>

#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/graph/size_field.h"

namespace hexflow::graph {

FrameStage run_frame_stage(const std::filesystem::path& input, const FrameStageOptions& options) {
  FrameStage s;
  TetInputOptions in = options.input;
  if (in.surface_max_default_edge <= 0 && options.size > 0) in.surface_max_default_edge = options.size;  // as the pipeline
  if (!options.size_field.empty()) in.surface_default_size_tets = 0;
  s.input = load_tet_input(input, in);
  const auto t0 = std::chrono::steady_clock::now();
  kernels::FrameFieldParams params;
  params.size = options.size > 0 ? options.size : s.input.default_size.size;
  if (!options.size_field.empty()) params.vertex_size = evaluate_size_field(options.size_field, s.input.mesh);
  s.field = kernels::compute_frame_field(s.input.mesh, s.input.adjacency, params);
  s.seconds_frame_field = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

io::VtuFields frame_field_vtu(const kernels::FrameFieldResult& field, std::size_t num_tets) {
  io::VtuFields f;
  const std::size_t nv = field.rotation.size();
  for (int a = 0; a < 3; ++a) {
    io::VtuArray axis{"axis" + std::to_string(a), 3, std::vector<double>(3 * nv)};
    for (std::size_t v = 0; v < nv; ++v)
      for (int d = 0; d < 3; ++d) axis.values[3 * v + d] = field.size[v] * field.rotation[v](d, a);
    f.point_data.push_back(std::move(axis));
  }
  f.point_data.push_back({"size", 1, field.size});
  io::VtuArray kind{"kind", 1, std::vector<double>(nv)};
  for (std::size_t v = 0; v < nv; ++v) kind.values[v] = static_cast<double>(field.kind[v]);
  f.point_data.push_back(std::move(kind));
  io::VtuArray singular{"ff_singular", 1, std::vector<double>(num_tets, 0.0)};
  for (TetId t : field.singular_tets) singular.values[t] = 1;
  f.cell_data.push_back(std::move(singular));
  return f;
}

}  // namespace hexflow::graph
