#include "bifctl/model/builtin.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "bifctl/aircraft/aircraft_file.hpp"
#include "bifctl/aircraft/f16.hpp"
#include "bifctl/limits/paths.hpp"
#include "bifctl/model/cpp_model.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl {

namespace {
using std::cos, std::sin, std::tan;
}

ModelInfo Hp115Model::Info() {
  ModelInfo info;
  info.name = "hp115";
  info.description =
      "HP115 lateral wing-rock model (built-in C++; same equations as "
      "models/hp115.toml)";
  info.states = {{"beta", "rad", "sideslip angle", 0.0},
                 {"p", "rad/s", "roll rate", 0.0},
                 {"r", "rad/s", "yaw rate", 0.0},
                 {"phi", "rad", "roll angle", 0.0}};
  info.parameters = {{"alpha", "rad", "angle of attack (held constant)", 0.25},
                     {"rho", "kg/m^3", "air density", 0.906},
                     {"V", "m/s", "airspeed", 71.25},
                     {"m", "kg", "mass", 2154},
                     {"s", "m", "reference length in the rate terms (semi-span)", 3.05},
                     {"S", "m^2", "wing area", 40.18},
                     {"Ix", "kg m^2", "roll moment of inertia", 2182},
                     {"Iz", "kg m^2", "yaw moment of inertia", 25430},
                     {"Ixz", "kg m^2", "product of inertia", 1615},
                     {"g", "m/s^2", "gravitational acceleration", 9.81},
                     {"y1", "1/rad", "side force, linear in beta", -0.191},
                     {"y3", "1/rad^3", "side force, cubic in beta", -1.958},
                     {"l1", "1/rad", "rolling moment, linear in beta", -0.184},
                     {"l3", "1/rad^3", "rolling moment, cubic in beta", 0.0},
                     {"n1", "1/rad", "yawing moment, linear in beta", 0.07},
                     {"n3", "1/rad^3", "yawing moment, cubic in beta", 2.65},
                     {"qbar_factor", "1",
                      "dynamic pressure q = qbar_factor*rho*V^2: 0.5 as defined in (2.7), 1 "
                      "as printed in (4.1)",
                      0.5}};
  info.inputs = {{"dCl", "1", "rolling-moment coefficient increment", 0.0},
                 {"dCn", "1", "yawing-moment coefficient increment", 0.0}};
  return info;
}

std::vector<std::string> Hp115Model::EquationText() {
  return {
      "beta' = sin(alpha)*p - cos(alpha)*r + g*cos(alpha)/V*phi + "
      "qbar_factor*rho*S*V/m*Cy",
      "p' = (Iz*L + Ixz*N)/(Ix*Iz - Ixz^2)",
      "r' = (Ix*N + Ixz*L)/(Ix*Iz - Ixz^2)",
      "phi' = p + tan(alpha)*r",
  };
}

template <class T>
void Hp115Model::Rhs(const T* x, const T* p, const T* u, T* f) const {
  const T &beta = x[0], &roll = x[1], &yaw = x[2], &phi = x[3];
  const T &alpha = p[0], &rho = p[1], &V = p[2], &m = p[3], &s = p[4], &S = p[5], &Ix = p[6],
          &Iz = p[7], &Ixz = p[8], &g = p[9], &y1 = p[10], &y3 = p[11], &l1 = p[12], &l3 = p[13],
          &n1 = p[14], &n3 = p[15], &qbar_factor = p[16];
  const T yp = 0.014 + 0.505 * alpha - 0.47 * alpha * alpha;
  const T lp = -0.132 + 0.08 * alpha;
  const T np = 0.0125 * alpha - 0.938 * alpha * alpha;
  const T lr = 0.006 + 0.54 * alpha;
  const T nr = -0.351 - 0.089 * alpha;
  const T beta3 = beta * beta * beta;
  // Divisions are the slow operations here: one per quotient that does not
  // depend on the state.
  const T s_over_V = s / V;
  const T ps = roll * s_over_V, rs = yaw * s_over_V;
  const T Cy = y1 * beta + y3 * beta3 + yp * ps;  // yr = 0
  const T Cl = l1 * beta + l3 * beta3 + lp * ps + lr * rs + u[0];
  const T Cn = n1 * beta + n3 * beta3 + np * ps + nr * rs + u[1];
  const T qSs = qbar_factor * rho * V * V * S * s;
  const T moment_scale = qSs / (Ix * Iz - Ixz * Ixz);
  const T ca = cos(alpha), sa = sin(alpha);
  f[0] = sa * roll - ca * yaw + g * ca / V * phi + qbar_factor * rho * S * V / m * Cy;
  f[1] = (Iz * Cl + Ixz * Cn) * moment_scale;
  f[2] = (Ix * Cn + Ixz * Cl) * moment_scale;
  f[3] = roll + sa / ca * yaw;  // tan(alpha) without a third trigonometric call
}

ModelInfo LorenzModel::Info() {
  ModelInfo info;
  info.name = "lorenz";
  info.description =
      "Lorenz system x' = sigma (y - x), y' = x (rho - z) - y, "
      "z' = x y - beta z";
  info.states = {{"x", "1", "", 1.0}, {"y", "1", "", 1.0}, {"z", "1", "", 1.0}};
  info.parameters = {{"sigma", "1", "Prandtl number", 10.0},
                     {"rho", "1", "Rayleigh number", 28.0},
                     {"beta", "1", "geometric factor", 8.0 / 3.0}};
  return info;
}

template <class T>
void LorenzModel::Rhs(const T* x, const T* p, const T*, T* f) const {
  f[0] = p[0] * (x[1] - x[0]);
  f[1] = x[0] * (p[1] - x[2]) - x[1];
  f[2] = x[0] * x[1] - p[2] * x[2];
}

ModelInfo BrusselatorModel::Info() {
  ModelInfo info;
  info.name = "brusselator";
  info.description = "Brusselator x' = a - (b + 1) x + x^2 y, y' = b x - x^2 y";
  info.states = {{"x", "1", "", 1.0}, {"y", "1", "", 1.0}};
  info.parameters = {{"a", "1", "", 1.0}, {"b", "1", "", 1.5}};
  return info;
}

template <class T>
void BrusselatorModel::Rhs(const T* x, const T* p, const T*, T* f) const {
  const T x2y = x[0] * x[0] * x[1];
  f[0] = p[0] - (p[1] + 1.0) * x[0] + x2y;
  f[1] = p[1] * x[0] - x2y;
}

std::optional<std::string> BuiltinModelText(const std::string& name) {
  static const std::pair<const char*, const char*> kText[] = {
#include "builtin_model_text.inc"
  };
  for (const auto& [builtin, text] : kText)
    if (name == builtin) return std::string(text);
  return std::nullopt;
}

std::vector<std::string> BuiltinModelNames() {
  std::vector<std::string> names = {"hp115", "lorenz", "brusselator"};
  for (const auto& name : F16ModelNames()) names.push_back(name);
  return names;
}

ModelPtr LoadModel(const std::string& name_or_path) {
  if (name_or_path == "hp115") return std::make_shared<CppModel<Hp115Model>>();
  if (name_or_path == "lorenz") return std::make_shared<CppModel<LorenzModel>>();
  if (name_or_path == "brusselator") return std::make_shared<CppModel<BrusselatorModel>>();
  if (ModelPtr f16 = MakeF16Model(name_or_path)) return f16;
  std::error_code error;
  const bool exists = std::filesystem::exists(name_or_path, error);
  if (error && error != std::errc::no_such_file_or_directory)
    throw InputError({name_or_path, 0, 0}, "cannot open the model file: " +
                                               DescribeOpenFailure(name_or_path, error.value()));
  if (!exists) {
    std::string names;
    for (const auto& n : BuiltinModelNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError({name_or_path, 0, 0}, fmt::format("no such model file, and not a built-in "
                                                       "model (built-in: {})",
                                                       names));
  }
  // Aircraft files (docs/aircraft-files.md) are TOML too, with an [aircraft]
  // table. The file is read once (it may be a pipe).
  const std::string text = ReadInputFile(name_or_path, "model file");
  if (IsAircraftText(name_or_path, text)) {
    const std::string directory = std::filesystem::path(name_or_path).parent_path().string();
    return AircraftModel::LoadString(text, name_or_path, directory.empty() ? "." : directory);
  }
  return TextModel::LoadString(text, name_or_path);
}

}  // namespace bifctl

namespace bifctl {
#define BIFCTL_INSTANTIATE(MODEL)                                                       \
  template void MODEL::Rhs(const double*, const double*, const double*, double*) const; \
  template void MODEL::Rhs(const Dual*, const Dual*, const Dual*, Dual*) const;         \
  template void MODEL::Rhs(const Jet2*, const Jet2*, const Jet2*, Jet2*) const;         \
  template void MODEL::Rhs(const ComplexJet3*, const ComplexJet3*, const ComplexJet3*,  \
                           ComplexJet3*) const;
BIFCTL_INSTANTIATE(Hp115Model)
BIFCTL_INSTANTIATE(LorenzModel)
BIFCTL_INSTANTIATE(BrusselatorModel)
#undef BIFCTL_INSTANTIATE
}  // namespace bifctl
