/// The two-sided Hausdorff distance between two triangle surfaces, by sampling: what `hexflow
/// check --ref` measures between a mesh's boundary and its input's.
#pragma once
#include <cstddef>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::kernels {

struct SurfaceDistances {
  double to_reference = 0;    ///< max over the samples of `surface` of the distance to `reference`
  double from_reference = 0;  ///< max over the samples of `reference` of the distance to `surface`
  std::size_t samples = 0, reference_samples = 0;
  double spacing = 0;  ///< the sample spacing used: the one asked for, or more (below)
};

/// Each surface sampled with neighbouring samples at most `spacing` apart (its corners
/// included), each sample's exact distance to the other surface (bounding-volume tree). Between
/// samples the true distance can exceed the maximum by at most `spacing`. Deterministic. A
/// triangle longer than 9999 x `spacing` (a CAD export's strip against a fine mesh) would need
/// about 5e7 samples on its own: the spacing is then raised to its longest edge / 9999, and so
/// far that both surfaces take about `max_samples` at most (6e7: 1.4 GB).
SurfaceDistances surface_distances(const TriSurface& surface, const TriSurface& reference, double spacing,
                                   double max_samples = 6e7);

}  // namespace hexflow::kernels
