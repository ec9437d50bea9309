#include "bifctl/model/errors.hpp"

#include <fmt/format.h>

namespace bifctl {

std::string SourceLocation::ToString() const {
  if (file.empty()) return "";
  if (line <= 0) return file;
  if (column <= 0) return fmt::format("{}:{}", file, line);
  return fmt::format("{}:{}:{}", file, line, column);
}

namespace {
std::string Compose(const SourceLocation& where, const std::string& message,
                    const std::string& offending_text) {
  std::string text = where.ToString();
  text += text.empty() ? "error: " : ": error: ";
  text += message;
  if (!offending_text.empty()) text += fmt::format("\n    {}", offending_text);
  return text;
}
}  // namespace

InputError::InputError(const std::string& message)
    : std::runtime_error("error: " + message), reason_(message) {}

InputError::InputError(const SourceLocation& where, const std::string& message,
                       const std::string& offending_text)
    : std::runtime_error(Compose(where, message, offending_text)),
      where_(where),
      reason_(message) {}

}  // namespace bifctl
