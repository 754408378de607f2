/// detail: TetGen's predicate set-up, shared by concurrent runs (tetgen_exactinit.cpp).
#pragma once
#include <cstdint>

namespace hexflow::kernels::detail {

/// How many times TetGen has called exactinit() in this process, counted by hexflow's
/// definition. Unchanged by a TetGen run only where that definition did not take TetGen's
/// place; concurrent runs are then not safe (run_tetgen_delaunays checks).
std::uint64_t tetgen_exactinit_calls();

}  // namespace hexflow::kernels::detail
