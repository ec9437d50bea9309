#include "bifctl/aircraft/units.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>

#include "bifctl/model/expression.hpp"
#include "bifctl/model/source_text.hpp"

namespace bifctl {

namespace {

struct BaseUnit {
  const char* name;
  Dimension dimension;
  double english_factor;
  double si_factor;
};

constexpr double kFoot = 0.3048;                 // m, exact
constexpr double kPoundForce = 4.4482216152605;  // N, exact
constexpr double kSlug = kPoundForce / kFoot;    // kg (lbf s^2 / ft)
constexpr double kPoundMass = 0.45359237;        // kg, exact
constexpr double kDegree = M_PI / 180.0;         // rad

// {L, M, T, angle, temperature}
const BaseUnit kBaseUnits[] = {
    {"1", {}, 1.0, 1.0},
    {"m", {1, 0, 0, 0, 0}, 1.0 / kFoot, 1.0},
    {"km", {1, 0, 0, 0, 0}, 1000.0 / kFoot, 1000.0},
    {"cm", {1, 0, 0, 0, 0}, 0.01 / kFoot, 0.01},
    {"mm", {1, 0, 0, 0, 0}, 0.001 / kFoot, 0.001},
    {"ft", {1, 0, 0, 0, 0}, 1.0, kFoot},
    {"in", {1, 0, 0, 0, 0}, 1.0 / 12.0, 0.0254},
    {"nmi", {1, 0, 0, 0, 0}, 1852.0 / kFoot, 1852.0},
    {"kg", {0, 1, 0, 0, 0}, 1.0 / kSlug, 1.0},
    {"g", {0, 1, 0, 0, 0}, 0.001 / kSlug, 0.001},
    {"slug", {0, 1, 0, 0, 0}, 1.0, kSlug},
    {"lbm", {0, 1, 0, 0, 0}, kPoundMass / kSlug, kPoundMass},
    {"s", {0, 0, 1, 0, 0}, 1.0, 1.0},
    {"min", {0, 0, 1, 0, 0}, 60.0, 60.0},
    {"h", {0, 0, 1, 0, 0}, 3600.0, 3600.0},
    {"rad", {0, 0, 0, 1, 0}, 1.0, 1.0},
    {"deg", {0, 0, 0, 1, 0}, kDegree, kDegree},
    {"rev", {0, 0, 0, 1, 0}, 2.0 * M_PI, 2.0 * M_PI},
    {"K", {0, 0, 0, 0, 1}, 1.8, 1.0},
    {"degR", {0, 0, 0, 0, 1}, 1.0, 1.0 / 1.8},
    {"N", {1, 1, -2, 0, 0}, 1.0 / kPoundForce, 1.0},
    {"kN", {1, 1, -2, 0, 0}, 1000.0 / kPoundForce, 1000.0},
    {"lbf", {1, 1, -2, 0, 0}, 1.0, kPoundForce},
    {"Pa", {-1, 1, -2, 0, 0}, kFoot* kFoot / kPoundForce, 1.0},
    {"psf", {-1, 1, -2, 0, 0}, 1.0, kPoundForce / (kFoot * kFoot)},
    {"kt", {1, 0, -1, 0, 0}, 1852.0 / 3600.0 / kFoot, 1852.0 / 3600.0},
};

Dimension Scaled(const Dimension& d, int k) {
  return {d.length * k, d.mass * k, d.time * k, d.angle * k, d.temperature * k};
}
Dimension Sum(const Dimension& a, const Dimension& b) {
  return {a.length + b.length, a.mass + b.mass, a.time + b.time, a.angle + b.angle,
          a.temperature + b.temperature};
}

}  // namespace

std::string ToString(UnitSystem system) {
  return system == UnitSystem::kEnglish ? "english" : "si";
}

std::optional<UnitSystem> UnitSystemFromString(const std::string& text) {
  if (text == "english") return UnitSystem::kEnglish;
  if (text == "si") return UnitSystem::kSi;
  return std::nullopt;
}

std::string Dimension::ToString() const {
  std::string out;
  auto add = [&](const char* name, int exponent) {
    if (exponent == 0) return;
    if (!out.empty()) out += " ";
    out += exponent == 1 ? std::string(name) : fmt::format("{}^{}", name, exponent);
  };
  add("length", length);
  add("mass", mass);
  add("time", time);
  add("angle", angle);
  add("temperature", temperature);
  return out.empty() ? "1 (dimensionless)" : out;
}

std::vector<std::string> KnownUnitNames() {
  std::vector<std::string> names;
  for (const BaseUnit& u : kBaseUnits) names.push_back(u.name);
  return names;
}

// Exponents beyond this are no unit anyone writes (and their powers leave
// the range of double).
constexpr int kMaxExponent = 12;

std::optional<Unit> ParseUnit(std::string_view text, std::string* why) {
  Unit unit;
  unit.text = std::string(text);
  size_t i = 0;
  bool divide_next = false;
  bool any = false;
  auto skip_spaces = [&] {
    while (i < text.size() && text[i] == ' ') ++i;
  };
  skip_spaces();
  while (i < text.size()) {
    const size_t start = i;
    while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_'))
      ++i;
    const std::string name(text.substr(start, i - start));
    if (name.empty()) {
      *why = fmt::format("unit '{}': expected a unit name at '{}'", Abbreviate(text),
                         Abbreviate(text.substr(start)));
      return std::nullopt;
    }
    const BaseUnit* base = nullptr;
    for (const BaseUnit& u : kBaseUnits) {
      if (name == u.name) base = &u;
    }
    if (!base) {
      std::string suggestion;
      int best = 3;
      for (const BaseUnit& u : kBaseUnits) {
        const int d = EditDistance(name, u.name, best);
        if (d < best && std::string_view(u.name) != "1") best = d, suggestion = u.name;
      }
      std::string known;
      for (const auto& n : KnownUnitNames()) known += (known.empty() ? "" : " ") + n;
      *why = fmt::format("unknown unit '{}'{} (known: {})", Abbreviate(name),
                         suggestion.empty() ? "" : fmt::format(" (did you mean '{}'?)", suggestion),
                         known);
      return std::nullopt;
    }
    int exponent = 1;
    if (i < text.size() && text[i] == '^') {
      ++i;
      const char* begin = text.data() + i;
      const auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), exponent);
      if (ec != std::errc() || ptr == begin) {
        *why =
            fmt::format("unit '{}': '^' must be followed by an integer exponent", Abbreviate(text));
        return std::nullopt;
      }
      if (exponent < -kMaxExponent || exponent > kMaxExponent) {
        *why = fmt::format("unit '{}': exponent {} is out of range (-{} to {})", Abbreviate(text),
                           exponent, kMaxExponent, kMaxExponent);
        return std::nullopt;
      }
      i += static_cast<size_t>(ptr - begin);
    }
    if (divide_next) exponent = -exponent;
    unit.dimension = Sum(unit.dimension, Scaled(base->dimension, exponent));
    unit.english_factor *= std::pow(base->english_factor, exponent);
    unit.si_factor *= std::pow(base->si_factor, exponent);
    any = true;
    divide_next = false;
    skip_spaces();
    if (i < text.size() && (text[i] == '*' || text[i] == '/')) {
      divide_next = text[i] == '/';
      ++i;
      skip_spaces();
      if (i == text.size()) {
        *why = fmt::format("unit '{}' ends with an operator", Abbreviate(text));
        return std::nullopt;
      }
    }
  }
  if (!any) {
    *why = "empty unit (write \"1\" for a dimensionless quantity)";
    return std::nullopt;
  }
  return unit;
}

std::string SystemUnitText(const Dimension& d, UnitSystem system) {
  const bool english = system == UnitSystem::kEnglish;
  std::string out;
  auto add = [&](const char* name, int exponent) {
    if (exponent == 0) return;
    if (!out.empty()) out += " ";
    out += exponent == 1 ? std::string(name) : fmt::format("{}^{}", name, exponent);
  };
  add(english ? "slug" : "kg", d.mass);
  add(english ? "ft" : "m", d.length);
  add("rad", d.angle);
  add(english ? "degR" : "K", d.temperature);
  add("s", d.time);
  return out.empty() ? "1" : out;
}

}  // namespace bifctl
