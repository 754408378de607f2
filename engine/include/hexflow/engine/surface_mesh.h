/// TriSurface: a triangle surface as flat arrays, its extraction from a tet mesh, and its checks.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "hexflow/engine/geometry.h"
#include "hexflow/engine/tet_adjacency.h"
#include "hexflow/engine/tet_mesh.h"

namespace hexflow {

/// Triangles are oriented counter-clockwise seen from outside (right-hand normal points out).
struct TriSurface {
  std::vector<Vec3> points;  ///< #V
  std::vector<Tri> tris;     ///< #F x 3

  index_t num_vertices() const { return static_cast<index_t>(points.size()); }
  index_t num_triangles() const { return static_cast<index_t>(tris.size()); }
};

/// The border facets of a tet mesh as an outward-oriented surface with its own compact vertex
/// numbering; volume_vertex[v] is the tet-mesh vertex of surface vertex v. Deterministic order:
/// triangles by facet id, vertices by first use.
struct BoundarySurface {
  TriSurface surface;
  std::vector<VertId> volume_vertex;
};
BoundarySurface extract_boundary(const TetMesh& mesh, const TetAdjacency& adjacency);

/// Topological and geometric census of a triangle surface.
struct SurfaceCheck {
  std::size_t num_edges = 0;
  std::size_t border_edges = 0;          ///< edges used by one triangle (holes)
  std::size_t nonmanifold_edges = 0;     ///< edges used by three or more triangles
  std::size_t misoriented_edges = 0;     ///< manifold edges used twice in the same direction
  std::size_t nonmanifold_vertices = 0;  ///< vertices whose triangle fan is not one disk/half-disk
  std::size_t degenerate_triangles = 0;  ///< repeated vertex or zero area
  std::size_t duplicate_triangles = 0;   ///< same vertex set as another triangle
  std::size_t unreferenced_vertices = 0;
  std::size_t components = 0;            ///< edge-connected triangle components
  double signed_volume = 0;              ///< enclosed volume (meaningful only when closed)
  double area = 0;
  /// The first of each problem found (smallest edge key, vertex or triangle id), to name a place
  /// in error messages; kInvalid where there is none.
  std::array<index_t, 2> first_border_edge{kInvalid, kInvalid};
  std::array<index_t, 2> first_nonmanifold_edge{kInvalid, kInvalid};
  std::array<index_t, 2> first_misoriented_edge{kInvalid, kInvalid};
  index_t first_nonmanifold_vertex = kInvalid;
  index_t first_degenerate_triangle = kInvalid;
  index_t first_duplicate_triangle = kInvalid;  ///< the one with the larger id of a duplicated pair

  bool closed() const { return border_edges == 0; }
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  bool oriented() const { return misoriented_edges == 0; }
  /// True if the surface bounds a solid: closed, manifold, oriented, no degenerate triangles.
  bool is_closed_solid_boundary() const {
    return closed() && manifold() && oriented() && degenerate_triangles == 0 && duplicate_triangles == 0;
  }
  /// First problem in words, with where it is ("12 border edges (the surface is open), the first
  /// between vertices 3 and 17"; 0-based ids), or "" if none.
  std::string first_problem() const;
};
SurfaceCheck check_surface(const TriSurface& surface);

/// True if triangle abc has (numerically) zero area: |ab x ac| <= 8 eps |ab| |ac|, which also
/// covers repeated positions. The criterion check_surface counts as "degenerate".
bool is_degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c);

/// Two vertices that triangles use, at exactly the same position (the first such pair in
/// position order, the smaller id first), or {kInvalid, kInvalid}. On a closed manifold surface
/// such a pair is a point where the solid touches itself (two shells meeting at a corner or an
/// edge through vertices of their own): the topology does not see it, and TetGen merges them.
std::array<index_t, 2> first_coincident_vertices(const TriSurface& surface);

/// Reverses every triangle (outward <-> inward).
void flip_orientation(TriSurface& surface);

/// Mean length of the surface's unique edges.
double average_edge_length(const TriSurface& surface);

/// Enclosed signed volume (divergence theorem about the bounding box centre, deterministic sum;
/// for a closed surface the apex does not matter).
double enclosed_volume(const TriSurface& surface);

/// Total area of the triangles (deterministic sum).
double surface_area(const TriSurface& surface);

}  // namespace hexflow
