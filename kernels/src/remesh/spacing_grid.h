/// detail: a hash grid that answers "is p farther than d from every point inserted so far?".
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hexflow/engine/geometry.h"

namespace hexflow::kernels::detail {

class SpacingGrid {
 public:
  explicit SpacingGrid(double spacing) : spacing_(spacing), inv_(1.0 / spacing) {}

  /// True if no inserted point is within `spacing` of p (27 neighbouring cells).
  bool far_from_all(const Vec3& p) const { return far_from_all(p, spacing_); }
  /// The same for a radius up to the spacing.
  bool far_from_all(const Vec3& p, double radius) const {
    const Cell c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(key({c.x + dx, c.y + dy, c.z + dz}));
          if (it == cells_.end()) continue;
          for (const Vec3& q : it->second)
            if ((q - p).squaredNorm() <= radius * radius) return false;
        }
    return true;
  }
  void insert(const Vec3& p) { cells_[key(cell_of(p))].push_back(p); }

 private:
  struct Cell {
    std::int64_t x, y, z;
  };
  Cell cell_of(const Vec3& p) const {
    auto axis = [&](double x) {  // clamped so that the conversion is always defined
      return static_cast<std::int64_t>(std::clamp(std::floor(x * inv_), -1e15, 1e15));
    };
    return {axis(p.x()), axis(p.y()), axis(p.z())};
  }
  // 21 bits per axis: cells of the same key are merged beyond that range, which only costs a
  // few extra distance tests.
  static std::uint64_t key(const Cell& c) {
    constexpr std::uint64_t kMask = (1u << 21) - 1;
    return (static_cast<std::uint64_t>(c.x) & kMask) | ((static_cast<std::uint64_t>(c.y) & kMask) << 21) |
           ((static_cast<std::uint64_t>(c.z) & kMask) << 42);
  }
  double spacing_, inv_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;
};

}  // namespace hexflow::kernels::detail
