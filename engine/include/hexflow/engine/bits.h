/// Bit counting for the hot loops of the bitfield kernels.
#pragma once
#include <cstdint>

namespace hexflow {

/// The number of set bits. std::popcount is a call into libgcc on the baseline x86-64 target
/// (no POPCNT instruction assumed); this is a dozen inline instructions.
constexpr int popcount32(std::uint32_t x) {
  x = x - ((x >> 1) & 0x55555555u);
  x = (x & 0x33333333u) + ((x >> 2) & 0x33333333u);
  x = (x + (x >> 4)) & 0x0f0f0f0fu;
  return static_cast<int>((x * 0x01010101u) >> 24);
}

}  // namespace hexflow
