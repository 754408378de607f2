/// The CSG part definitions: an SDF tree and a bounding box per part (private).
#pragma once
#include <string_view>

#include "csg/sdf.h"
#include "hexflow/datasets/csg_parts.h"

namespace hexflow::datasets::csg {

struct PartDefinition {
  CsgPartInfo info;
  BoundingBox bounds;  ///< of the solid (the sampler adds its band)
  SdfPtr sdf;
  /// Optional coarser level of detail (small features left out), used above info.detail_voxel.
  SdfPtr coarse_sdf = nullptr;

  const SdfPtr& sdf_at(double voxel) const { return coarse_sdf && voxel > info.detail_voxel ? coarse_sdf : sdf; }
};

/// nullptr for an unknown name.
const PartDefinition* find_part(std::string_view name);
const std::vector<PartDefinition>& part_definitions();

}  // namespace hexflow::datasets::csg
