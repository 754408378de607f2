#include "hexflow/datasets/catalog.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "hexflow/datasets/csg_parts.h"
#include "hexflow/datasets/orthogonal_solid.h"
#include "hexflow/datasets/primitives.h"
#include "hexflow/engine/errors.h"

namespace hexflow::datasets {

const std::vector<ModelInfo>& catalog() {
  static const std::vector<ModelInfo> models = {
      {"box", "box 2 x 1 x 1: the ideal hex mesh is the lattice", 0.25},
      {"lblock", "L-shaped block 2 x 2 x 1 (a 1 x 1 x 1 corner removed): a concave edge", 0.25},
      {"holed_box", "box 3 x 3 x 1 with a 1 x 1 square through hole: genus 1", 0.25},
      {"cylinder", "cylinder of radius 1 and height 2 (faceted): curved walls, circular sharp edges", 0.2},
      {"tube", "hollow tube, radii 1 and 0.5, height 2: a curved hole, genus 1", 0.2},
  };
  return models;
}

const std::vector<ModelInfo>& all_models() {
  static const std::vector<ModelInfo> models = [] {
    std::vector<ModelInfo> v = catalog();
    for (const auto& p : csg_parts()) v.push_back({p.name, p.description, p.default_size});
    return v;
  }();
  return models;
}

std::string_view default_model() { return "lblock"; }

namespace {
const ModelInfo& find_model(std::string_view name) {
  for (const auto& m : all_models())
    if (m.name == name) return m;
  std::string names;
  for (const auto& m : all_models()) names += (names.empty() ? "" : ", ") + m.name;
  throw UsageError("unknown model '" + std::string(name) + "' (catalog: " + names + ")");
}

std::string count_text(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}
}  // namespace

void check_model_size(std::string_view name, double size, bool tets) {
  const ModelInfo& info = find_model(name);
  const double h = size > 0 ? size : info.default_size;
  double volume = 0, area = 0;
  if (const CsgPartInfo* part = find_csg_part(name)) {
    volume = part->volume;
    area = 12 * std::cbrt(volume * volume);
  } else if (name == "cylinder" || name == "tube") {
    const FacetedMeasures m = cylinder_measures({1, 2, name == "tube" ? 0.5 : 0}, h);
    volume = m.volume;
    area = m.area;
  } else {
    volume = name == "box" ? 2 : name == "lblock" ? 3 : 8;
    area = name == "box" ? 10 : name == "lblock" ? 14 : 32;
  }
  const double triangles = area / (std::sqrt(3.0) / 4 * h * h);  // equilateral ones of edge h
  const double regular_tets = volume / (h * h * h / (6 * std::sqrt(2.0)));
  const double limit = 4e8;
  const std::string at = "model '" + std::string(name) + "' at size " + count_text(h);
  if (!(triangles <= limit))
    throw GeometryError(at + " would have about " + count_text(triangles) +
                        " surface triangles (more than 400 million): choose a larger size");
  if (tets && !(regular_tets <= limit))
    throw GeometryError(at + " would make about " + count_text(regular_tets) +
                        " tets (more than 400 million): choose a larger size");
}

ModelSurface make_model(std::string_view name, double size) {
  const ModelInfo* info = &find_model(name);
  const double h = size > 0 ? size : info->default_size;
  check_model_size(name, h, false);
  ModelSurface out;
  if (const CsgPartInfo* part = find_csg_part(name)) {
    CsgSurface csg = make_csg_surface(name, h);
    out.surface = std::move(csg.surface);
    out.exact_volume = out.exact_area = std::numeric_limits<double>::quiet_NaN();
    out.reference_volume = part->volume_at(csg.voxel);
    out.voxel = csg.voxel;
    return out;
  }
  if (name == "cylinder" || name == "tube") {
    const CylinderSpec spec{1, 2, name == "tube" ? 0.5 : 0};
    out.surface = cylinder_surface(spec, h);
    const FacetedMeasures m = cylinder_measures(spec, h);
    out.exact_volume = m.volume;
    out.exact_area = m.area;
    out.reference_volume = out.exact_volume;
    return out;
  }
  OrthogonalSolid solid;
  if (name == "box") {
    solid = {{0, 2}, {0, 1}, {0, 1}, [](std::size_t, std::size_t, std::size_t) { return true; }};
    out.exact_volume = 2;
    out.exact_area = 10;
  } else if (name == "lblock") {
    solid = {{0, 1, 2}, {0, 1, 2}, {0, 1}, [](std::size_t i, std::size_t j, std::size_t) { return !(i == 1 && j == 1); }};
    out.exact_volume = 3;
    out.exact_area = 2 * 3 + 8;  // top and bottom L (3 each) + perimeter 8 x height 1
  } else {  // holed_box
    solid = {{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1}, [](std::size_t i, std::size_t j, std::size_t) { return !(i == 1 && j == 1); }};
    out.exact_volume = 8;
    out.exact_area = 2 * 8 + 12 + 4;  // top/bottom, outer walls, hole walls
  }
  out.surface = orthogonal_solid_surface(solid, h);
  out.reference_volume = out.exact_volume;
  return out;
}

}  // namespace hexflow::datasets
