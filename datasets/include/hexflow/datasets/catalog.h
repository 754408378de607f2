/// The model catalog: every model users, tests and benchmarks can generate by name.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::datasets {

struct ModelInfo {
  std::string name;
  std::string description;
  double default_size;  ///< target edge length used when none is given
};

/// All catalog models, in a fixed order.
const std::vector<ModelInfo>& catalog();
/// The model meshed by the README's main command.
std::string_view default_model();

/// A closed, outward-oriented surface of a catalog model, with its exact volume and area
/// (NaN where no closed form exists).
struct ModelSurface {
  TriSurface surface;
  double exact_volume;
  double exact_area;
};

/// Builds model `name` with surface edge length about `size` (<= 0: the model's default).
/// Throws UsageError for an unknown name.
ModelSurface make_model(std::string_view name, double size);

}  // namespace hexflow::datasets
