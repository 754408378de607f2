// libFuzzer target: the OBJ reader on arbitrary bytes.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hexflow;
  const auto path = fuzz::scratch_file("input.obj", {reinterpret_cast<const char*>(data), size});
  fuzz::run_expecting_clean([&] { fuzz::check_read(io::read_obj(path)); });
  return 0;
}
