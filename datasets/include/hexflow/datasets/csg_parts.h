/// CAD-like parts built by constructive solid geometry on signed distance fields, sampled on an
/// OpenVDB narrow-band level set and meshed with OpenVDB's volume-to-mesh. OpenVDB stays
/// private to hexflow_datasets: this header holds only hexflow types.
///
/// Pipeline (make_csg_surface): analytic CSG tree -> narrow band of 3 voxels on each side
/// (blocks of 8^3 voxels far from the surface skipped, inside filled by OpenVDB's signed flood
/// fill) -> tools::volumeToMesh -> quads split along their shorter
/// diagonal -> weld exact duplicates, drop triangles with a repeated vertex -> canonical order
/// -> checked (closed, manifold, oriented, one component, no self-intersection, positive
/// volume). A failed check re-meshes at isovalues +-0.02, +-0.05, +-0.1 voxel; if every try
/// fails it throws InternalError. Sharp CSG edges come out chamfered at the voxel scale.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "hexflow/engine/surface_mesh.h"

namespace hexflow::datasets {

struct CsgPartInfo {
  std::string name;
  std::string description;
  double default_size;  ///< target edge length when none is given
  double max_voxel;     ///< coarsest voxel that resolves the part's thinnest feature (~1/2.5 of it)
  double volume;        ///< volume of the ideal CSG solid (closed form, or numerical where noted)
  bool volume_is_closed_form;
  /// Parts with two levels of detail leave their small features out at voxels above this
  /// (infinity: one level); coarse_volume is then the solid's volume.
  double detail_voxel = std::numeric_limits<double>::infinity();
  double coarse_volume = std::numeric_limits<double>::quiet_NaN();
  /// volumeToMesh adaptivity reached at sizes >= (1 + 2 max_adaptivity) max_voxel. 0.6 by default:
  /// at 0.8 the gear's surface passes every check but TetGen does not finish on it.
  double max_adaptivity = 0.6;

  /// Volume of the solid meshed at `voxel` (the level of detail it selects).
  double volume_at(double voxel) const { return voxel > detail_voxel ? coarse_volume : volume; }
  /// The voxel a surface of target edge `size` is meshed with: min(size, max_voxel).
  double voxel_for(double size) const { return size < max_voxel ? size : max_voxel; }
};

/// The CSG parts, in a fixed order: bracket, flange, gear, elbow, thin_wall, engine_block.
const std::vector<CsgPartInfo>& csg_parts();
/// nullptr if `name` is not a CSG part.
const CsgPartInfo* find_csg_part(std::string_view name);

struct CsgSurface {
  TriSurface surface;     ///< closed, manifold, outward, canonical vertex/triangle order
  double voxel = 0;       ///< voxel size used: min(size, max_voxel)
  double adaptivity = 0;  ///< volumeToMesh adaptivity: 0 unless size > max_voxel
  double isovalue = 0;    ///< the isovalue (world units) of the accepted try
  int attempts = 0;       ///< meshing tries (1 if the first was clean)
  std::size_t quads = 0;  ///< quads and triangles returned by volumeToMesh for the accepted try
  std::size_t vdb_triangles = 0;
  std::size_t dropped_triangles = 0;  ///< with a repeated vertex after welding
  std::size_t welded_vertices = 0;    ///< exact duplicate points merged
  std::size_t collapsed_edges = 0;    ///< needle edges of an adaptive mesh collapsed
  std::size_t flipped_edges = 0;      ///< cap triangles' longest edges flipped
};

/// Meshes part `name` with voxel min(size, max_voxel) (size <= 0: the part's default) and
/// volumeToMesh adaptivity 0, or min(max_adaptivity, (size / voxel - 1) / 2) where size > max_voxel (flat
/// regions merged into larger polygons, so that coarse sizes give coarse surfaces; the slivers
/// that merging leaves, needle edges and caps, are collapsed and flipped away). Output is
/// deterministic (same bytes at any thread count). Throws UsageError for an unknown name,
/// InternalError if no try gives a valid surface.
CsgSurface make_csg_surface(std::string_view name, double size);

/// Volume of the ideal solid by numerical integration of the CSG distance on a grid of cells of
/// size `cell` (the occupancy of a cell is clamp(1/2 - d/cell, 0, 1)): a check of the closed
/// forms, and the reference of parts without one. O((extent / cell)^3) evaluations.
/// `voxel` selects the level of detail as make_csg_surface does (0: the full detail).
double integrate_csg_volume(std::string_view name, double cell, double voxel = 0);

}  // namespace hexflow::datasets
