/// Runs the pipeline up to the frame field (tet input, then stage 1), timing each stage.
#pragma once
#include <filesystem>
#include <string>

#include "hexflow/engine/io/mesh_io.h"
#include "hexflow/graph/tet_input.h"
#include "hexflow/kernels/frames/frame_field.h"

namespace hexflow::graph {

struct FrameStageOptions {
  TetInputOptions input;
  double size = 0;          ///< target hex edge (0: average input edge length)
  std::string size_field;   ///< see evaluate_size_field; overrides `size` when not empty
};

struct FrameStage {
  TetInput input;
  kernels::FrameFieldResult field;
  double seconds_frame_field = 0;
};

FrameStage run_frame_stage(const std::filesystem::path& input, const FrameStageOptions& options);

/// The field as VTU fields: per vertex the three scaled axes, the size and the vertex kind
/// (0 interior, 1 normal-constrained, 2 locked); per tet the FF-singular flag.
io::VtuFields frame_field_vtu(const kernels::FrameFieldResult& field, std::size_t num_tets);

}  // namespace hexflow::graph
