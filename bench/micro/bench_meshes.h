/// Benchmark inputs built once per process: TetGen meshes of catalog models at a requested
/// tet count (the edge length is derived from the model's volume).
#pragma once
#include <cmath>
#include <map>
#include <string>

#include "hexflow/datasets/catalog.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"

namespace hexflow::bench {

/// TetGen mesh of `model` with about `tets` tetrahedra (within ~30%).
inline const TetMesh& catalog_tet_mesh(const std::string& model, std::int64_t tets) {
  static std::map<std::pair<std::string, std::int64_t>, TetMesh> cache;
  const auto key = std::make_pair(model, tets);
  auto it = cache.find(key);
  if (it == cache.end()) {
    const double volume = datasets::make_model(model, 0).exact_volume;
    // A regular tet of edge h has volume h^3 / (6 sqrt 2); TetGen's quality refinement and the
    // boundary grading about double the count (measured on the cylinder).
    const double h = std::cbrt(2.6 * volume * 6 * std::sqrt(2.0) / double(tets));
    kernels::TetrahedralizeParams p;
    p.target_edge = h;
    it = cache.emplace(key, kernels::tetrahedralize_surface(datasets::make_model(model, h).surface, p).mesh).first;
  }
  return it->second;
}

}  // namespace hexflow::bench
