#include "archimedes/core/error.h"

namespace archimedes {

std::string SourceLocation::ToString() const {
  if (file.empty()) return {};
  if (line > 0) return file + ":" + std::to_string(line);
  return file;
}

namespace {
std::string Compose(const SourceLocation& where, const std::string& message) {
  const std::string prefix = where.ToString();
  return prefix.empty() ? message : prefix + ": " + message;
}
}  // namespace

InputError::InputError(SourceLocation where, const std::string& message)
    : std::runtime_error(Compose(where, message)), where_(std::move(where)), message_(message) {}

}  // namespace archimedes
