// libFuzzer target: `hexflow mesh` end to end on a tiny input — a closed surface when the bytes
// start with "OFF", a Medit tet mesh otherwise. A run must end in a written, checked mesh or a
// clean hexflow::Error; run with -max_len of a few KB so that every input stays tiny.
#include <tbb/global_control.h>

#include <filesystem>

#include "fuzz_support.h"
#include "hexflow/graph/pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hexflow;
  static tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const auto input = fuzz::scratch_file(bytes.starts_with("OFF") ? "input.off" : "input.mesh", bytes);
  graph::PipelineOptions options;
  options.output = input.parent_path() / "output.vtu";
  options.force = true;
  // A surface is tetrahedralized at its own mean edge; a mutated size stays bounded by the
  // per-tet extraction cap, and the memory guard stops what would not be tiny.
  options.max_memory_bytes = std::size_t{2} << 30;
  // A coarse surface's default size within a tiny run (the CLI's budget is a million tets).
  options.input.surface_default_size_tets = 2e4;
  fuzz::run_expecting_clean([&] {
    const graph::PipelineResult r = graph::run_pipeline(input, options);
    fuzz::require(r.check.ok(), "run_pipeline returned a mesh that fails its check");
    fuzz::require(std::filesystem::exists(options.output), "run_pipeline returned without writing the output");
  });
  return 0;
}
