#include "bifctl/model/values.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::optional<double> ParseValue(const std::string& raw) {
  std::string text = raw;
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  size_t start = 0;
  while (start < text.size() && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
  text = text.substr(start);
  if (text.empty()) return std::nullopt;
  double scale = 1.0;
  auto strip = [&](const std::string& suffix, double factor) {
    if (text.size() > suffix.size() &&
        text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0) {
      text.resize(text.size() - suffix.size());
      scale = factor;
      return true;
    }
    return false;
  };
  strip("deg", M_PI / 180.0) || strip("rad", 1.0);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v * scale;
}

std::pair<std::string, double> ParseAssignment(const std::string& text, const std::string& option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(fmt::format("{} expects name=value, got '{}'", option, text));
  }
  const std::string name = text.substr(0, eq);
  const auto value = ParseValue(text.substr(eq + 1));
  if (!value) {
    throw InputError(fmt::format("{} {}: '{}' is not a number (examples: 0.25, -1e-3, 15deg)",
                                 option, name, text.substr(eq + 1)));
  }
  return {name, *value};
}

}  // namespace bifctl
