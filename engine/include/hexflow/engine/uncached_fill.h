/// Filling a big array that other cores work on next, without leaving it in the filler's cache.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hexflow {

/// Sets `bytes` bytes at `data` to `value` in parallel, with non-temporal stores where the CPU
/// has them: the lines go to memory instead of staying dirty in the caches of the cores that
/// filled them. Why: a line dirty in another core's cache costs a transfer between the caches,
/// which on some machines (this project's 2-core VM: 350-400 ns) is slower than a read from
/// memory; an array filled by oneTBB's threads in arbitrary pieces and then worked on in other
/// pieces (the selection's lanes) paid that on most of its first reads.
void fill_bytes_uncached(void* data, std::size_t bytes, std::uint8_t value);

}  // namespace hexflow
