#include "hexflow/datasets/model_tets.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "hexflow/engine/errors.h"
#include "hexflow/kernels/tetgen/tetrahedralize.h"

namespace hexflow::datasets {

namespace {

/// Above this target the search first calibrates on a mesh of kProxyTets tets.
constexpr std::size_t kProxyThreshold = 400'000;
constexpr std::size_t kProxyTets = 150'000;

struct Meshed {
  ModelSurface model;
  TetMesh mesh;
};

Meshed mesh_at(std::string_view name, double size, double quality) {
  check_model_size(name, size, true);  // before the surface: that alone can take minutes
  Meshed m{make_model(name, size), {}};
  kernels::TetrahedralizeParams p;
  p.target_edge = size;
  p.radius_edge_ratio = quality;
  m.mesh = kernels::tetrahedralize_surface(m.model.surface, p).mesh;
  return m;
}

double relative_miss(std::size_t tets, std::size_t target) {
  return std::abs(double(tets) / double(target) - 1);
}

/// Next size from the last runs: count ~ size^-b. b from the last two runs of different size
/// (clamped to [1.5, 4.5]: the boundary, not the volume, dominates coarse meshes), else 3.
double corrected_size(const std::vector<ModelTetsRun>& runs, std::size_t target) {
  const ModelTetsRun& last = runs.back();
  double b = 3;
  if (runs.size() >= 2) {
    const ModelTetsRun& prev = runs[runs.size() - 2];
    if (prev.size != last.size && prev.tets != last.tets && prev.tets && last.tets) {
      const double fit = -std::log(double(last.tets) / double(prev.tets)) / std::log(last.size / prev.size);
      if (std::isfinite(fit)) b = std::clamp(fit, 1.5, 4.5);
    }
  }
  return last.size * std::pow(double(std::max<std::size_t>(last.tets, 1)) / double(target), 1 / b);
}

}  // namespace

double size_for_tets(double volume, std::size_t tets) {
  HEXFLOW_ASSERT(volume > 0 && tets > 0);
  return std::cbrt(volume / (kTetVolumeFactor * double(tets)));
}

namespace {

// The size search of make_model_tets and make_surface_tets: `mesh_at(size)` gives the surface
// meshed at that size (a catalog model regenerated, or a fixed surface tetrahedralized).
template <class MeshAt>
ModelTets search_size(const std::string& what, double volume, const ModelTetsParams& params, MeshAt mesh_at) {
  ModelTets out;
  const std::size_t target = params.target_tets;
  double size = size_for_tets(volume, target);
  if (target > kProxyThreshold) {
    const double proxy = size_for_tets(volume, kProxyTets);
    const std::size_t n = mesh_at(proxy).mesh.tets.size();
    out.runs.push_back({proxy, n});
    size = corrected_size(out.runs, target);
  }
  std::optional<Meshed> best;
  double best_miss = 0;
  for (int run = 0; run < params.max_runs; ++run) {
    Meshed m = mesh_at(size);
    const std::size_t n = m.mesh.tets.size();
    out.runs.push_back({size, n});
    const double miss = relative_miss(n, target);
    if (!best || miss < best_miss) {
      best = std::move(m);
      best_miss = miss;
      out.size = size;
    }
    if (best_miss <= params.search_tolerance) break;
    size = corrected_size(out.runs, target);
  }
  if (best_miss > params.accept_tolerance) {
    std::string tried;
    for (const ModelTetsRun& r : out.runs)
      tried += (tried.empty() ? "" : ", ") + std::to_string(r.tets) + " at " + std::to_string(r.size);
    throw GeometryError(what + ": no size gives " + std::to_string(target) + " tets within " +
                        std::to_string(int(100 * params.accept_tolerance)) + "% (closest: " +
                        std::to_string(best->mesh.tets.size()) + " tets at size " + std::to_string(out.size) +
                        "; tried " + tried + "; the surface alone may need more tets)");
  }
  out.model = std::move(best->model);
  out.mesh = std::move(best->mesh);
  return out;
}

// One mesh at `size`, no search.
template <class MeshAt>
ModelTets one_run(double size, MeshAt mesh_at) {
  ModelTets out;
  Meshed m = mesh_at(size);
  out.runs.push_back({size, m.mesh.tets.size()});
  out.model = std::move(m.model);
  out.mesh = std::move(m.mesh);
  out.size = size;
  return out;
}

}  // namespace

ModelTets make_model_tets(std::string_view name, const ModelTetsParams& params) {
  auto at = [&](double size) { return mesh_at(name, size, params.radius_edge_ratio); };
  if (params.target_tets == 0)
    return one_run(params.size > 0 ? params.size : [&] {
      for (const auto& m : all_models())
        if (m.name == name) return m.default_size;
      return 0.0;  // unknown: make_model throws
    }(), at);
  const double volume = make_model(name, 0).reference_volume;  // also validates the name
  return search_size("model '" + std::string(name) + "'", volume, params, at);
}

ModelTets make_surface_tets(const TriSurface& surface, const ModelTetsParams& params) {
  const SurfaceCheck check = check_surface(surface);
  if (!check.is_closed_solid_boundary()) throw GeometryError("the surface does not bound a solid: " + check.first_problem());
  if (!(check.signed_volume > 0)) throw GeometryError("the surface is oriented inwards (negative volume)");
  const ModelSurface model{surface, check.signed_volume, std::nan(""), check.signed_volume, 0};
  auto at = [&](double size) {
    kernels::TetrahedralizeParams p;
    p.target_edge = size;
    p.radius_edge_ratio = params.radius_edge_ratio;
    return Meshed{model, kernels::tetrahedralize_surface(surface, p).mesh};
  };
  if (params.target_tets == 0) return one_run(params.size > 0 ? params.size : average_edge_length(surface), at);
  return search_size("the surface", check.signed_volume, params, at);
}

}  // namespace hexflow::datasets
