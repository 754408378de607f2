// libFuzzer target: the TetGen .node/.ele reader. The input is the .node text, a NUL byte,
// then the .ele text (no NUL: the .ele file is empty).
#include <algorithm>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hexflow;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = std::min(bytes.find('\0'), bytes.size());
  fuzz::scratch_file("input.node", bytes.substr(0, cut));
  const auto ele = fuzz::scratch_file("input.ele", cut < bytes.size() ? bytes.substr(cut + 1) : std::string_view{});
  fuzz::run_expecting_clean([&] { fuzz::check_read(io::read_tetgen(ele)); });
  return 0;
}
