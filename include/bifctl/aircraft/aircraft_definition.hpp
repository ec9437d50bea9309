// What an aircraft file compiles to (aircraft_loader.hpp reads it,
// AircraftModel in aircraft_file.hpp evaluates it): the constants of the
// rigid body, the engine, and one tape (model/tape.hpp) with every
// expression of the build-ups, evaluated over an environment of the motion
// variables, air data, controls and [variables].
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/aircraft/aircraft_file.hpp"
#include "bifctl/aircraft/table.hpp"
#include "bifctl/aircraft/units.hpp"
#include "bifctl/model/tape.hpp"

namespace bifctl {

namespace aircraft_file {

inline constexpr int kCoefficientCount = 6;
inline constexpr const char* kCoefficientNames[kCoefficientCount] = {"CX", "CY", "CZ",
                                                                     "Cl", "Cm", "Cn"};

// The variables every build-up can use, in the order they are stored at the
// start of the evaluation environment; the controls follow, then the
// variables of [variables].
enum BaseVariable {
  kSpeed,
  kAlpha,
  kBeta,
  kPhi,
  kTheta,
  kRollRate,
  kPitchRate,
  kYawRate,
  kAltitude,
  kMach,
  kDynamicPressure,
  kDensity,
  kPower,
  kXcg,
  kWingArea,
  kSpan,
  kChord,
  kReferenceCg,
  kGravity,
  kBaseVariableCount
};

// Parameters after the controls, in the order of the F-16 built-ins (so an
// aircraft file and the built-in take the same parameter vector).
enum CommonParameter {
  kParameterXcg,
  kParameterMass,
  kParameterIxx,
  kParameterIyy,
  kParameterIzz,
  kParameterIxz,
  kParameterIxy,
  kParameterIyz,
  kParameterEngineMomentum,
  kParameterThrustPitch,
  kParameterThrustYaw,
  kParameterNozzleArm,
  kParameterGravity,
  kCommonParameterCount
};

enum class AtmosphereModel { kStevensLewis, kIsa };
enum class EngineType { kNone, kStevensLewis, kTable };

inline constexpr double kFoot = 0.3048;
inline constexpr double kSlugPerCubicFootInSi = 4.4482216152605 / kFoot / (kFoot * kFoot * kFoot);
inline constexpr double kPsfInSi = 4.4482216152605 / (kFoot * kFoot);

// One term of a build-up: a table value or an expression (results of the
// tape), times an optional multiplier (a tape result).
struct Term {
  int table = -1;
  int value_result = -1;
  int multiplier_result = -1;
};

struct TableUse {
  GriddedTable table;
  std::vector<int> variable;  // environment index per axis
  std::vector<double> scale;  // variable value -> axis unit
};

}  // namespace aircraft_file

struct AircraftDefinition {
  using AtmosphereModel = aircraft_file::AtmosphereModel;
  using EngineType = aircraft_file::EngineType;
  using Term = aircraft_file::Term;
  using TableUse = aircraft_file::TableUse;
  static constexpr int kCoefficientCount = aircraft_file::kCoefficientCount;

  AircraftForm form = AircraftForm::kFlight;
  UnitSystem units = UnitSystem::kEnglish;
  double wing_area = 0, span = 0, chord = 0;
  std::optional<double> reference_cg;
  AtmosphereModel atmosphere = AtmosphereModel::kStevensLewis;
  int control_count = 0;
  EngineType engine = EngineType::kNone;
  int throttle_control = -1;
  int idle_table = -1, military_table = -1, maximum_table = -1;
  double gearing_breakpoint = 0;
  std::vector<double> gearing_below, gearing_above;  // ascending powers of throttle
  std::vector<Term> thrust_terms;
  int variable_count = 0;  // [variables], stored after the controls
  Tape tape;
  std::vector<TableUse> tables;
  std::array<std::vector<Term>, kCoefficientCount> coefficients;
  std::vector<std::string> equation_text;
  int environment_size() const {
    return aircraft_file::kBaseVariableCount + control_count + variable_count;
  }
};

}  // namespace bifctl
