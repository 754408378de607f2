/// Removal of zero-area triangles from a closed surface by edge flips.
#pragma once
#include <cstddef>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow {

/// Flips the longest edge of every zero-area triangle of a closed, oriented, manifold surface.
///
/// Points of P come on a warped grid, so three boundary seeds can be exactly collinear; their
/// restricted facet (decided on jittered seeds) then has zero area, which TetGen refuses
/// (kernels/remesh calls this on its border). For
/// collinear a, b, c with c between a and b, the triangles (a,b,c) and (b,a,d) across ab
/// become (c,a,d) and (b,c,d): the same point set of the surface (the removed tet abcd is
/// flat), still closed and oriented. A flip is skipped where edge cd already exists (it would
/// make the surface non-manifold). Serial in triangle order (such triangles are rare), so the
/// result is the same at any thread count. Returns the number of flips made; triangles that
/// stay degenerate are left for the caller's surface check to report.
std::size_t flip_degenerate_triangles(const std::vector<Vec3>& points, std::vector<Tri>& tris);

}  // namespace hexflow
