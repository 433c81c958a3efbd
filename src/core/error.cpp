#include "core/error.hpp"

#include <fmt/format.h>

namespace mpsoil {

std::string SourceLocation::str() const {
  if (file.empty()) return "<command line>";
  if (line <= 0) return file;
  if (column <= 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, column);
}

InputError::InputError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(fmt::format("{}: {}", where.str(), message)) {}

}  // namespace mpsoil
