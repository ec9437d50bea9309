// Parsing of values given on the command line or in files: plain numbers in C
// notation, and angles with a unit suffix (15deg, 0.3rad).
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace bifctl {

// A number, optionally followed by "deg" (converted to radians) or "rad".
// nullopt if the text is not such a value.
std::optional<double> ParseValue(const std::string& text);

// "name=value" -> (name, value); InputError with the offending text otherwise.
std::pair<std::string, double> ParseAssignment(const std::string& text, const std::string& option);

}  // namespace bifctl
