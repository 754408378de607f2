/// What the process has used so far (Linux getrusage), for reports and benchmarks.
#pragma once
#include <cstddef>

namespace hexflow {
/// Peak resident set size of this process, in bytes.
std::size_t peak_rss_bytes();
/// Current resident set size of this process, in bytes (/proc/self/statm; 0 if unreadable).
std::size_t current_rss_bytes();
}  // namespace hexflow
