/// detail: Del(S)|dT by the dual test of every Delaunay facet (algorithms.md 6.3, route B).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "solid_classifier.h"

namespace hexflow::kernels::detail {

/// The restricted Delaunay triangulation of boundary seeds S and the Delaunay data it came from.
///
/// Every Voronoi vertex (circumcentre of a Delaunay tet) is classified once as inside or outside
/// the solid; a Delaunay facet is restricted when its dual Voronoi edge joins an inside vertex to
/// an outside one (or an inside vertex to infinity, for hull facets). Deciding per Voronoi vertex
/// and not per facet is what makes degenerate grid configurations safe: the two facets of a
/// co-circular quad share their dual vertices, so they are taken or rejected together and the
/// result is always a closed, oriented surface (the boundary of the union of inside tets). A
/// dual edge crossing dT twice has equal labels at both ends and is not taken; that is an
/// under-sampled spot, which the Hausdorff refinement fills.
///
/// Grid points are co-spherical and co-planar in groups; rotated grids are so only up to
/// rounding, which gives flat Delaunay tets whose circumcentres are noise. So the
/// combinatorics are computed on seeds moved by a deterministic jitter of amplitude `jitter`
/// (a hash of the seed index; about 1e-6 h): the configuration is then generic, every
/// circumcentre is meaningful, and TetGen's exact predicates decide the rest (algorithms.md
/// 6.2). Outputs refer to seed indices, so callers keep the original coordinates.
struct RestrictedDelaunay {
  /// The jittered seeds the combinatorics were computed on, then the eight far corners (indices
  /// from seeds.size() on; no restricted facet has one).
  std::vector<Vec3> points;
  std::vector<Tet> tets;             ///< Delaunay tets over `points`, positively oriented
  std::vector<Vec3> centres;         ///< circumcentre per tet
  std::vector<std::uint8_t> inside;  ///< 1 where the circumcentre is strictly inside dT
  std::vector<Tri> tris;             ///< restricted facets, over seed indices, oriented outward
  std::vector<index_t> tri_inner;    ///< inside tet of each restricted facet
  std::vector<index_t> tri_outer;    ///< outside tet across it (kInvalid for a hull facet: none, with the corners)
  std::size_t delaunay_slabs = 1;          ///< slabs the Delaunay triangulation was cut into
  std::size_t delaunay_merged_points = 0;  ///< of them, seeds triangulated again across the cuts
  const char* delaunay_fallback = nullptr;  ///< why the slabs were given up, if they were
};

/// Every tet's circumcentre is computed from its vertices in increasing index order, so a tet
/// that a later round finds again (seeds are only appended and keep their jitter) gets bitwise
/// the same centre and the same label, whatever vertex order TetGen returns it in. The
/// Delaunay triangulation of the jittered seeds (and eight far corners) is unique, so the
/// triangles, in their own order, are the same whatever the slab count (slab_delaunay.h) and
/// the thread count; only the tets' order and the indices in tri_inner / tri_outer vary.
RestrictedDelaunay restricted_delaunay(const std::vector<Vec3>& seeds, const SolidClassifier& solid, double jitter);

/// A spot where the restricted triangles are not a 2-manifold: an edge with more than two
/// triangles, or a vertex whose triangles form more than one fan. `tris` are the restricted
/// triangles incident to it (sorted).
struct ManifoldDefect {
  std::vector<index_t> tris;
};
std::vector<ManifoldDefect> find_manifold_defects(const std::vector<Tri>& tris, std::size_t num_vertices);

/// The jitter offset of seed i, each coordinate in [-amplitude, amplitude] (splitmix64 hash).
Vec3 jitter_offset(std::uint64_t i, double amplitude);

/// Where the dual Voronoi edge of restricted facet i crosses dT (bisection between its inside
/// and outside ends, then projection onto dT): the centre of the facet's surface Delaunay
/// ball. Inserting it as a seed is the classic refinement step (it is at the ball's radius from
/// the facet's vertices, the nearest seeds).
Vec3 dual_crossing(const RestrictedDelaunay& rdt, std::size_t i, const SolidClassifier& solid);

}  // namespace hexflow::kernels::detail
