#include "hexflow/graph/recombine_stage.h"

#include <chrono>

#include "hexflow/engine/spatial_order.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/kernels/recombine/templates.h"

namespace hexflow::graph {

RecombineStage run_recombine_stage(const std::filesystem::path& input, const RecombineStageOptions& options) {
  RecombineStage s;
  s.input = load_tet_input(input, options.input);
  using clock = std::chrono::steady_clock;
  auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  auto t = clock::now();
  const TetAdjacency adj = build_tet_adjacency(s.input.mesh);
  s.seconds_adjacency = since(t);
  t = clock::now();
  const auto candidates = kernels::match_candidates(s.input.mesh, adj, options.params);
  s.seconds_matching = since(t);
  t = clock::now();
  // The selection's lanes are intervals along a space-filling curve: a file's numbering need not be one.
  const std::vector<index_t> rank = morton_vertex_rank(s.input.mesh);
  const auto selected = kernels::select_parallel(s.input.mesh.num_vertices(), candidates, rank);
  s.seconds_selection = since(t);
  t = clock::now();
  s.result = kernels::assemble_hexdom(s.input.mesh, candidates, selected);
  s.seconds_assembly = since(t);
  for (const auto& tp : kernels::templates(CellType::Hex)) s.template_names.push_back(tp.name);
  return s;
}

}  // namespace hexflow::graph
