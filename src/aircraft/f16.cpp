#include "bifctl/aircraft/f16.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

#include "bifctl/aircraft/atmosphere.hpp"
#include "bifctl/aircraft/csv_grid.hpp"
#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/rigid_body.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_files.hpp"

namespace bifctl {

namespace {

using std::cos, std::sin;

constexpr double kDegPerRad = 180.0 / M_PI;  // controls: exact conversion

// The CSVs of shared/data/f16, compiled in (empty when absent at configure).
const std::pair<const char*, const char*> kCompiledCsv[] = {
#include "f16_data.inc"
    {nullptr, nullptr}};

using CsvSource = std::function<std::string(const std::string& name)>;

GriddedTable Table2(const CsvGrid& g, const std::string& name, const std::string& column_axis,
                    Interpolation interpolation) {
  return GriddedTable(name, "1",
                      {{"alpha_deg", "deg", g.rows}, {column_axis, "deg", g.NumericColumns()}},
                      g.Flattened(), interpolation);
}

// Cl, Cn are stored for |beta| >= 0 with a zero beta = 0 column; the book
// multiplies by sign(beta). Mirrored onto a signed beta axis the linear
// interpolant is the book's rule exactly (also when extrapolating), and the
// cubic one is smooth (odd) through beta = 0.
GriddedTable OddInBeta(const CsvGrid& g, const std::string& name, Interpolation interpolation) {
  const std::vector<double> abs_beta = g.NumericColumns();
  if (abs_beta.empty() || abs_beta[0] != 0.0) {
    throw InputError({g.file, 1, 0}, "the first |beta| column must be 0");
  }
  std::vector<double> beta;
  for (size_t c = abs_beta.size(); c-- > 1;) beta.push_back(-abs_beta[c]);
  beta.insert(beta.end(), abs_beta.begin(), abs_beta.end());
  std::vector<double> values;
  for (const auto& row : g.values) {
    for (size_t c = row.size(); c-- > 1;) values.push_back(-row[c]);
    values.insert(values.end(), row.begin(), row.end());
  }
  return GriddedTable(name, "1", {{"alpha_deg", "deg", g.rows}, {"beta_deg", "deg", beta}}, values,
                      interpolation);
}

GriddedTable ThrustTable(const CsvGrid& g, const std::string& name, Interpolation interpolation) {
  return GriddedTable(name, "lbf",
                      {{"mach", "1", g.rows}, {"altitude_ft", "ft", g.NumericColumns()}},
                      g.Flattened(), interpolation);
}

std::shared_ptr<const F16Tables> MakeTables(const CsvSource& source, Interpolation interpolation) {
  auto grid = [&](const std::string& name) { return ParseCsvGrid(source(name), name + ".csv"); };
  auto t = std::make_shared<F16Tables>();
  t->interpolation = interpolation;
  t->cx = Table2(grid("cx"), "CX", "elevator_deg", interpolation);
  t->cm = Table2(grid("cm"), "Cm", "elevator_deg", interpolation);
  const CsvGrid cz = grid("cz");
  t->cz0 =
      GriddedTable("CZ0", "1", {{"alpha_deg", "deg", cz.rows}}, cz.Column("CZ0"), interpolation);
  t->cl = OddInBeta(grid("cl"), "Cl", interpolation);
  t->cn = OddInBeta(grid("cn"), "Cn", interpolation);
  t->dlda = Table2(grid("dlda"), "DLDA", "beta_deg", interpolation);
  t->dldr = Table2(grid("dldr"), "DLDR", "beta_deg", interpolation);
  t->dnda = Table2(grid("dnda"), "DNDA", "beta_deg", interpolation);
  t->dndr = Table2(grid("dndr"), "DNDR", "beta_deg", interpolation);
  const CsvGrid damp = grid("damp");
  const char* names[9] = {"CXq", "CYr", "CYp", "CZq", "Clr", "Clp", "Cmq", "Cnr", "Cnp"};
  for (int k = 0; k < 9; ++k) {
    t->damp[k] = GriddedTable(names[k], "1", {{"alpha_deg", "deg", damp.rows}},
                              damp.Column(names[k]), interpolation);
  }
  t->thrust_idle = ThrustTable(grid("thrust_idle"), "thrust_idle", interpolation);
  t->thrust_mil = ThrustTable(grid("thrust_mil"), "thrust_mil", interpolation);
  t->thrust_max = ThrustTable(grid("thrust_max"), "thrust_max", interpolation);
  return t;
}

}  // namespace

std::vector<const GriddedTable*> F16Tables::All() const {
  std::vector<const GriddedTable*> all = {&cx, &cm, &cz0, &cl, &cn, &dlda, &dldr, &dnda, &dndr};
  for (const auto& d : damp) all.push_back(&d);
  return all;  // thrust tables are checked separately (other coordinates)
}

std::shared_ptr<const F16Tables> LoadF16Tables(const std::string& directory,
                                               Interpolation interpolation) {
  return MakeTables(
      [&](const std::string& name) {
        const std::string path = directory + "/" + name + ".csv";
        std::ifstream in(path);
        if (!in) throw InputError({path, 0, 0}, "cannot read the F-16 data file");
        RecordInputFile(path);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
      },
      interpolation);
}

std::shared_ptr<const F16Tables> BuiltinF16Tables(Interpolation interpolation) {
  static std::mutex mutex;
  static std::map<Interpolation, std::shared_ptr<const F16Tables>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(interpolation); it != cache.end()) return it->second;
  auto tables = MakeTables(
      [](const std::string& name) -> std::string {
        for (const auto& [file, text] : kCompiledCsv) {
          if (file != nullptr && name == file) return text;
        }
        throw InputError(fmt::format(
            "the F-16 data table {}.csv was not compiled in: the build did not find "
            "shared/data/f16 beside the source tree (set BIFCTL_F16_DATA_DIR and re-run cmake)",
            name));
      },
      interpolation);
  cache[interpolation] = tables;
  return tables;
}

template <class T>
F16Coefficients<T> F16Aerodynamics(const F16Tables& t, const T& speed, const T& alpha,
                                   const T& beta, const T& elevator, const T& aileron,
                                   const T& rudder, const T& p, const T& q, const T& r,
                                   const T& xcg) {
  using G = F16Geometry;
  const T d_ail = aileron * (1.0 / 20.0), d_rdr = rudder * (1.0 / 30.0);
  const T tvt = T(0.5) / speed;
  const T b2v = G::kSpan * tvt, cq = G::kChord * q * tvt;
  T d[9];
  for (int k = 0; k < 9; ++k) d[k] = t.damp[k](alpha);
  F16Coefficients<T> c;
  c.cx = t.cx(alpha, elevator) + cq * d[0];
  c.cy = -0.02 * beta + 0.021 * d_ail + 0.086 * d_rdr + b2v * (d[1] * r + d[2] * p);
  const T beta_scaled = beta * (1.0 / 57.3);
  c.cz =
      t.cz0(alpha) * (1.0 - beta_scaled * beta_scaled) - 0.19 * elevator * (1.0 / 25.0) + cq * d[3];
  c.cl = t.cl(alpha, beta) + t.dlda(alpha, beta) * d_ail + t.dldr(alpha, beta) * d_rdr +
         b2v * (d[4] * r + d[5] * p);
  c.cm = t.cm(alpha, elevator) + cq * d[6] + c.cz * (G::kReferenceCg - xcg);
  c.cn = t.cn(alpha, beta) + t.dnda(alpha, beta) * d_ail + t.dndr(alpha, beta) * d_rdr +
         b2v * (d[7] * r + d[8] * p) - c.cy * (G::kReferenceCg - xcg) * (G::kChord / G::kSpan);
  return c;
}

template <class T>
T F16CommandedPower(const T& throttle) {
  return BaseValue(throttle) <= 0.77 ? 64.94 * throttle : 217.38 * throttle - 117.38;
}

template <class T>
T F16Thrust(const F16Tables& t, const T& power, const T& altitude, const T& mach) {
  const T idle = t.thrust_idle(mach, altitude), mil = t.thrust_mil(mach, altitude);
  if (BaseValue(power) < 50.0) return idle + (mil - idle) * (0.02 * power);
  const T max = t.thrust_max(mach, altitude);
  return mil + (max - mil) * (0.02 * (power - 50.0));
}

namespace {
template <class T>
T ReciprocalTimeConstant(const T& dp) {
  if (BaseValue(dp) <= 25.0) return T(1.0);
  if (BaseValue(dp) >= 50.0) return T(0.1);
  return 1.9 - 0.036 * dp;
}
}  // namespace

template <class T>
T F16PowerRate(const T& power, const T& command) {
  T target, rtau;
  if (BaseValue(command) >= 50.0) {
    if (BaseValue(power) >= 50.0) {
      target = command;
      rtau = T(5.0);
    } else {
      target = T(60.0);
      rtau = ReciprocalTimeConstant<T>(target - power);
    }
  } else {
    if (BaseValue(power) >= 50.0) {
      target = T(40.0);
      rtau = T(5.0);
    } else {
      target = command;
      rtau = ReciprocalTimeConstant<T>(target - power);
    }
  }
  return rtau * (target - power);
}

// ---- the model ------------------------------------------------------------

namespace {

// Parameters common to all forms, then the form's own.
enum Parameter {
  kThrottle,
  kElevator,
  kAileron,
  kRudder,
  kXcg,
  kMass,
  kIxx,
  kIyy,
  kIzz,
  kIxz,
  kIxy,
  kIyz,
  kEngineMomentum,
  kThrustPitch,
  kThrustYaw,
  kNozzleArm,
  kGravity,
  kCommonParameterCount
};

const char* FormName(F16Form form) {
  switch (form) {
    case F16Form::kFull:
      return "f16";
    case F16Form::kFlight:
      return "f16_flight";
    case F16Form::kLongitudinal:
      return "f16_long";
    case F16Form::kRollCoupling:
      return "f16_roll";
    case F16Form::kRollCouplingWithGravity:
      return "f16_roll7";
  }
  return "f16";
}

ModelInfo MakeInfo(F16Form form, Interpolation interpolation) {
  ModelInfo info;
  info.name = FormName(form);
  info.source = "built-in";
  const Symbol v{"V", "ft/s", "true airspeed", 502.0};
  const Symbol alpha{"alpha", "rad", "angle of attack", 0.0369};
  const Symbol beta{"beta", "rad", "sideslip angle", 0.0};
  const Symbol phi{"phi", "rad", "roll angle", 0.0};
  const Symbol theta{"theta", "rad", "pitch angle", 0.0369};
  const Symbol p{"p", "rad/s", "roll rate (body x)", 0.0};
  const Symbol q{"q", "rad/s", "pitch rate (body y)", 0.0};
  const Symbol r{"r", "rad/s", "yaw rate (body z)", 0.0};
  const Symbol altitude_parameter{"altitude", "ft", "altitude (held fixed: air data only)", 0.0};
  const std::string tables = ToString(interpolation) + " table interpolation";
  switch (form) {
    case F16Form::kFull:
      info.description = "F-16 (NASA TP-1538, Stevens & Lewis), 13 states, " + tables;
      info.states = {v,
                     alpha,
                     beta,
                     phi,
                     theta,
                     {"psi", "rad", "heading angle", 0.0},
                     p,
                     q,
                     r,
                     {"north", "ft", "north position", 0.0},
                     {"east", "ft", "east position", 0.0},
                     {"altitude", "ft", "altitude (positive up)", 0.0},
                     {"power", "percent", "engine power level (0..100)", 9.0}};
      break;
    case F16Form::kFlight:
      info.description =
          "F-16 flight dynamics, 8 states (heading, position dropped; altitude frozen; engine "
          "power at its commanded value), " +
          tables;
      info.states = {v, alpha, beta, phi, theta, p, q, r};
      break;
    case F16Form::kLongitudinal:
      info.description = "F-16 longitudinal dynamics (beta = p = r = phi = 0), " + tables;
      info.states = {v, alpha, theta, q};
      break;
    case F16Form::kRollCoupling:
      info.description = "F-16 roll coupling, fixed speed, gravity neglected, " + tables;
      info.states = {alpha, beta, p, q, r};
      break;
    case F16Form::kRollCouplingWithGravity:
      info.description = "F-16 roll coupling, fixed speed, with gravity, " + tables;
      info.states = {alpha, beta, p, q, r, phi, theta};
      break;
  }
  info.parameters = {
      {"throttle", "1", "throttle setting 0..1 (engine power command via TGEAR)", 0.1385},
      {"elevator", "rad", "elevator, trailing edge down positive (tables: +-25 deg)", -0.01324},
      {"aileron", "rad", "aileron, positive gives left-wing-down roll (tables: 20 deg norm)", 0.0},
      {"rudder", "rad", "rudder, trailing edge left positive (tables: 30 deg norm)", 0.0},
      {"xcg", "1", "centre-of-mass position, fraction of cbar (data reference 0.35)", 0.35},
      {"mass", "slug",
       "mass, W/g with W = 20490.446 lbf, g = 32.17 ft/s^2: reproduces the check case (App. A "
       "lists W = 20500 lbf)",
       20490.446 / 32.17},
      {"Ixx", "slug ft^2", "roll moment of inertia", 9496.0},
      {"Iyy", "slug ft^2", "pitch moment of inertia", 55814.0},
      {"Izz", "slug ft^2", "yaw moment of inertia", 63100.0},
      {"Ixz", "slug ft^2", "product of inertia int x z dm", 982.0},
      {"Ixy", "slug ft^2", "product of inertia int x y dm", 0.0},
      {"Iyz", "slug ft^2", "product of inertia int y z dm", 0.0},
      {"engine_momentum", "slug ft^2/s", "engine angular momentum along +x body", 160.0},
      {"tv_pitch", "rad", "thrust-vector pitch angle (thrust direction z component sin)", 0.0},
      {"tv_yaw", "rad", "thrust-vector yaw angle (thrust direction y component)", 0.0},
      {"nozzle_arm", "ft", "distance of the thrust point behind the c.g. (book: 0)", 0.0},
      {"g", "ft/s^2", "gravitational acceleration", 32.17}};
  if (form == F16Form::kFlight || form == F16Form::kLongitudinal) {
    info.parameters.push_back(altitude_parameter);
  }
  if (form == F16Form::kRollCoupling || form == F16Form::kRollCouplingWithGravity) {
    info.parameters.push_back({"V", "ft/s", "true airspeed (held fixed)", 502.0});
    info.parameters.push_back(altitude_parameter);
  }
  info.inputs = {{"d_throttle", "1", "throttle increment (feedback)", 0.0},
                 {"d_elevator", "rad", "elevator increment (feedback)", 0.0},
                 {"d_aileron", "rad", "aileron increment (feedback)", 0.0},
                 {"d_rudder", "rad", "rudder increment (feedback)", 0.0}};
  return info;
}

}  // namespace

F16Model::F16Model(F16Form form, std::shared_ptr<const F16Tables> tables)
    : form_(form), tables_(std::move(tables)), info_(MakeInfo(form, tables_->interpolation)) {}

template <class T>
void F16Model::Rhs(const T* x, const T* par, const T* u, T* f) const {
  const T zero(0.0);
  T altitude = zero, power = zero;
  const int extra = kCommonParameterCount;
  const MotionVariables<T> motion = UnpackMotion(form_, x, par + extra, &altitude);
  const auto& [speed, alpha, beta, phi, theta, psi, p, q, r] = motion;
  if (form_ == F16Form::kFull) power = x[12];
  const T throttle = par[kThrottle] + u[0];
  const T elevator = (par[kElevator] + u[1]) * kDegPerRad;
  const T aileron = (par[kAileron] + u[2]) * kDegPerRad;
  const T rudder = (par[kRudder] + u[3]) * kDegPerRad;
  const T commanded_power = F16CommandedPower(throttle);
  if (form_ != F16Form::kFull) power = commanded_power;  // engine in steady state

  using G = F16Geometry;
  const AirData<T> air = StevensLewisAtmosphere(speed, altitude);
  const T thrust = F16Thrust(*tables_, power, altitude, air.mach);
  const F16Coefficients<T> c =
      F16Aerodynamics(*tables_, speed, alpha * G::kBookDegPerRad, beta * G::kBookDegPerRad,
                      elevator, aileron, rudder, p, q, r, par[kXcg]);
  const T qs = air.dynamic_pressure * G::kWingArea;
  const T ct = cos(par[kThrustPitch]);
  const Vec3<T> thrust_force = {thrust * ct * cos(par[kThrustYaw]),
                                thrust * ct * sin(par[kThrustYaw]),
                                thrust * sin(par[kThrustPitch])};
  const Vec3<T> arm = {-par[kNozzleArm], zero, zero};
  const Vec3<T> thrust_moment = Cross(arm, thrust_force);
  RigidBodyLoads<T> loads;
  loads.mass = par[kMass];
  loads.inertia = {par[kIxx], par[kIyy], par[kIzz], par[kIxy], par[kIxz], par[kIyz]};
  loads.force = {qs * c.cx + thrust_force[0], qs * c.cy + thrust_force[1],
                 qs * c.cz + thrust_force[2]};
  loads.moment = {qs * G::kSpan * c.cl + thrust_moment[0], qs * G::kChord * c.cm + thrust_moment[1],
                  qs * G::kSpan * c.cn + thrust_moment[2]};
  loads.rotor_momentum = {par[kEngineMomentum], zero, zero};
  loads.gravity = par[kGravity];

  MotionRates(form_, motion, loads, f);
  if (form_ != F16Form::kFull) return;
  f[12] = F16PowerRate(power, commanded_power);
}

std::vector<std::string> F16Model::EquationText() const {
  std::vector<std::string> text;
  for (const Symbol& s : info_.states) {
    text.push_back(s.name +
                   "' = six-degree-of-freedom rigid body (rigid_body.hpp) with the F-16 "
                   "table build-up (docs/aircraft.md)");
  }
  return text;
}

std::optional<std::string> F16Model::NonSmoothAt(const OperatingPoint& at) const {
  const ModelInfo& i = info_;
  auto state_or = [&](const char* name, double fallback) {
    if (auto k = i.FindState(name)) return at.x[*k];
    if (auto k = i.FindParameter(name)) return at.p[*k];
    return fallback;
  };
  const double a = state_or("alpha", 0.0) * F16Geometry::kBookDegPerRad;
  const double b = state_or("beta", 0.0) * F16Geometry::kBookDegPerRad;
  const double e = (at.p[kElevator] + at.u[1]) * kDegPerRad;
  const double ab[2] = {a, b}, ae[2] = {a, e};
  for (const GriddedTable* t : {&tables_->cx, &tables_->cm}) {
    if (auto why = t->NonSmoothAt(ae, 1e-6)) return why;
  }
  for (const GriddedTable* t : tables_->All()) {
    if (t->rank() == 2 && t->axis(1).name == "beta_deg") {
      if (auto why = t->NonSmoothAt(ab, 1e-6)) return why;
    } else if (t->rank() == 1) {
      if (auto why = t->NonSmoothAt(&a, 1e-6)) return why;
    }
  }
  return std::nullopt;
}

std::vector<std::string> F16ModelNames() {
  return {"f16", "f16_flight", "f16_long", "f16_roll", "f16_roll7"};
}

ModelPtr MakeF16Model(const std::string& name) {
  std::string base = name;
  std::optional<Interpolation> interpolation;
  for (const auto& [suffix, kind] :
       {std::pair{std::string("_linear"), Interpolation::kLinear},
        std::pair{std::string("_cubic"), Interpolation::kCubicSpline}}) {
    if (base.size() > suffix.size() && base.ends_with(suffix)) {
      base = base.substr(0, base.size() - suffix.size());
      interpolation = kind;
    }
  }
  static const std::map<std::string, F16Form> kForms = {
      {"f16", F16Form::kFull},
      {"f16_flight", F16Form::kFlight},
      {"f16_long", F16Form::kLongitudinal},
      {"f16_roll", F16Form::kRollCoupling},
      {"f16_roll7", F16Form::kRollCouplingWithGravity}};
  const auto it = kForms.find(base);
  if (it == kForms.end()) return nullptr;
  const Interpolation chosen = interpolation.value_or(
      it->second == F16Form::kFull ? Interpolation::kLinear : Interpolation::kCubicSpline);
  return std::make_shared<F16Model>(it->second, BuiltinF16Tables(chosen));
}

#define BIFCTL_INSTANTIATE(T)                                                                   \
  template F16Coefficients<T> F16Aerodynamics(const F16Tables&, const T&, const T&, const T&,   \
                                              const T&, const T&, const T&, const T&, const T&, \
                                              const T&, const T&);                              \
  template T F16CommandedPower(const T&);                                                       \
  template T F16Thrust(const F16Tables&, const T&, const T&, const T&);                         \
  template T F16PowerRate(const T&, const T&);
BIFCTL_INSTANTIATE(double)
BIFCTL_INSTANTIATE(Dual)
BIFCTL_INSTANTIATE(Jet2)
BIFCTL_INSTANTIATE(ComplexJet3)
#undef BIFCTL_INSTANTIATE

template class GenericModel<F16Model>;

}  // namespace bifctl
