#include "hexflow/engine/uncached_fill.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <emmintrin.h>
#define HEXFLOW_HAS_STREAM_STORES 1
#endif

namespace hexflow {

namespace {
void fill_piece(unsigned char* p, std::size_t bytes, std::uint8_t value) {
#ifdef HEXFLOW_HAS_STREAM_STORES
  const std::size_t head = std::min(bytes, (16 - reinterpret_cast<std::uintptr_t>(p) % 16) % 16);
  std::memset(p, value, head);
  p += head;
  bytes -= head;
  const __m128i v = _mm_set1_epi8(static_cast<char>(value));
  for (; bytes >= 16; p += 16, bytes -= 16) _mm_stream_si128(reinterpret_cast<__m128i*>(p), v);
  _mm_sfence();  // the streamed stores are ordered before whatever the task does next
#endif
  std::memset(p, value, bytes);
}
}  // namespace

void fill_bytes_uncached(void* data, std::size_t bytes, std::uint8_t value) {
  constexpr std::size_t kPiece = std::size_t{1} << 20;
  auto* p = static_cast<unsigned char*>(data);
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  oneapi::tbb::parallel_for(Range(0, (bytes + kPiece - 1) / kPiece), [&](const Range& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) fill_piece(p + i * kPiece, std::min(kPiece, bytes - i * kPiece), value);
  });
}

}  // namespace hexflow
