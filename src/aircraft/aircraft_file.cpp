#include "bifctl/aircraft/aircraft_file.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "bifctl/aircraft/aircraft_definition.hpp"
#include "bifctl/aircraft/aircraft_loader.hpp"
#include "bifctl/aircraft/atmosphere.hpp"
#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/rigid_body.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/expression.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/tape.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

using namespace aircraft_file;  // NOLINT: the evaluation uses all of its names

using std::cos, std::sin;

std::string ToString(AircraftForm form) {
  switch (form) {
    case AircraftForm::kFull:
      return "full";
    case AircraftForm::kFlight:
      return "flight";
    case AircraftForm::kLongitudinal:
      return "longitudinal";
    case AircraftForm::kRollCoupling:
      return "roll_coupling";
    case AircraftForm::kRollCouplingWithGravity:
      return "roll_coupling_gravity";
  }
  return "flight";
}

std::optional<AircraftForm> AircraftFormFromString(const std::string& text) {
  for (AircraftForm form : {AircraftForm::kFull, AircraftForm::kFlight, AircraftForm::kLongitudinal,
                            AircraftForm::kRollCoupling, AircraftForm::kRollCouplingWithGravity}) {
    if (ToString(form) == text) return form;
  }
  return std::nullopt;
}

// ---- evaluation -----------------------------------------------------------

namespace {

template <class T>
T Polynomial(const std::vector<double>& c, const T& x) {
  T sum(c.back());
  for (size_t k = c.size() - 1; k-- > 0;) sum = sum * x + c[k];
  return sum;
}

// The 1976 standard atmosphere (troposphere and lower stratosphere, to
// 20 km), SI: speed m/s, altitude m.
template <class T>
AirData<T> StandardAtmosphere(const T& speed, const T& altitude) {
  using std::exp, std::pow, std::sqrt;
  constexpr double kGasConstant = 287.05287, kG0 = 9.80665, kLapse = 0.0065;
  T temperature, pressure;
  if (BaseValue(altitude) < 11000.0) {
    temperature = 288.15 - kLapse * altitude;
    pressure = 101325.0 * pow(temperature * (1.0 / 288.15), kG0 / (kLapse * kGasConstant));
  } else {
    temperature = T(216.65);
    pressure = 22632.06 * exp(-kG0 / (kGasConstant * 216.65) * (altitude - 11000.0));
  }
  const T density = pressure / (kGasConstant * temperature);
  return {density, temperature, speed / sqrt(1.4 * kGasConstant * temperature),
          0.5 * density * speed * speed, pressure};
}

}  // namespace

AircraftModel::AircraftModel(std::shared_ptr<const AircraftDefinition> definition, ModelInfo info)
    : definition_(std::move(definition)), info_(std::move(info)) {}

std::shared_ptr<AircraftModel> AircraftModel::LoadString(const std::string& text,
                                                         const std::string& source_name,
                                                         const std::string& base_directory,
                                                         const AircraftFileOptions& options) {
  auto definition = std::make_shared<AircraftDefinition>();
  ModelInfo info;
  LoadAircraftDefinition(text, source_name, base_directory, options, definition.get(), &info);
  return std::shared_ptr<AircraftModel>(new AircraftModel(definition, std::move(info)));
}

std::shared_ptr<AircraftModel> AircraftModel::LoadFile(const std::string& path,
                                                       const AircraftFileOptions& options) {
  const std::string directory = std::filesystem::path(path).parent_path().string();
  return LoadString(ReadInputFile(path, "aircraft file"), path, directory.empty() ? "." : directory,
                    options);
}

AircraftForm AircraftModel::form() const { return definition_->form; }
UnitSystem AircraftModel::unit_system() const { return definition_->units; }
std::vector<const GriddedTable*> AircraftModel::Tables() const {
  std::vector<const GriddedTable*> out;
  for (const TableUse& t : definition_->tables) out.push_back(&t.table);
  return out;
}
std::vector<std::string> AircraftModel::EquationText() const { return definition_->equation_text; }

template <class T>
void AircraftModel::Rhs(const T* x, const T* par, const T* u, T* f) const {
  const AircraftDefinition& d = *definition_;
  const T zero(0.0);
  const int controls = d.control_count;
  const T* common = par + controls;
  const int extra = controls + kCommonParameterCount;
  T altitude = zero, power = zero;
  const MotionVariables<T> motion = UnpackMotion(d.form, x, par + extra, &altitude);
  const auto& [speed, alpha, beta, phi, theta, psi, p, q, r] = motion;
  const size_t environment_size = d.environment_size();
  const size_t program_size = d.tape.code().size();
  T* environment = TapeScratch<T, AircraftModel>(environment_size + program_size + d.tables.size());
  T* program = environment + environment_size;
  T* table_value = program + program_size;
  for (int k = 0; k < controls; ++k) environment[kBaseVariableCount + k] = par[k] + u[k];

  T commanded_power = zero;
  const bool power_state = d.form == AircraftForm::kFull && d.engine == EngineType::kStevensLewis;
  if (d.engine == EngineType::kStevensLewis) {
    const T& throttle = environment[kBaseVariableCount + d.throttle_control];
    commanded_power = BaseValue(throttle) <= d.gearing_breakpoint
                          ? Polynomial(d.gearing_below, throttle)
                          : Polynomial(d.gearing_above, throttle);
    power = power_state ? x[12] : commanded_power;  // else the engine is in steady state
  }

  AirData<T> air;
  if (d.atmosphere == AtmosphereModel::kStevensLewis) {
    if (d.units == UnitSystem::kEnglish) {
      air = StevensLewisAtmosphere(speed, altitude);
    } else {
      air = StevensLewisAtmosphere(speed * (1.0 / kFoot), altitude * (1.0 / kFoot));
      air.density = air.density * kSlugPerCubicFootInSi;
      air.dynamic_pressure = air.dynamic_pressure * kPsfInSi;
    }
  } else {
    if (d.units == UnitSystem::kSi) {
      air = StandardAtmosphere(speed, altitude);
    } else {
      air = StandardAtmosphere(speed * kFoot, altitude * kFoot);
      air.density = air.density * (1.0 / kSlugPerCubicFootInSi);
      air.dynamic_pressure = air.dynamic_pressure * (1.0 / kPsfInSi);
    }
  }
  environment[kSpeed] = speed, environment[kAlpha] = alpha, environment[kBeta] = beta;
  environment[kPhi] = phi, environment[kTheta] = theta;
  environment[kRollRate] = p, environment[kPitchRate] = q, environment[kYawRate] = r;
  environment[kAltitude] = altitude, environment[kMach] = air.mach;
  environment[kDynamicPressure] = air.dynamic_pressure, environment[kDensity] = air.density;
  environment[kPower] = power, environment[kXcg] = common[kParameterXcg];
  environment[kWingArea] = T(d.wing_area), environment[kSpan] = T(d.span);
  environment[kChord] = T(d.chord), environment[kReferenceCg] = T(d.reference_cg.value_or(0.0));
  environment[kGravity] = common[kParameterGravity];

  d.tape.Run(environment, environment, environment, program);
  const std::vector<int32_t>& results = d.tape.results();
  const int first_user = kBaseVariableCount + controls;
  for (int k = 0; k < d.variable_count; ++k) environment[first_user + k] = program[results[k]];
  for (size_t t = 0; t < d.tables.size(); ++t) {
    const TableUse& use = d.tables[t];
    std::array<T, GriddedTable::kMaxAxes> coords;
    for (size_t a = 0; a < use.variable.size(); ++a) {
      coords[a] = use.scale[a] == 1.0 ? environment[use.variable[a]]
                                      : environment[use.variable[a]] * use.scale[a];
    }
    table_value[t] = use.table.Evaluate(coords.data());
  }
  auto sum = [&](const std::vector<Term>& terms) {
    T total = zero;
    for (size_t k = 0; k < terms.size(); ++k) {
      const Term& term = terms[k];
      T value = term.table >= 0 ? table_value[term.table] : program[results[term.value_result]];
      if (term.multiplier_result >= 0) value = value * program[results[term.multiplier_result]];
      total = k == 0 ? value : total + value;
    }
    return total;
  };
  T c[kCoefficientCount];
  for (int k = 0; k < kCoefficientCount; ++k) c[k] = sum(d.coefficients[k]);
  if (d.reference_cg) {
    // Moments about the c.g. from moments about the reference point (on the
    // body x axis, xcg and xcg_ref in fractions of cbar, positive aft):
    // M_cg = M_ref + (r_ref - r_cg) x F.
    const T shift = *d.reference_cg - common[kParameterXcg];
    c[4] = c[4] + c[2] * shift;
    c[5] = c[5] - c[1] * shift * (d.chord / d.span);
  }

  T thrust = zero;
  if (d.engine == EngineType::kStevensLewis) {
    // The book's THRUST: idle-military below 50 % power, military-maximum
    // above.
    const T idle = table_value[d.idle_table], mil = table_value[d.military_table];
    if (BaseValue(power) < 50.0) {
      thrust = idle + (mil - idle) * (0.02 * power);
    } else {
      const T max = table_value[d.maximum_table];
      thrust = mil + (max - mil) * (0.02 * (power - 50.0));
    }
  } else if (d.engine == EngineType::kTable) {
    thrust = sum(d.thrust_terms);
  }

  const T qs = air.dynamic_pressure * d.wing_area;
  const T ct = cos(common[kParameterThrustPitch]);
  const Vec3<T> thrust_force = {thrust * ct * cos(common[kParameterThrustYaw]),
                                thrust * ct * sin(common[kParameterThrustYaw]),
                                thrust * sin(common[kParameterThrustPitch])};
  const Vec3<T> arm = {-common[kParameterNozzleArm], zero, zero};
  const Vec3<T> thrust_moment = Cross(arm, thrust_force);
  RigidBodyLoads<T> loads;
  loads.mass = common[kParameterMass];
  loads.inertia = {common[kParameterIxx], common[kParameterIyy], common[kParameterIzz],
                   common[kParameterIxy], common[kParameterIxz], common[kParameterIyz]};
  loads.force = {qs * c[0] + thrust_force[0], qs * c[1] + thrust_force[1],
                 qs * c[2] + thrust_force[2]};
  loads.moment = {qs * d.span * c[3] + thrust_moment[0], qs * d.chord * c[4] + thrust_moment[1],
                  qs * d.span * c[5] + thrust_moment[2]};
  loads.rotor_momentum = {common[kParameterEngineMomentum], zero, zero};
  loads.gravity = common[kParameterGravity];

  MotionRates(d.form, motion, loads, f);
  if (power_state) f[12] = F16PowerRate(power, commanded_power);
}

bool IsAircraftText(const std::string& path, std::string_view text) {
  if (path.ends_with(".aircraft.toml")) return true;
  while (!text.empty()) {
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    const size_t a = line.find_first_not_of(" \t");
    if (a == std::string_view::npos) continue;
    const size_t b = line.find_last_not_of(" \t\r");
    if (line.substr(a, b - a + 1) == "[aircraft]") return true;
  }
  return false;
}

bool IsAircraftFile(const std::string& path) {
  if (path.ends_with(".aircraft.toml")) return true;
  try {
    return IsAircraftText(path, ReadInputFile(path, "model file"));
  } catch (const InputError&) {
    return false;
  }
}

template class GenericModel<AircraftModel>;

}  // namespace bifctl
