/// Size fields given on the command line: a file of per-vertex sizes, or an expression.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "hexflow/engine/tet_mesh.h"

namespace hexflow::graph {

/// Evaluates a size-field specification at every vertex of `mesh`:
///  - "linear:AXIS:H0:H1" (AXIS x, y or z): h varies linearly from H0 at the smallest coordinate
///    of the mesh along AXIS to H1 at the largest (the paper's Fig. 16);
///  - otherwise a path to a text file with one positive size per vertex ('#' comments allowed).
/// Throws UsageError for a malformed expression, InputError for a bad file, and for any value
/// that is not a positive finite number. A file lists the sizes in the numbering of the mesh
/// file; `file_vertex` maps `mesh`'s vertices to it where the two differ (TetInput::file_vertex).
std::vector<double> evaluate_size_field(const std::string& spec, const TetMesh& mesh,
                                        std::span<const index_t> file_vertex = {});

}  // namespace hexflow::graph
