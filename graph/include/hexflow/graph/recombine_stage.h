/// Runs tet-to-hex recombination on a tet mesh file (tet input, matching, selection, assembly),
/// timing each step; the app calls this and never the kernels directly.
#pragma once
#include <filesystem>

#include "hexflow/graph/tet_input.h"
#include "hexflow/kernels/recombine/recombine.h"

namespace hexflow::graph {

struct RecombineStageOptions {
  TetInputOptions input;
  kernels::RecombineParams params;
};

struct RecombineStage {
  TetInput input;
  kernels::RecombineResult result;
  std::vector<std::string> template_names;  ///< per hex template class, as in stats.hex_template_use
  double seconds_adjacency = 0, seconds_matching = 0, seconds_selection = 0, seconds_assembly = 0;
};

RecombineStage run_recombine_stage(const std::filesystem::path& input, const RecombineStageOptions& options);

}  // namespace hexflow::graph
