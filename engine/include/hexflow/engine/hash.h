/// The splitmix64 finalizer (Steele, Lea, Flood 2014): a fixed, platform-independent 64-bit
/// mix, for hashes and for reproducible pseudo-random streams (counter -> value).
#pragma once
#include <cstdint>

namespace hexflow {

constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace hexflow
