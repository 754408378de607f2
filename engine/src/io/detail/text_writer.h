/// TextWriter: buffered text output into an AtomicFile for the writers, plus the checks every
/// writer makes before it starts. Numbers use std::to_chars: doubles in their shortest form that
/// reads back to the same bits, so a write/read round trip is exact.
#pragma once
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/geometry.h"
#include "hexflow/engine/io/atomic_file.h"

namespace hexflow::io::detail {

class TextWriter {
 public:
  explicit TextWriter(AtomicFile& file) : file_(file) { buf_.reserve(kChunk + 512); }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  TextWriter& put(std::string_view s) {
    buf_.append(s);
    if (buf_.size() >= kChunk) flush();
    return *this;
  }
  TextWriter& put(char c) {
    buf_.push_back(c);
    if (buf_.size() >= kChunk) flush();
    return *this;
  }
  TextWriter& real(double v) {
    char tmp[32];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);  // shortest round-trip form
    return put(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  TextWriter& uint(std::uint64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    return put(std::string_view(tmp, static_cast<std::size_t>(r.ptr - tmp)));
  }
  /// "x y z" of a point.
  TextWriter& point(const Vec3& p) { return real(p.x()).put(' ').real(p.y()).put(' ').real(p.z()); }
  /// Hands the buffered bytes to the file (also done automatically every kChunk bytes).
  void flush() {
    file_.write(buf_);
    buf_.clear();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;  // few large writes
  AtomicFile& file_;
  std::string buf_;
};

/// Refuses to write a non-finite coordinate: no reader (ours included) would accept the file.
inline void check_finite_points(std::span<const Vec3> points, const std::string& file) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw GeometryError(fmt::format("{}: vertex {} has a non-finite coordinate; not written", file, i));
}

}  // namespace hexflow::io::detail
