/// Parallel parse of a section of fixed-size records (a Medit section's vertices or cells): the
/// text is cut at line ends into chunks, each chunk's tokens are counted, and then each chunk
/// parses its own tokens knowing their record and field numbers. Tokens and '#' comments never
/// span a line end, so a chunk that starts after one starts with a clean state, whatever the
/// records' layout over lines. A section that does not parse cleanly (a bad token, too few
/// tokens) is left to the serial reader, which then reports it with its usual message and line:
/// this path only ever replaces a parse that would have succeeded.
#pragma once
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

#include "io/detail/text_scanner.h"

namespace hexflow::io::detail {

/// Sections of fewer records are parsed serially (the chunking costs more than it saves).
inline constexpr std::size_t kParallelRecords = std::size_t{1} << 15;

struct ParsedSection {
  std::size_t bytes = 0;  ///< from the section's start to just past its last token
  std::size_t lines = 0;  ///< line ends in those bytes
};

/// Parses `records` records of `fields` tokens from the start of `text` (classes: the
/// scanner's byte classes): field(record, field, token) parses one token and returns false if it
/// is not acceptable. Returns where the section ends, or nothing when the serial reader must
/// take it (text too short, a token refused).
template <class Field>
std::optional<ParsedSection> parse_records(std::string_view text, const std::uint8_t* classes, std::size_t records,
                                           std::size_t fields, const Field& field) {
  using Range = oneapi::tbb::blocked_range<std::size_t>;
  const std::size_t want = records * fields;
  if (want == 0) return std::nullopt;
  const char* const base = text.data();
  const std::size_t size = text.size();
  constexpr std::size_t kChunk = std::size_t{1} << 18;  // bytes
  // Chunk starts: the first byte after a line end at or past each multiple of kChunk. The window
  // grows until its tokens cover the section (sections are followed by others, often larger).
  std::vector<std::size_t> start = {0};
  std::vector<std::size_t> tokens, newlines;  // per chunk
  std::size_t counted = 0, window = 0;
  auto next_start = [&](std::size_t from) {
    if (from >= size) return size;
    const void* nl = std::memchr(base + from, '\n', size - from);
    return nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) + 1 : size;
  };
  auto count = [&](std::size_t b, std::size_t e, std::size_t& ntok, std::size_t& nnl) {
    ntok = nnl = 0;
    bool in_token = false;
    for (std::size_t i = b; i < e; ++i) {
      const std::uint8_t c = classes[static_cast<unsigned char>(base[i])];
      if (c == kCharToken) {
        ntok += !in_token;
        in_token = true;
        continue;
      }
      in_token = false;
      if (c == kCharNewline) ++nnl;
      else if (c == kCharHash) {  // to the end of its line (the line end is counted next)
        const void* nl = std::memchr(base + i, '\n', e - i);
        i = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) - 1 : e;
      }
    }
  };
  while (counted < want) {
    if (window >= size) return std::nullopt;  // fewer tokens than the section needs
    // Roughly the bytes still needed (at least 2 per token), at least 8 chunks per round.
    const std::size_t grow = std::max<std::size_t>(2 * (want - counted) + 1, 8 * kChunk);
    const std::size_t limit = std::min(size, window + grow);
    const std::size_t first = start.size() - 1;
    while (start.back() < limit) start.push_back(std::max(next_start(start.back() + kChunk - 1), start.back() + 1));
    start.back() = std::min(start.back(), size);
    const std::size_t chunks = start.size() - 1;
    tokens.resize(chunks);
    newlines.resize(chunks);
    oneapi::tbb::parallel_for(Range(first, chunks, 1), [&](const Range& r) {
      for (std::size_t c = r.begin(); c != r.end(); ++c) count(start[c], start[c + 1], tokens[c], newlines[c]);
    });
    for (std::size_t c = first; c < chunks; ++c) counted += tokens[c];
    window = start.back();
  }
  // Token and line numbers at each chunk's start; the chunks the section covers.
  const std::size_t chunks = start.size() - 1;
  std::vector<std::size_t> tok0(chunks + 1, 0);
  for (std::size_t c = 0; c < chunks; ++c) tok0[c + 1] = tok0[c] + tokens[c];
  const std::size_t used = static_cast<std::size_t>(std::lower_bound(tok0.begin() + 1, tok0.end(), want) - tok0.begin());
  std::atomic<bool> refused{false};
  std::vector<std::size_t> end_at(used, 0);  // per chunk: byte after its last section token
  oneapi::tbb::parallel_for(Range(0, used, 1), [&](const Range& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::size_t g = tok0[c];
      const std::size_t e = start[c + 1];
      for (std::size_t i = start[c]; i < e && g < want;) {
        const std::uint8_t cl = classes[static_cast<unsigned char>(base[i])];
        if (cl == kCharHash) {
          const void* nl = std::memchr(base + i, '\n', e - i);
          i = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : e;
          continue;
        }
        if (cl != kCharToken) {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j < e && classes[static_cast<unsigned char>(base[j])] == kCharToken) ++j;
        if (!field(g / fields, g % fields, std::string_view(base + i, j - i))) {
          refused.store(true, std::memory_order_relaxed);
          return;
        }
        ++g;
        i = j;
        end_at[c] = j;
      }
    }
  });
  if (refused.load()) return std::nullopt;
  ParsedSection out;
  out.bytes = end_at[used - 1];
  for (std::size_t c = 0; c + 1 < used; ++c) out.lines += newlines[c];
  for (std::size_t i = start[used - 1]; i < out.bytes; ++i) out.lines += base[i] == '\n';
  return out;
}

}  // namespace hexflow::io::detail
