// Physical units of aircraft files: parsing of unit expressions such as
// "slug*ft^2/s" or "kg m^2", dimension checks and conversion into the unit
// system a model computes in (English: ft, slug, lbf, s, rad, degR; SI: m,
// kg, N, s, rad, K). Angles are a dimension of their own so that a table
// axis in deg fed with a variable in rad is converted, not silently misread.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bifctl {

enum class UnitSystem { kEnglish, kSi };
std::string ToString(UnitSystem system);  // "english", "si"
std::optional<UnitSystem> UnitSystemFromString(const std::string& text);

// Exponents of length, mass, time, angle, temperature.
struct Dimension {
  int length = 0, mass = 0, time = 0, angle = 0, temperature = 0;
  bool operator==(const Dimension&) const = default;
  std::string ToString() const;  // e.g. "length^2 mass", "1" when dimensionless
};

struct Unit {
  std::string text;  // as written, e.g. "slug*ft^2"
  Dimension dimension;
  double english_factor = 1;  // value of one unit in ft, slug, s, rad, degR
  double si_factor = 1;       // value of one unit in m, kg, s, rad, K
  // Value of one of this unit in the units of `system`.
  double InSystem(UnitSystem system) const {
    return system == UnitSystem::kEnglish ? english_factor : si_factor;
  }
};

// Parses "1", "deg", "ft/s^2", "slug*ft^2/s", "kg m^2" ('*' or a space
// multiplies, '/' divides the factor after it, '^' takes an integer
// exponent). nullopt with `why` set (naming the unknown unit and the
// closest known one) when it is not a unit.
std::optional<Unit> ParseUnit(std::string_view text, std::string* why);

// The unit names ParseUnit knows, for messages.
std::vector<std::string> KnownUnitNames();

// The unit of a dimension in a system, as text ("ft/s", "slug ft^2").
std::string SystemUnitText(const Dimension& dimension, UnitSystem system);

}  // namespace bifctl
