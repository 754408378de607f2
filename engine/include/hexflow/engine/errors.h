/// One exception family for the whole project: bad input, bad usage, failed output, internal bugs.
#pragma once
#include <cstddef>
#include <source_location>
#include <stdexcept>
#include <string>

namespace hexflow {

/// Base of every error hexflow throws on purpose; what() is one line meant for the user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where in a file a problem is: a line, a byte offset, or an element of a section.
struct FileLocation {
  enum class Kind { None, Line, Byte, Element };
  Kind kind = Kind::None;
  std::size_t value = 0;   ///< 1-based line, 0-based byte offset, or 0-based element index
  std::string element;     ///< element kind for Kind::Element, e.g. "tetrahedron"

  static FileLocation line(std::size_t l) { return {Kind::Line, l, {}}; }
  static FileLocation byte(std::size_t b) { return {Kind::Byte, b, {}}; }
  static FileLocation item(std::string what, std::size_t i) { return {Kind::Element, i, std::move(what)}; }
  std::string str() const;  ///< "line 12", "byte 84", "tetrahedron 7" or ""
};

/// A file we were given is unusable: "path:line 12: message".
class InputError : public Error {
 public:
  InputError(std::string file, FileLocation where, const std::string& message);
  const std::string& file() const { return file_; }
  const FileLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  FileLocation where_;
  std::string message_;
};

/// Input that is well-formed but not acceptable for an operation (open surface, empty mesh...).
class GeometryError : public Error {
 public:
  using Error::Error;
};

/// An output could not be written (exists without --force, unwritable folder, disk full).
class OutputError : public Error {
 public:
  using Error::Error;
};

/// A run would exceed a resource limit the user set (--max-memory): stopped early, on purpose.
class ResourceError : public Error {
 public:
  using Error::Error;
};

/// Bad options or arguments.
class UsageError : public Error {
 public:
  using Error::Error;
};

/// A broken invariant inside hexflow: a bug, never the user's fault.
class InternalError : public Error {
 public:
  InternalError(const std::string& message, std::source_location where);
};

[[noreturn]] void throw_internal(const char* message, std::source_location where = std::source_location::current());

}  // namespace hexflow

/// Always-on invariant check (cheap conditions only); throws InternalError with the source location.
#define HEXFLOW_ASSERT(cond)                                          \
  do {                                                                \
    if (!(cond)) ::hexflow::throw_internal("assertion failed: " #cond); \
  } while (0)

#ifdef NDEBUG
#define HEXFLOW_DEBUG_ASSERT(cond) ((void)0)
#else
#define HEXFLOW_DEBUG_ASSERT(cond) HEXFLOW_ASSERT(cond)
#endif
