/// `hexflow check` as a function: read a hex-dominant mesh, validate it (kernels/check), and
/// compare its volume with a reference input (tet mesh or closed surface).
#pragma once
#include <filesystem>
#include <optional>

#include "hexflow/kernels/check/mesh_check.h"

namespace hexflow::graph {

struct CheckOptions {
  std::filesystem::path reference;  ///< empty: no volume comparison
  double volume_tolerance = 0.05;   ///< relative; the border is within epsilon h of the input
  /// The tet mesh the cells were recombined from (`hexflow mesh --dump DIR` writes DIR/tprime.mesh):
  /// check that the cells partition it. Empty: no partition check.
  std::filesystem::path tets;
};

struct CheckRun {
  kernels::MeshCheckResult result;
  std::optional<double> reference_volume;
  double seconds = 0;
};

/// Throws InputError for unreadable files and for a mesh without cells (nothing to validate).
CheckRun check_mesh_file(const std::filesystem::path& mesh, const CheckOptions& options);

/// Volume of a reference input: the sum of a tet mesh's cells, or the volume a closed,
/// consistently oriented surface encloses. Throws InputError naming the file otherwise.
double reference_volume(const std::filesystem::path& path);

}  // namespace hexflow::graph
