// The machine context a scaling number needs: how long a cache line takes to go from one worker
// thread to another and back. Memory-bound kernels that share data between threads (the
// selection's rows, the dedup's table) scale with it; on this project's VM it moved between
// ~150 and ~450 ns from hour to hour, and their 2-thread efficiency with it.
#pragma once
#include <optional>

namespace hexflow::bench {

/// The median round trip of a cache line between two oneTBB worker threads, in nanoseconds
/// (one thread writes, the other answers, `trips` times, in 5 batches); nullopt when no second
/// thread took part within a second (a 1-thread machine or arena).
std::optional<double> core_round_trip_ns(int trips = 20000);

}  // namespace hexflow::bench
