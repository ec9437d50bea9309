// The build-ups of an aircraft file: the named variables the expressions,
// polynomials and table axes use, the [variables] section, the [tables]
// (inline or from CSV files, mirrored, converted into the file's units) and
// the terms of the coefficient and thrust build-ups, all compiled into one
// tape (aircraft_definition.hpp). Used by the loader (aircraft_loader.hpp).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bifctl/aircraft/aircraft_definition.hpp"
#include "bifctl/aircraft/aircraft_document.hpp"

namespace bifctl {

class BuildUpCompiler {
 public:
  // Table files (csv = ...) are resolved relative to `base_directory`.
  BuildUpCompiler(AircraftDocument* document, const AircraftFileOptions& options,
                  std::string base_directory);

  void set_default_interpolation(Interpolation interpolation) {
    default_interpolation_ = interpolation;
  }

  // A variable read from the environment at `environment_index`.
  void AddVariable(const std::string& name, int environment_index, const Unit& unit);
  bool HasVariable(const std::string& name) const { return variables_.count(name) > 0; }
  // [variables]: expressions of the variables so far (and of earlier
  // entries), stored in the environment from `first_index` on; returns how
  // many.
  int LoadVariables(const AircraftDocument::Fields& entries, int first_index);

  // [tables.NAME]
  void LoadTable(const std::string& name, const toml::node& node, AircraftDefinition* d);
  // An array of terms; `tables_only` for thrust (table terms of a force).
  std::vector<aircraft_file::Term> LoadTerms(const toml::node& node, const std::string& path,
                                             bool tables_only, const Dimension& table_dimension);
  // The table named by the string `name_node` (at `path`), whose values must
  // have `dimension` (`need` says why, for the message).
  int FindTable(const toml::node& name_node, const std::string& path, const Dimension& dimension,
                const std::string& need) const;

  // The program of every expression, its results in the order compiled.
  Tape Finish();

 private:
  struct Variable {
    int environment_index;
    Unit unit;
    int32_t slot = -1;  // [variables]: the slot of its value in the program
  };
  // The tape result of the expression `text` (held by `node`, for messages).
  int CompileExpression(const toml::node& node, const std::string& path, const std::string& text);
  [[noreturn]] void UnknownVariable(const toml::node& node, size_t offset, const std::string& path,
                                    const std::string& name) const;

  AircraftDocument& doc_;
  AircraftFileOptions options_;
  std::string base_directory_;
  Interpolation default_interpolation_ = Interpolation::kCubicSpline;
  std::map<std::string, Variable> variables_;
  std::vector<std::string> variable_names_;
  std::map<std::string, int> table_index_;
  std::vector<std::string> table_names_;
  std::vector<Dimension> table_dimension_;
  std::vector<std::string> table_unit_text_;
  TapeBuilder builder_;
  std::vector<int32_t> results_;  // tape slots, in result order
};

}  // namespace bifctl
