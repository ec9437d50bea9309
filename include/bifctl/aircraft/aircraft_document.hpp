// The TOML document of an aircraft file as the readers of its sections see
// it (aircraft_loader.hpp, aircraft_build_ups.hpp): typed access to fields
// with units, each error an InputError with file, line, column, the field's
// path and the offending line under a caret. Values are finite (no inf or
// nan, also not after a unit conversion).
#pragma once

#include <toml++/toml.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "bifctl/aircraft/units.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/source_text.hpp"

namespace bifctl {

// The closest of `candidates` to `name` (at most two edits, fewer for short
// names), or "".
std::string ClosestName(const std::string& name, const std::vector<std::string>& candidates);
// " (did you mean 'X'?)" or "".
std::string DidYouMean(const std::string& name, const std::vector<std::string>& candidates);
std::string Join(const std::vector<std::string>& names);
// "table", "array", "string", "integer", "number", "boolean", "date or time".
const char* TypeName(const toml::node& node);

// A dimension from its exponents.
Dimension Dim(int length, int mass, int time, int angle = 0);
// The unit of `dimension` in `system`, worth 1 there.
Unit SystemUnit(const Dimension& dimension, UnitSystem system);

class AircraftDocument {
 public:
  // (key, value) in file order.
  using Fields = std::vector<std::pair<std::string, const toml::node*>>;

  AircraftDocument(std::string text, std::string file);

  // The pre-scan of toml_guard.hpp, then toml++.
  toml::table Parse() const;

  const std::string& file() const { return file_; }
  UnitSystem units() const { return units_; }
  void set_units(UnitSystem units) { units_ = units; }

  SourceLocation At(const toml::source_position& pos) const {
    return {file_, static_cast<int>(pos.line), static_cast<int>(pos.column)};
  }
  SourceLocation At(const toml::node& node) const;
  // Where the key of a value read through Entries is.
  SourceLocation KeyOf(const toml::node& node) const;
  [[noreturn]] void Fail(const SourceLocation& where, const std::string& message,
                         int length = 1) const;
  // Where byte `offset` of the string held by `node` is.
  SourceLocation InString(const toml::node& node, size_t offset) const;
  // An error under bytes [offset, offset + length) of the string held by `node`.
  [[noreturn]] void FailInString(const toml::node& node, size_t offset, size_t length,
                                 const std::string& message) const;

  // The entries of a table in file order, each checked against `known`
  // (unknown: an error at the key with the closest known name).
  Fields Entries(const toml::table& table, const std::string& path,
                 const std::vector<std::string>& known);
  static std::string Field(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static const toml::node* Find(const Fields& fields, const std::string& key);
  const toml::node& Required(const Fields& fields, const std::string& path, const std::string& key,
                             const SourceLocation& table_where) const;
  const toml::table& AsTable(const toml::node& node, const std::string& path) const;
  std::string String(const toml::node& node, const std::string& path) const;
  // A finite number.
  double Number(const toml::node& node, const std::string& path) const;
  std::vector<double> Numbers(const toml::node& node, const std::string& path) const;
  Unit UnitOf(const toml::node& node, const std::string& path) const;
  // A quantity: "300 ft^2" (number and unit) converted into the model's unit
  // system, or a bare number when the quantity is dimensionless.
  double Quantity(const toml::node& node, const std::string& path, const Dimension& expected) const;
  // A value in a given unit (controls): "0.5 deg" converted to `unit`.
  double QuantityIn(const toml::node& node, const std::string& path, const Unit& unit) const;
  // `value` (read from `node`) must be > 0: "{path}: must be positive, got {value} ({why})".
  void RequirePositive(const toml::node& node, const std::string& path, double value,
                       const char* why) const;

 private:
  SourceText source_;
  std::string file_;
  UnitSystem units_ = UnitSystem::kEnglish;
  std::map<const toml::node*, toml::source_position> key_position_;
};

}  // namespace bifctl
