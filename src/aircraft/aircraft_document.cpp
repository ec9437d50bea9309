#include "bifctl/aircraft/aircraft_document.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "bifctl/model/expression.hpp"
#include "bifctl/model/toml_guard.hpp"

namespace bifctl {

std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best_name;
  // At most two edits, fewer for short names ("U" is not a typo of "T1").
  int best = std::min(3, static_cast<int>(name.size()) / 2 + 2);
  for (const std::string& candidate : candidates) {
    const int d = EditDistance(name, candidate, best);
    if (d < best) best = d, best_name = candidate;
  }
  return best_name;
}

std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string closest = ClosestName(name, candidates);
  return closest.empty() ? "" : fmt::format(" (did you mean '{}'?)", closest);
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

const char* TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "table";
    case toml::node_type::array:
      return "array";
    case toml::node_type::string:
      return "string";
    case toml::node_type::integer:
      return "integer";
    case toml::node_type::floating_point:
      return "number";
    case toml::node_type::boolean:
      return "boolean";
    default:
      return "date or time";
  }
}

Dimension Dim(int length, int mass, int time, int angle) {
  Dimension d;
  d.length = length, d.mass = mass, d.time = time, d.angle = angle;
  return d;
}

Unit SystemUnit(const Dimension& dimension, UnitSystem system) {
  Unit unit;
  unit.text = SystemUnitText(dimension, system);
  unit.dimension = dimension;
  // One system unit is worth 1 in its own system; the other factor is not
  // needed (models compute in one system).
  unit.english_factor = unit.si_factor = 1.0;
  return unit;
}

AircraftDocument::AircraftDocument(std::string text, std::string file)
    : source_(std::move(text)), file_(std::move(file)) {}

toml::table AircraftDocument::Parse() const {
  CheckTomlText(source_, file_);
  try {
    return toml::parse(source_.text(), file_);
  } catch (const toml::parse_error& e) {
    Fail(At(e.source().begin), fmt::format("TOML syntax error: {}", e.description()));
  }
}

SourceLocation AircraftDocument::At(const toml::node& node) const {
  const auto pos = node.source().begin;
  if (pos.line == 0) return {file_, 1, 1};
  return At(pos);
}

SourceLocation AircraftDocument::KeyOf(const toml::node& node) const {
  auto it = key_position_.find(&node);
  return it == key_position_.end() ? At(node) : At(it->second);
}

void AircraftDocument::Fail(const SourceLocation& where, const std::string& message,
                            int length) const {
  throw InputError(where, message, source_.ExcerptAt(where.line, where.column, length));
}

SourceLocation AircraftDocument::InString(const toml::node& node, size_t offset) const {
  const SourceLocation where = At(node);
  const auto p = source_.InString(where.line, where.column, offset);
  return {file_, p.line, p.column};
}

void AircraftDocument::FailInString(const toml::node& node, size_t offset, size_t length,
                                    const std::string& message) const {
  const SourceLocation begin = InString(node, offset);
  const SourceLocation end = InString(node, offset + std::max<size_t>(length, 1));
  Fail(begin, message, end.line == begin.line ? std::max(end.column - begin.column, 1) : 1);
}

AircraftDocument::Fields AircraftDocument::Entries(const toml::table& table,
                                                   const std::string& path,
                                                   const std::vector<std::string>& known) {
  Fields entries;
  for (const auto& [key, node] : table) {
    entries.emplace_back(std::string(key.str()), &node);
    key_position_[&node] = key.source().begin;
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto pa = a.second->source().begin, pb = b.second->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  if (!known.empty()) {
    for (const auto& [key, node] : entries) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        Fail(KeyOf(*node),
             fmt::format("{}: unknown field '{}'{} (known: {})", Abbreviate(Field(path, key)),
                         Abbreviate(key), DidYouMean(key, known), Join(known)),
             static_cast<int>(key.size()));
      }
    }
  }
  return entries;
}

const toml::node* AircraftDocument::Find(const Fields& fields, const std::string& key) {
  for (const auto& [k, node] : fields)
    if (k == key) return node;
  return nullptr;
}

const toml::node& AircraftDocument::Required(const Fields& fields, const std::string& path,
                                             const std::string& key,
                                             const SourceLocation& table_where) const {
  if (const toml::node* node = Find(fields, key)) return *node;
  Fail(table_where, fmt::format("{}: missing required field '{}'", Field(path, key), key));
}

const toml::table& AircraftDocument::AsTable(const toml::node& node,
                                             const std::string& path) const {
  if (!node.is_table()) {
    Fail(At(node), fmt::format("{}: expected a table, got a {}", path, TypeName(node)));
  }
  return *node.as_table();
}

std::string AircraftDocument::String(const toml::node& node, const std::string& path) const {
  if (auto s = node.value<std::string>()) return *s;
  Fail(At(node), fmt::format("{}: expected a string, got a {}", path, TypeName(node)));
}

double AircraftDocument::Number(const toml::node& node, const std::string& path) const {
  if (!node.is_number()) {
    Fail(At(node), fmt::format("{}: expected a number, got a {}", path, TypeName(node)));
  }
  const double value = *node.value<double>();
  if (!std::isfinite(value)) {
    Fail(At(node), fmt::format("{}: {} is not a finite number", path, value));
  }
  return value;
}

std::vector<double> AircraftDocument::Numbers(const toml::node& node,
                                              const std::string& path) const {
  if (!node.is_array()) {
    Fail(At(node), fmt::format("{}: expected an array of numbers, got a {}", path, TypeName(node)));
  }
  std::vector<double> out;
  int k = 0;
  for (const toml::node& item : *node.as_array()) {
    out.push_back(Number(item, fmt::format("{}[{}]", path, k++)));
  }
  return out;
}

Unit AircraftDocument::UnitOf(const toml::node& node, const std::string& path) const {
  const std::string text = String(node, path);
  std::string why;
  if (auto unit = ParseUnit(text, &why)) return *unit;
  FailInString(node, 0, text.size(), fmt::format("{}: {}", path, why));
}

double AircraftDocument::Quantity(const toml::node& node, const std::string& path,
                                  const Dimension& expected) const {
  const bool dimensionless = expected == Dimension{};
  if (node.is_number()) {
    if (dimensionless) return Number(node, path);
    Fail(At(node), fmt::format("{}: a {} needs a unit, e.g. \"{} {}\"", path, expected.ToString(),
                               *node.value<double>(), SystemUnitText(expected, units_)));
  }
  if (!node.is_string()) {
    Fail(At(node), fmt::format("{}: expected a quantity such as \"{}\", got a {}", path,
                               dimensionless ? "0.35" : "1 " + SystemUnitText(expected, units_),
                               TypeName(node)));
  }
  const std::string text = *node.value<std::string>();
  double value = 0.0;
  const char* begin = text.data();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin) {
    FailInString(node, 0, text.size(),
                 fmt::format("{}: '{}' does not start with a number", path, Abbreviate(text)));
  }
  const size_t unit_offset = static_cast<size_t>(end - begin);
  if (!std::isfinite(value)) {
    FailInString(node, 0, unit_offset,
                 fmt::format("{}: '{}' is not a finite number", path,
                             Abbreviate(text.substr(0, unit_offset))));
  }
  std::string unit_text = text.substr(unit_offset);
  const size_t lead = unit_text.find_first_not_of(' ');
  unit_text = lead == std::string::npos ? "" : unit_text.substr(lead);
  if (unit_text.empty()) {
    if (dimensionless) return value;
    FailInString(node, 0, text.size(),
                 fmt::format("{}: '{}' has no unit (a {}, e.g. \"{} {}\")", path, Abbreviate(text),
                             expected.ToString(), value, SystemUnitText(expected, units_)));
  }
  std::string why;
  const std::optional<Unit> unit = ParseUnit(unit_text, &why);
  const size_t unit_column = unit_offset + (lead == std::string::npos ? 0 : lead);
  if (!unit) FailInString(node, unit_column, unit_text.size(), fmt::format("{}: {}", path, why));
  if (!(unit->dimension == expected)) {
    FailInString(node, unit_column, unit_text.size(),
                 fmt::format("{}: unit '{}' is a {}, expected a {} (e.g. {})", path,
                             Abbreviate(unit_text), unit->dimension.ToString(), expected.ToString(),
                             SystemUnitText(expected, units_)));
  }
  const double factor = unit->InSystem(units_);
  const double converted = factor == 1.0 ? value : value * factor;
  if (!std::isfinite(converted)) {
    FailInString(node, 0, text.size(),
                 fmt::format("{}: '{}' is out of the range of double precision in {} units", path,
                             Abbreviate(text), ToString(units_)));
  }
  return converted;
}

double AircraftDocument::QuantityIn(const toml::node& node, const std::string& path,
                                    const Unit& unit) const {
  const double in_system = Quantity(node, path, unit.dimension);
  const double factor = unit.InSystem(units_);
  const double value = factor == 1.0 ? in_system : in_system / factor;
  if (!std::isfinite(value)) {
    Fail(At(node), fmt::format("{}: out of the range of double precision in {}", path, unit.text));
  }
  return value;
}

void AircraftDocument::RequirePositive(const toml::node& node, const std::string& path,
                                       double value, const char* why) const {
  if (!(value > 0)) {
    Fail(At(node), fmt::format("{}: must be positive, got {} ({})", path, value, why));
  }
}

}  // namespace bifctl
