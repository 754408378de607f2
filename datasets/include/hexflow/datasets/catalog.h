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

/// The exact primitive models (box, lblock, holed_box, cylinder, tube), in a fixed order: their
/// surfaces have closed-form volume and area (exact_volume, exact_area).
const std::vector<ModelInfo>& catalog();
/// Every model `make_model` knows: catalog() followed by the CSG parts of csg_parts.h (bracket,
/// flange, gear, elbow, thin_wall, engine_block), whose surfaces come from a voxel level set.
const std::vector<ModelInfo>& all_models();
/// The model meshed by the README's main command.
std::string_view default_model();

/// A closed, outward-oriented surface of a catalog model, with its exact volume and area
/// (NaN where no closed form exists: the CSG parts, whose surface only approximates the solid).
struct ModelSurface {
  TriSurface surface;
  double exact_volume;
  double exact_area;
  /// Volume of the ideal solid the surface stands for: exact_volume for the primitives, the CSG
  /// solid's volume for the parts (closed form, or numerical for the engine block).
  double reference_volume = 0;
  /// Voxel size of a CSG part's level set (0 for the primitives).
  double voxel = 0;
};

/// Refuses, before any work, a size at which model `name` would have more than 400 million
/// surface triangles, or (tets) more than 400 million tets: a GeometryError naming the model.
/// From the model's volume and area, known in closed form (the CSG parts' area estimated from
/// their volume: twice a cube's of that volume). UsageError for an unknown name.
void check_model_size(std::string_view name, double size, bool tets);

/// Builds model `name` (any of all_models()) with surface edge length about `size` (<= 0: the
/// model's default). Throws UsageError for an unknown name; GeometryError where check_model_size
/// refuses the size; InternalError if a CSG part gives
/// no valid surface at that size.
ModelSurface make_model(std::string_view name, double size);

}  // namespace hexflow::datasets
