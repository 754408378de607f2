/// detail: the only bridge to TetGen's API (tetgen.h is included by tetgen_adapter.cpp alone).
#pragma once
#include <optional>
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
/// into GeometryError (bad input) or InternalError (TetGen failure); a failed TetGen assertion
/// (tetgen_assert.cpp) is retried with the points in up to 3 other fixed orders, then is a
/// GeometryError. Serialized: TetGen keeps global state in its predicates, so calls never overlap.
/// TetGen removes the tets of the regions holding a hole point (the voids of cavity shells).
TetgenRun run_tetgen_plc(const std::vector<Vec3>& points, const std::vector<Tri>& triangles, const std::string& switches,
                         const std::vector<Vec3>& holes = {});

/// Whether the points span 3-D (exact: some point is off the plane of a non-collinear triple).
bool points_span_3d(const std::vector<Vec3>& points);

/// Delaunay tetrahedralization of a point set (no -p; switches "QJ": quiet, keep every input
/// point so that tet vertices are input indices; duplicated points stay unreferenced). Exact
/// predicates with symbolic perturbation choose among co-spherical configurations, so the
/// result is a deterministic function of the points. Serialized like run_tetgen_plc; a failed
/// TetGen assertion is a GeometryError (no retry: the seeds come jittered).
std::vector<Tet> run_tetgen_delaunay(const std::vector<Vec3>& points);

/// The Delaunay tetrahedralizations of several point sets at once, each the set of tets
/// run_tetgen_delaunay gives (TetGen's predicates without their static filter), in an order that
/// may differ; nullopt where a set's run failed. The runs overlap where
/// tetgen_runs_concurrently(), else they run one after the other.
std::vector<std::optional<std::vector<Tet>>> run_tetgen_delaunays(const std::vector<std::vector<Vec3>>& sets);

/// Whether TetGen runs may overlap in this process: hexflow's exactinit() has taken TetGen's
/// place (it has where the executable exports it, as the linker does for a symbol a shared
/// library calls through its PLT).
bool tetgen_runs_concurrently();

}  // namespace hexflow::kernels::detail
