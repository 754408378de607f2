/// Peak resident memory of this process (Linux getrusage), for benchmark reports.
#pragma once
#include <cstddef>

namespace hexflow::bench {
std::size_t peak_rss_bytes();
}
