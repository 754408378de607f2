/// Index types: every mesh entity is named by a 32-bit id, checked where it enters.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

namespace hexflow {

using index_t = std::uint32_t;
using VertId = index_t;   ///< vertex id, 0 <= v < num_vertices()
using TetId = index_t;    ///< tetrahedron id, 0 <= t < num_tets()
using FacetId = index_t;  ///< tet facet id, 4*t + local facet (facet lf is opposite local vertex lf)

inline constexpr index_t kInvalid = std::numeric_limits<index_t>::max();
/// Sentinels for TetAdjacency::opposite (distinct so a border is never mistaken for a defect).
inline constexpr index_t kBorder = std::numeric_limits<index_t>::max();
inline constexpr index_t kNonManifold = std::numeric_limits<index_t>::max() - 1;
/// Largest count of any entity; facet ids (4 per tet) must stay below the sentinels.
inline constexpr std::size_t kMaxEntities = (std::size_t{1} << 31) - 1;
inline constexpr std::size_t kMaxTets = (std::numeric_limits<index_t>::max() - 2) / 4;

/// Converts a size to index_t, throwing InternalError if it does not fit below the sentinels.
index_t checked_index(std::size_t n, std::string_view what);

inline constexpr FacetId facet_of(TetId t, unsigned lf) { return 4 * t + lf; }
inline constexpr TetId tet_of(FacetId f) { return f / 4; }
inline constexpr unsigned local_of(FacetId f) { return f % 4; }

}  // namespace hexflow
