#include "hexflow/engine/errors.h"

#include <string>

namespace hexflow {

std::string FileLocation::str() const {
  switch (kind) {
    case Kind::Line: return "line " + std::to_string(value);
    case Kind::Byte: return "byte " + std::to_string(value);
    case Kind::Element: return element + " " + std::to_string(value);
    case Kind::None: break;
  }
  return {};
}

namespace {
std::string input_message(const std::string& file, const FileLocation& where, const std::string& message) {
  std::string s = file;
  if (where.kind != FileLocation::Kind::None) s += ": " + where.str();
  return s + ": " + message;
}
}  // namespace

InputError::InputError(std::string file, FileLocation where, const std::string& message)
    : Error(input_message(file, where, message)), file_(std::move(file)), where_(std::move(where)), message_(message) {}

InternalError::InternalError(const std::string& message, std::source_location where)
    : Error("internal error: " + message + " (" + where.file_name() + ":" + std::to_string(where.line()) + ")") {}

void throw_internal(const char* message, std::source_location where) { throw InternalError(message, where); }

}  // namespace hexflow
