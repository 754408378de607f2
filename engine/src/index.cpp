#include "hexflow/engine/index.h"

#include <string>

#include "hexflow/engine/errors.h"

namespace hexflow {

index_t checked_index(std::size_t n, std::string_view what) {
  if (n > kMaxEntities) throw InternalError(std::string(what) + " count " + std::to_string(n) + " exceeds 32-bit ids",
                                            std::source_location::current());
  return static_cast<index_t>(n);
}

}  // namespace hexflow
