/// XmlCursor: the little XML the VTU reader needs: elements and their attributes in document
/// order, and the raw text content of an element. No entity decoding, no namespaces, no DTDs;
/// malformed markup is an InputError at its line.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/detail/text_scanner.h"
#include "hexflow/engine/errors.h"

namespace hexflow::io::detail {

struct XmlTag {
  std::string_view name;
  bool closing = false;       ///< </name>
  bool self_closing = false;  ///< <name ... />
  std::size_t line = 1;
  std::vector<std::pair<std::string_view, std::string_view>> attrs;

  std::optional<std::string_view> attr(std::string_view key) const {
    for (const auto& [k, v] : attrs)
      if (k == key) return v;
    return std::nullopt;
  }
};

class XmlCursor {
 public:
  XmlCursor(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  std::size_t size() const { return text_.size(); }

  /// The next start or end tag (comments, <?...?> and <!...> are skipped); false at the end.
  bool next_element(XmlTag& tag) {
    for (;;) {
      const std::size_t lt = text_.find('<', pos_);
      if (lt == std::string_view::npos) return false;
      pos_ = lt;
      const std::string_view rest = text_.substr(lt);
      if (rest.starts_with("<!--")) skip_past("-->", "end of comment");
      else if (rest.starts_with("<?")) skip_past("?>", "end of processing instruction");
      else if (rest.starts_with("<!")) skip_past(">", "'>'");
      else {
        parse_tag(tag);
        return true;
      }
    }
  }

  /// The text inside `open` up to its next child or end tag, and the line it starts on; child
  /// elements and comments before the text (VTK's <InformationKey>) are skipped. Leaves the
  /// cursor at the '<'.
  std::pair<std::string_view, std::size_t> content(const XmlTag& open) {
    if (open.self_closing) return {std::string_view{}, open.line};
    for (;;) {
      const std::size_t lt = text_.find('<', pos_);
      if (lt == std::string_view::npos) fail_eof(fmt::format("</{}>", open.name).c_str());
      const std::string_view before = text_.substr(pos_, lt - pos_);
      const bool blank = before.find_first_not_of(" \t\r\n") == std::string_view::npos;
      if (!blank || text_.substr(lt).starts_with("</")) {
        const std::size_t line = line_at(pos_);
        pos_ = lt;
        return {before, line};
      }
      pos_ = lt;
      if (text_.substr(lt).starts_with("<!--")) {
        skip_past("-->", "end of comment");
        continue;
      }
      XmlTag child;
      parse_tag(child);
      skip_content(child);
    }
  }

  /// Skips everything up to and including the end tag of `open` (same-name nesting excepted,
  /// which VTU does not use for the elements we skip).
  void skip_content(const XmlTag& open) {
    if (open.self_closing) return;
    const std::string end = fmt::format("</{}", open.name);
    const std::size_t at = text_.find(end, pos_);
    if (at == std::string_view::npos) fail_eof(fmt::format("</{}>", open.name).c_str());
    pos_ = at;
    XmlTag close;
    parse_tag(close);
  }

  [[noreturn, gnu::cold]] void fail_at(std::size_t line, const std::string& message) const {
    throw InputError(file_, FileLocation::line(line), message);
  }
  [[noreturn, gnu::cold]] void fail_eof(const char* what) {
    std::size_t line = line_at(text_.size());
    if (!text_.empty() && text_.back() == '\n' && line > 1) --line;
    fail_at(line, fmt::format("file ends where {} was expected", what));
  }

 private:
  // Line of a position at or after every position asked before (the cursor only moves on).
  std::size_t line_at(std::size_t pos) {
    pos = std::min(pos, text_.size());
    if (pos > counted_) {
      line_ += static_cast<std::size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(counted_),
                                                   text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
      counted_ = pos;
    }
    return line_;
  }

  void skip_past(std::string_view end, const char* what) {
    const std::size_t at = text_.find(end, pos_);
    if (at == std::string_view::npos) fail_eof(what);
    pos_ = at + end.size();
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  static bool is_name_end(char c) { return is_space(c) || c == '/' || c == '>' || c == '='; }

  // Parses the tag starting at pos_ ('<'); moves past its '>'.
  void parse_tag(XmlTag& tag) {
    tag = XmlTag{};
    tag.line = line_at(pos_);
    std::size_t p = pos_ + 1;
    const std::size_t n = text_.size();
    if (p < n && text_[p] == '/') tag.closing = true, ++p;
    const std::size_t name_begin = p;
    while (p < n && !is_name_end(text_[p])) ++p;
    tag.name = text_.substr(name_begin, p - name_begin);
    if (tag.name.empty()) fail_at(tag.line, "malformed XML tag: no element name");
    for (;;) {
      while (p < n && is_space(text_[p])) ++p;
      if (p >= n) fail_eof(fmt::format("the end of tag <{}>", tag.name).c_str());
      if (text_[p] == '>') break;
      if (text_[p] == '/' && p + 1 < n && text_[p + 1] == '>') {
        tag.self_closing = true;
        ++p;
        break;
      }
      const std::size_t key_begin = p;
      while (p < n && !is_name_end(text_[p])) ++p;
      const std::string_view key = text_.substr(key_begin, p - key_begin);
      while (p < n && is_space(text_[p])) ++p;
      if (key.empty() || p >= n || text_[p] != '=')
        fail_at(line_at(p), fmt::format("malformed attribute in tag <{}>", tag.name));
      ++p;
      while (p < n && is_space(text_[p])) ++p;
      if (p >= n || (text_[p] != '"' && text_[p] != '\''))
        fail_at(line_at(p), fmt::format("attribute {} of <{}> is not quoted", quote_token(key), tag.name));
      const char quote = text_[p++];
      const std::size_t close = text_.find(quote, p);
      if (close == std::string_view::npos) fail_eof("the closing quote of an attribute");
      tag.attrs.emplace_back(key, text_.substr(p, close - p));
      p = close + 1;
    }
    pos_ = p + 1;
  }

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t counted_ = 0;  // newlines are counted up to here
  std::size_t line_ = 1;
};

}  // namespace hexflow::io::detail
