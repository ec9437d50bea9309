#include "bifctl/aircraft/trim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(TrimCondition condition) {
  switch (condition) {
    case TrimCondition::kLevel:
      return "level";
    case TrimCondition::kTurn:
      return "turn";
    case TrimCondition::kSpin:
      return "spin";
    case TrimCondition::kRoll:
      return "roll";
  }
  return "level";
}

std::optional<TrimCondition> TrimConditionFromString(const std::string& text) {
  for (TrimCondition c :
       {TrimCondition::kLevel, TrimCondition::kTurn, TrimCondition::kSpin, TrimCondition::kRoll}) {
    if (ToString(c) == text) return c;
  }
  return std::nullopt;
}

bool TrimOptions::IsValid(std::string* why) const {
  if (fix.size() != free.size()) {
    *why = fmt::format("trim: {} quantities fixed but {} freed (the counts must match)", fix.size(),
                       free.size());
    return false;
  }
  std::set<std::string> seen;
  for (const auto* list : {&fix, &free}) {
    for (const std::string& name : *list) {
      if (!seen.insert(name).second) {
        *why = fmt::format("trim: '{}' named twice in fix/free", name);
        return false;
      }
    }
  }
  return true;
}

namespace {

enum class Kind { kState, kParameter, kGamma, kTurnRate };

struct Variable {
  std::string name;
  Kind kind = Kind::kState;
  int index = -1;  // aircraft state or parameter index
  Symbol symbol;
  bool unknown = false;
  int slot = -1;  // trim state (unknown) or trim parameter index
};

}  // namespace

struct TrimModel::Impl {
  ModelPtr aircraft;
  TrimOptions options;
  ModelInfo info;
  std::vector<Variable> variables;
  std::vector<int> equations;  // aircraft state equations in the residual
  bool flight_path_equation = false;
  bool derived_rates = false;  // p, q, r from the turn rate
  int state_v = -1, state_alpha = -1, state_beta = -1, state_phi = -1, state_theta = -1;
  int state_p = -1, state_q = -1, state_r = -1;

  template <class T>
  void Residual(const T* x, const T* p, const T* u, T* f) const {
    const ModelInfo& a = aircraft->info();
    std::vector<T> xa(a.state_count(), T(0.0)), pa(a.parameter_count(), T(0.0)),
        fa(a.state_count(), T(0.0));
    T gamma(0.0), turn_rate(0.0);
    for (const Variable& v : variables) {
      const T value = v.unknown ? x[v.slot] : p[v.slot];
      switch (v.kind) {
        case Kind::kState:
          xa[v.index] = value;
          break;
        case Kind::kParameter:
          pa[v.index] = value;
          break;
        case Kind::kGamma:
          gamma = value;
          break;
        case Kind::kTurnRate:
          turn_rate = value;
          break;
      }
    }
    using std::cos, std::sin;
    const T zero(0.0);
    const T phi = state_phi >= 0 ? xa[state_phi] : zero;
    const T theta = state_theta >= 0 ? xa[state_theta] : zero;
    if (derived_rates) {
      const T ct = cos(theta);
      if (state_p >= 0) xa[state_p] = -turn_rate * sin(theta);
      if (state_q >= 0) xa[state_q] = turn_rate * sin(phi) * ct;
      if (state_r >= 0) xa[state_r] = turn_rate * cos(phi) * ct;
    }
    aircraft->Evaluate(xa.data(), pa.data(), u, fa.data());
    int k = 0;
    for (int e : equations) f[k++] = fa[e];
    if (flight_path_equation) {
      const T alpha = xa[state_alpha];
      const T beta = state_beta >= 0 ? xa[state_beta] : zero;
      const T ca = cos(alpha), sa = sin(alpha), cb = cos(beta), sb = sin(beta);
      f[k++] =
          sin(gamma) - (ca * cb * sin(theta) - (sb * sin(phi) + sa * cb * cos(phi)) * cos(theta));
    }
  }
};

TrimModel::TrimModel(ModelPtr aircraft, const TrimOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.aircraft = std::move(aircraft);
  m.options = options;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const ModelInfo& a = m.aircraft->info();
  const TrimCondition c = options.condition;
  auto state = [&](const char* name) { return a.FindState(name).value_or(-1); };
  m.state_v = state("V"), m.state_alpha = state("alpha"), m.state_beta = state("beta");
  m.state_phi = state("phi"), m.state_theta = state("theta");
  m.state_p = state("p"), m.state_q = state("q"), m.state_r = state("r");

  std::set<std::string> unknown;
  if (c == TrimCondition::kRoll) {
    for (const Symbol& s : a.states) unknown.insert(s.name);
  } else {
    const std::set<std::string> allowed = {"V", "alpha", "beta", "phi", "theta", "p", "q", "r"};
    for (const Symbol& s : a.states) {
      if (!allowed.count(s.name)) {
        throw InputError(fmt::format(
            "trim --condition {}: model {} has the state '{}'; use a flight form whose states "
            "are among V, alpha, beta, phi, theta, p, q, r (e.g. f16_flight, f16_long)",
            ToString(c), a.name, s.name));
      }
    }
    if (m.state_alpha < 0) {
      throw InputError(fmt::format("trim: model {} has no state 'alpha'", a.name));
    }
    m.derived_rates = true;
    const bool lateral = m.state_beta >= 0;
    if (c == TrimCondition::kSpin) {
      unknown = {"V", "alpha", "beta", "phi", "theta", "turn_rate"};
    } else {
      m.flight_path_equation = true;
      unknown = {"alpha", "theta", "throttle", "elevator"};
      if (lateral) {
        unknown.insert({"aileron", "rudder"});
        unknown.insert(c == TrimCondition::kLevel ? "beta" : "phi");
      }
    }
  }
  for (const std::string& name : options.fix) {
    if (!unknown.erase(name)) {
      throw InputError(
          fmt::format("trim --fix {}: not an unknown of the {} trim", name, ToString(c)));
    }
  }
  for (const std::string& name : options.free) unknown.insert(name);

  // The variables: aircraft states (except derived rates), parameters,
  // and the condition quantities.
  auto add = [&](const std::string& name, Kind kind, int index, const Symbol& symbol) {
    Variable v{name, kind, index, symbol, unknown.erase(name) > 0, -1};
    m.variables.push_back(v);
  };
  for (int i = 0; i < a.state_count(); ++i) {
    const bool derived = m.derived_rates && (i == m.state_p || i == m.state_q || i == m.state_r);
    if (!derived) add(a.states[i].name, Kind::kState, i, a.states[i]);
  }
  for (int i = 0; i < a.parameter_count(); ++i) {
    add(a.parameters[i].name, Kind::kParameter, i, a.parameters[i]);
  }
  if (m.flight_path_equation) {
    add("gamma", Kind::kGamma, -1, {"gamma", "rad", "flight-path angle (climb positive)", 0.0});
  }
  if (m.derived_rates) {
    add("turn_rate", Kind::kTurnRate, -1,
        {"turn_rate", "rad/s", "turn rate psi' about the vertical (right turn positive)",
         c == TrimCondition::kTurn ? 0.1 : (c == TrimCondition::kSpin ? 1.0 : 0.0)});
  }
  if (!unknown.empty()) {
    throw InputError(
        fmt::format("trim: '{}' is not a state, parameter or condition quantity of "
                    "the {} trim of {}",
                    *unknown.begin(), ToString(c), a.name));
  }
  // Equations.
  if (c == TrimCondition::kRoll) {
    for (int i = 0; i < a.state_count(); ++i) m.equations.push_back(i);
  } else {
    for (int i : {m.state_v, m.state_alpha, m.state_beta, m.state_p, m.state_q, m.state_r}) {
      if (i >= 0) m.equations.push_back(i);
    }
  }
  m.info.name = a.name + "_trim_" + ToString(c);
  m.info.description = fmt::format(
      "{} trim of {}: unknowns as states, trim conditions as the "
      "right-hand side",
      ToString(c), a.name);
  m.info.source = a.source;
  m.info.inputs = a.inputs;
  for (Variable& v : m.variables) {
    if (v.unknown) {
      v.slot = m.info.state_count();
      m.info.states.push_back(v.symbol);
    } else {
      v.slot = m.info.parameter_count();
      m.info.parameters.push_back(v.symbol);
    }
  }
  const int conditions = static_cast<int>(m.equations.size()) + (m.flight_path_equation ? 1 : 0);
  if (conditions != m.info.state_count()) {
    std::string names;
    for (const Symbol& s : m.info.states) names += (names.empty() ? "" : ", ") + s.name;
    throw InputError(
        fmt::format("trim --condition {} of {}: {} unknowns ({}) for {} conditions; "
                    "use --fix/--free so that they match",
                    ToString(c), a.name, m.info.state_count(), names, conditions));
  }
}

TrimModel::~TrimModel() = default;
const ModelInfo& TrimModel::info() const { return impl_->info; }
const ModelPtr& TrimModel::aircraft() const { return impl_->aircraft; }
TrimCondition TrimModel::condition() const { return impl_->options.condition; }

void TrimModel::Evaluate(const double* x, const double* p, const double* u, double* f) const {
  impl_->Residual(x, p, u, f);
}
void TrimModel::Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const {
  impl_->Residual(x, p, u, f);
}
void TrimModel::Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const {
  impl_->Residual(x, p, u, f);
}
void TrimModel::Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                         ComplexJet3* f) const {
  impl_->Residual(x, p, u, f);
}
void TrimModel::Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                         ComplexJet5* f) const {
  impl_->Residual(x, p, u, f);
}

std::vector<std::string> TrimModel::EquationText() const {
  const Impl& m = *impl_;
  const ModelInfo& a = m.aircraft->info();
  std::vector<std::string> text;
  for (int e : m.equations) text.push_back(a.states[e].name + "' = 0");
  if (m.flight_path_equation) {
    text.push_back(
        "sin(gamma) = cos(alpha) cos(beta) sin(theta) - (sin(beta) sin(phi) + sin(alpha) "
        "cos(beta) cos(phi)) cos(theta)");
  }
  if (m.derived_rates) {
    text.push_back(
        "with (p, q, r) = turn_rate (-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta))");
  }
  return text;
}

OperatingPoint TrimModel::AircraftPoint(const OperatingPoint& trim) const {
  const Impl& m = *impl_;
  const ModelInfo& a = m.aircraft->info();
  OperatingPoint out;
  out.x = Eigen::VectorXd::Zero(a.state_count());
  out.p = Eigen::VectorXd::Zero(a.parameter_count());
  out.u = trim.u;
  double turn_rate = 0.0;
  for (const Variable& v : m.variables) {
    const double value = v.unknown ? trim.x[v.slot] : trim.p[v.slot];
    if (v.kind == Kind::kState) out.x[v.index] = value;
    if (v.kind == Kind::kParameter) out.p[v.index] = value;
    if (v.kind == Kind::kTurnRate) turn_rate = value;
  }
  if (m.derived_rates) {
    const double phi = m.state_phi >= 0 ? out.x[m.state_phi] : 0.0;
    const double theta = m.state_theta >= 0 ? out.x[m.state_theta] : 0.0;
    if (m.state_p >= 0) out.x[m.state_p] = -turn_rate * std::sin(theta);
    if (m.state_q >= 0) out.x[m.state_q] = turn_rate * std::sin(phi) * std::cos(theta);
    if (m.state_r >= 0) out.x[m.state_r] = turn_rate * std::cos(phi) * std::cos(theta);
  }
  return out;
}

OperatingPoint TrimModel::TrimPoint(const OperatingPoint& aircraft, double gamma,
                                    double turn_rate) const {
  const Impl& m = *impl_;
  OperatingPoint out;
  out.x = Eigen::VectorXd::Zero(m.info.state_count());
  out.p = Eigen::VectorXd::Zero(m.info.parameter_count());
  out.u = aircraft.u;
  for (const Variable& v : m.variables) {
    double value = 0.0;
    switch (v.kind) {
      case Kind::kState:
        value = aircraft.x[v.index];
        break;
      case Kind::kParameter:
        value = aircraft.p[v.index];
        break;
      case Kind::kGamma:
        value = gamma;
        break;
      case Kind::kTurnRate:
        value = turn_rate;
        break;
    }
    (v.unknown ? out.x[v.slot] : out.p[v.slot]) = value;
  }
  return out;
}

}  // namespace bifctl
