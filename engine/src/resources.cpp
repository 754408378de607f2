#include "hexflow/engine/resources.h"

#include <sys/resource.h>

namespace hexflow {
std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // ru_maxrss is in KiB on Linux
}
}  // namespace hexflow
