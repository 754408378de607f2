/// detail: the only bridge to TetGen's API (tetgen.h is included by tetgen_adapter.cpp alone).
#pragma once
#include <string>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow::kernels::detail {

/// A piecewise-linear complex of triangles, and what TetGen made of it.
struct TetgenRun {
  std::vector<Vec3> points_out;
  std::vector<Tet> tets_out;
};

/// Runs tetrahedralize(switches) on the PLC (points, triangles). TetGen's errors are turned
/// into GeometryError (bad input) or InternalError (TetGen failure). Serialized: TetGen keeps
/// global state in its predicates, so calls never overlap.
TetgenRun run_tetgen_plc(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const std::string& switches);

}  // namespace hexflow::kernels::detail
