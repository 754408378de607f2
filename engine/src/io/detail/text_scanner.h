/// TextScanner: a whitespace tokenizer over a whole file held in memory, for the text readers.
/// Every token knows its 1-based line; every failure throws InputError naming the file and line.
/// Hot paths (next token, number parsing) are inline; message building is out of line and cold.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>

#include "hexflow/engine/errors.h"
#include "hexflow/engine/index.h"

namespace hexflow::io::detail {

/// The bytes of a whole file. Not zero-filled first: for a 300 MB mesh that would be a
/// noticeable share of the reading time.
class FileBytes {
 public:
  FileBytes() = default;
  explicit FileBytes(std::size_t n) : data_(n ? new char[n] : nullptr), size_(n) {}
  char* data() { return data_.get(); }
  std::string_view view() const { return {data_.get(), size_}; }
  std::size_t size() const { return size_; }
  void shrink(std::size_t n) { size_ = std::min(size_, n); }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
};

/// A whole file, read with one fread (a 300 MB mesh must not be read line by line).
/// Throws InputError naming `name` if it cannot be opened or read.
inline FileBytes read_file_bytes(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(st)) throw InputError(name, {}, "is a folder, not a file");
  // A pipe would block the open (and a device has no size): only files are read.
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(name, {}, "is not a regular file (a pipe, a device or a socket)");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(name, {}, fmt::format("cannot open file: {}", std::strerror(errno)));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) {
    std::fclose(f);
    return {};
  }
  FileBytes bytes(static_cast<std::size_t>(size));
  const std::size_t got = std::fread(bytes.data(), 1, bytes.size(), f);
  const bool bad = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (bad) throw InputError(name, {}, fmt::format("read failed: {}", std::strerror(err)));
  bytes.shrink(got);  // the file may have shrunk since file_size()
  return bytes;
}

/// A text file's bytes with every lone '\r' (classic Mac line ends, or mixed ones) turned into
/// '\n', so that lines count right; "\r\n" is left as it is ('\r' scans as a blank).
inline FileBytes read_text_file(const std::filesystem::path& path, const std::string& name) {
  FileBytes bytes = read_file_bytes(path, name);
  char* d = bytes.data();
  const std::size_t n = bytes.size();
  if (n == 0) return bytes;
  for (char* p = static_cast<char*>(std::memchr(d, '\r', n)); p; ) {
    const std::size_t i = static_cast<std::size_t>(p - d);
    if (i + 1 == n || d[i + 1] != '\n') *p = '\n';
    if (i + 1 >= n) break;
    p = static_cast<char*>(std::memchr(p + 1, '\r', n - i - 1));
  }
  return bytes;
}

/// A token as shown in a message: at most 40 bytes, control and non-ASCII bytes as \xNN, so a
/// message stays one printable line whatever the (possibly fuzzed) input holds.
inline std::string quote_token(std::string_view tok) {
  std::string s;
  const std::size_t n = std::min<std::size_t>(tok.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(tok[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'') s += static_cast<char>(c);
    else s += fmt::format("\\x{:02x}", c);
  }
  if (tok.size() > n) s += "...";
  return s;
}

/// Parses a whole token as a double (shortest round-trip output of to_chars reads back exactly).
/// Accepts a leading '+' that from_chars rejects; underflow to a denormal or zero is accepted
/// through strtod, overflow gives +-inf (rejected by callers that need finite values).
inline bool parse_double(std::string_view t, double& v) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '+') return false;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range && p == e && t.size() < 128) {
    char buf[128];
    std::memcpy(buf, t.data(), t.size());
    buf[t.size()] = '\0';
    v = std::strtod(buf, nullptr);
    return true;
  }
  return ec == std::errc() && p == e;
}

inline bool parse_uint(std::string_view t, std::uint64_t& v) {
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size() && !t.empty();
}

inline bool parse_int(std::string_view t, std::int64_t& v) {
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size() && b != t.data() + t.size();
}

// Byte classes of the tokenizer: one table lookup per byte decides what the byte is.
inline constexpr std::uint8_t kCharToken = 0, kCharSpace = 1, kCharNewline = 2, kCharHash = 3;
constexpr std::array<std::uint8_t, 256> make_char_classes(bool hash_comments) {
  std::array<std::uint8_t, 256> c{};
  for (unsigned char s : {' ', '\t', '\r', '\v', '\f'}) c[s] = kCharSpace;
  c['\n'] = kCharNewline;
  if (hash_comments) c['#'] = kCharHash;
  return c;
}
inline constexpr std::array<std::uint8_t, 256> kClassesPlain = make_char_classes(false);
inline constexpr std::array<std::uint8_t, 256> kClassesHash = make_char_classes(true);

class TextScanner {
 public:
  /// Scans `text` (which must outlive the scanner); `first_line` is the line `text` starts on
  /// (a sub-range of a larger file, as for VTU arrays). With `hash_comments`, '#' starts a
  /// comment running to the end of its line.
  TextScanner(std::string_view text, std::string file, bool hash_comments, std::size_t first_line = 1)
      : begin_(text.data()), pos_(text.data()), end_(text.data() + text.size()),
        cls_(hash_comments ? kClassesHash.data() : kClassesPlain.data()), line_(first_line),
        tok_line_(first_line), file_(std::move(file)) {}

  /// The next token, or an empty view at the end of the text.
  std::string_view next() {
    skip_blank();
    tok_line_ = line_;
    const char* b = pos_;
    while (pos_ != end_ && cls_[static_cast<unsigned char>(*pos_)] == kTok) ++pos_;
    return {b, static_cast<std::size_t>(pos_ - b)};
  }
  /// The next token if it is on the current line, else an empty view (position unchanged).
  std::string_view next_on_line() {
    while (pos_ != end_) {
      const std::uint8_t c = cls_[static_cast<unsigned char>(*pos_)];
      if (c == kSpace) ++pos_;
      else if (c == kHash) skip_comment();
      else break;
    }
    if (pos_ == end_ || *pos_ == '\n') return {};
    return next();
  }
  /// The token next_on_line() would return, without consuming it.
  std::string_view peek_on_line() {
    const char* saved = pos_;
    const std::size_t saved_line = tok_line_;
    const std::string_view t = next_on_line();
    pos_ = saved;
    tok_line_ = saved_line;
    return t;
  }
  /// Skips past the end of the current line (ignoring what remains on it).
  void skip_line() {
    if (pos_ == end_) return;  // memchr must not see the null pointer of an empty file
    const void* nl = std::memchr(pos_, '\n', static_cast<std::size_t>(end_ - pos_));
    if (!nl) {
      pos_ = end_;
      return;
    }
    pos_ = static_cast<const char*>(nl) + 1;
    ++line_;
  }
  /// True if only blanks and comments remain.
  bool at_end() {
    skip_blank();
    return pos_ == end_;
  }

  std::size_t line() const { return tok_line_; }  ///< line of the last token returned
  std::string_view rest() const { return {pos_, static_cast<std::size_t>(end_ - pos_)}; }  ///< what is left
  const std::uint8_t* classes() const { return cls_; }  ///< the byte classes (kChar*) in use
  /// Moves past `bytes` of rest() holding `lines` line ends, its last byte ending a token (a
  /// section parsed elsewhere: parallel_records.h).
  void advance(std::size_t bytes, std::size_t lines) {
    pos_ += bytes;
    line_ += lines;
    tok_line_ = line_;
  }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - pos_); }
  std::size_t offset() const { return static_cast<std::size_t>(pos_ - begin_); }
  const std::string& file() const { return file_; }

  /// A finite double; `what` names it in messages ("coordinate").
  double real(const char* what) {
    const std::string_view t = next();
    double v;
    if (!parse_double(t, v)) [[unlikely]] bad_token(t, what);
    if (!std::isfinite(v)) [[unlikely]] fail(fmt::format("non-finite {} '{}'", what, quote_token(t)));
    return v;
  }
  /// A number that may be non-finite (values that are read and dropped, like STL normals).
  double any_real(const char* what) {
    const std::string_view t = next();
    double v;
    if (!parse_double(t, v)) [[unlikely]] bad_token(t, what);
    return v;
  }
  std::uint64_t uint(const char* what) {
    const std::string_view t = next();
    std::uint64_t v;
    if (!parse_uint(t, v)) [[unlikely]] bad_token(t, what);
    return v;
  }
  std::int64_t integer(const char* what) {
    const std::string_view t = next();
    std::int64_t v;
    if (!parse_int(t, v)) [[unlikely]] bad_token(t, what);
    return v;
  }
  /// An index in first..first+n-1, returned 0-based. `expected` names the token in parse errors
  /// ("4 vertex indices"), `noun` names one value in range errors ("vertex index").
  index_t index(const char* expected, const char* noun, std::uint64_t first, std::uint64_t n) {
    const std::string_view t = next();
    std::uint64_t v;
    if (!parse_uint(t, v)) [[unlikely]] bad_token(t, expected);
    if (v < first || v - first >= n) [[unlikely]] out_of_range(noun, v, first, n);
    return static_cast<index_t>(v - first);
  }
  /// A declared count of records, each taking at least `min_bytes` bytes of the text that
  /// remains: rejected before anything is allocated if the file cannot hold that many, or if
  /// it exceeds kMaxEntities. `what` is plural ("vertices").
  std::size_t declared_count(const char* what, std::size_t min_bytes) {
    const std::string_view t = next();
    std::uint64_t n;
    if (!parse_uint(t, n)) [[unlikely]] bad_token(t, fmt::format("number of {}", what).c_str());
    check_count(n, what, min_bytes);
    return static_cast<std::size_t>(n);
  }
  /// The check of declared_count for a count read some other way.
  void check_count(std::uint64_t n, const char* what, std::size_t min_bytes) const {
    // The last record needs no trailing separator, hence the +1.
    if (n > (remaining() + 1) / min_bytes) [[unlikely]]
      fail(fmt::format("declares {} {}: more than the file can hold", n, what));
    if (n > kMaxEntities) [[unlikely]]
      fail(fmt::format("declares {} {}: more than the {} hexflow supports", n, what, kMaxEntities));
  }
  /// The next token must be `word`.
  void expect(std::string_view word) {
    const std::string_view t = next();
    if (t != word) [[unlikely]] {
      if (t.empty()) fail_eof(fmt::format("'{}'", word).c_str());
      fail(fmt::format("expected '{}', found '{}'", word, quote_token(t)));
    }
  }

  /// While a section is open, running out of text reports "file ends inside <where> (read i
  /// of n)", where is e.g. "section Tetrahedra"; the reader updates i with set_read() once per
  /// record.
  /// total == kUncounted: a section skipped without counting ("file ends inside <where>").
  static constexpr std::size_t kUncounted = ~std::size_t{0};
  void begin_section(std::string where, std::size_t total) {
    section_ = std::move(where);
    sec_total_ = total;
    sec_read_ = 0;
    in_section_ = true;
  }
  void set_read(std::size_t i) { sec_read_ = i; }
  void end_section() { in_section_ = false; }

  /// Throws InputError at the line of the last token.
  [[noreturn, gnu::cold, gnu::noinline]] void fail(const std::string& message) const {
    throw InputError(file_, FileLocation::line(tok_line_), message);
  }
  [[noreturn, gnu::cold, gnu::noinline]] void fail_at(std::size_t line, const std::string& message) const {
    throw InputError(file_, FileLocation::line(line), message);
  }
  /// Throws the end-of-file error: the section message if one is open, else "file ends where
  /// <what> was expected"; located on the last line of the text.
  [[noreturn, gnu::cold, gnu::noinline]] void fail_eof(const char* what) const {
    std::size_t last = line_;
    if (end_ != begin_ && end_[-1] == '\n' && last > 1) --last;  // a final newline opens no line
    if (in_section_ && sec_total_ == kUncounted) fail_at(last, fmt::format("file ends inside {}", section_));
    if (in_section_)
      fail_at(last, fmt::format("file ends inside {} (read {} of {})", section_, sec_read_, sec_total_));
    fail_at(last, fmt::format("file ends where {} was expected", what));
  }
  /// A token that does not parse as `what` (or the end of the text).
  [[noreturn, gnu::cold, gnu::noinline]] void bad_token(std::string_view t, const char* what) const {
    if (t.empty()) fail_eof(what);
    fail(fmt::format("expected {}, found '{}'", what, quote_token(t)));
  }
  [[noreturn, gnu::cold, gnu::noinline]] void out_of_range(const char* noun, std::uint64_t v, std::uint64_t first,
                                                          std::uint64_t n) const {
    if (n == 0) fail(fmt::format("{} {} out of range (there are none)", noun, v));
    fail(fmt::format("{} {} out of range {}..{}", noun, v, first, first + n - 1));
  }

 private:
  static constexpr std::uint8_t kTok = kCharToken, kSpace = kCharSpace, kNewline = kCharNewline, kHash = kCharHash;

  void skip_comment() {
    const void* nl = std::memchr(pos_, '\n', static_cast<std::size_t>(end_ - pos_));
    pos_ = nl ? static_cast<const char*>(nl) : end_;
  }
  void skip_blank() {
    while (pos_ != end_) {
      const std::uint8_t c = cls_[static_cast<unsigned char>(*pos_)];
      if (c == kTok) return;
      if (c == kHash) {
        skip_comment();
        continue;
      }
      if (c == kNewline) ++line_;
      ++pos_;
    }
  }

  const char* begin_;
  const char* pos_;
  const char* end_;
  const std::uint8_t* cls_;
  std::size_t line_;      // line at pos_
  std::size_t tok_line_;  // line of the last token
  std::string file_;
  std::string section_;
  std::size_t sec_total_ = 0;
  std::size_t sec_read_ = 0;
  bool in_section_ = false;
};

}  // namespace hexflow::io::detail
