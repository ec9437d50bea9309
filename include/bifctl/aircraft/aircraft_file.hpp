// Aircraft described as data: a TOML aircraft file (format in
// docs/aircraft-files.md) gives mass properties, geometry, the atmosphere,
// the engine and the aerodynamic coefficient build-ups (sums of polynomial,
// expression and 1-4-D table terms over named variables, with units on
// every dimensional quantity). AircraftModel puts them on the rigid-body
// equations (rigid_body.hpp, reduced_forms.hpp) in one of the forms the
// built-in F-16 has, with the same state and parameter lists, so every
// analysis (trim, continue, hopf, simulate) works on it with exact
// derivatives.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/table.hpp"
#include "bifctl/aircraft/units.hpp"
#include "bifctl/model/generic_model.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// The equations of motion an aircraft file is put on (the same forms as the
// F-16 built-ins: f16, f16_flight, f16_long, f16_roll, f16_roll7).
// "full", "flight", "longitudinal", "roll_coupling", "roll_coupling_gravity"
std::string ToString(AircraftForm form);
std::optional<AircraftForm> AircraftFormFromString(const std::string& text);

struct AircraftFileOptions {
  std::optional<AircraftForm> form;            // instead of [aircraft] form
  std::optional<Interpolation> interpolation;  // for every table, instead of the file's choice
};

struct AircraftDefinition;  // what the file says, compiled (aircraft_file.cpp)

class AircraftModel final : public GenericModel<AircraftModel> {
 public:
  // InputError "file:line:column: field: message" (with the offending line)
  // for every malformed input: TOML syntax, a missing required field, a wrong
  // type, an unknown field or name (with a suggestion), an unknown unit or a
  // unit of the wrong dimension, a table whose values do not match its axes,
  // breakpoints that do not increase, an unknown variable in a build-up.
  static std::shared_ptr<AircraftModel> LoadFile(const std::string& path,
                                                 const AircraftFileOptions& options = {});
  // `source_name` stands for the file in messages; table files (csv = ...)
  // are resolved relative to `base_directory`.
  static std::shared_ptr<AircraftModel> LoadString(const std::string& text,
                                                   const std::string& source_name,
                                                   const std::string& base_directory,
                                                   const AircraftFileOptions& options = {});

  const ModelInfo& info() const override { return info_; }
  std::vector<std::string> EquationText() const override;

  AircraftForm form() const;
  UnitSystem unit_system() const;
  // The tables of the file (after mirroring and unit conversion).
  std::vector<const GriddedTable*> Tables() const;

 private:
  AircraftModel(std::shared_ptr<const AircraftDefinition> definition, ModelInfo info);
  friend class GenericModel<AircraftModel>;
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const;
  std::shared_ptr<const AircraftDefinition> definition_;
  ModelInfo info_;
};

// Rhs is defined in aircraft_file.cpp, which instantiates the evaluations.
extern template class GenericModel<AircraftModel>;

// True for a path ending in ".aircraft.toml" or a TOML file with a top-level
// [aircraft] table (so that LoadModel can tell aircraft files from model
// files): IsAircraftText given the file's text (read once, so that a pipe
// works), IsAircraftFile reading it.
bool IsAircraftText(const std::string& path, std::string_view text);
bool IsAircraftFile(const std::string& path);

}  // namespace bifctl
