#include "bifctl/model/derivatives.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

const ModelInfo& Info(const Model& m) { return m.info(); }

// Seeds jets at `at` with directions d[0..K) and evaluates f.
template <class J, int K>
std::vector<J> EvaluateJets(const Model& model, const OperatingPoint& at,
                            const std::array<const Direction*, K>& d) {
  using T = typename J::Scalar;
  auto seed = [&](const Eigen::VectorXd& base, auto member) {
    std::vector<J> v(base.size());
    for (int i = 0; i < base.size(); ++i) {
      v[i] = J(base[i]);
      for (int k = 0; k < K; ++k) {
        const Eigen::VectorXcd& dir = d[k]->*member;
        if (dir.size() == 0) continue;
        if constexpr (std::is_same_v<T, double>) {
          v[i][1 << k] = dir[i].real();
        } else {
          v[i][1 << k] = dir[i];
        }
      }
    }
    return v;
  };
  const auto x = seed(at.x, &Direction::x);
  const auto p = seed(at.p, &Direction::p);
  const auto u = seed(at.u, &Direction::u);
  std::vector<J> f(at.x.size());
  model.Evaluate(x.data(), p.data(), u.data(), f.data());
  return f;
}

template <int K>
Eigen::VectorXcd TopCoefficient(const Model& model, const OperatingPoint& at,
                                const std::array<const Direction*, K>& d) {
  // Fewer than three directions still use the complex third-order jet,
  // reading the coefficient of the directions that were seeded.
  std::array<const Direction*, 3> all{};
  static const Direction kZero;
  for (int k = 0; k < 3; ++k) all[k] = k < K ? d[k] : &kZero;
  const auto f = EvaluateJets<ComplexJet3, 3>(model, at, all);
  Eigen::VectorXcd out(f.size());
  const int mask = (1 << K) - 1;
  for (size_t i = 0; i < f.size(); ++i) out[i] = f[i][mask];
  return out;
}

// Four and five directions: the complex fifth-order jet.
template <int K>
Eigen::VectorXcd HighCoefficient(const Model& model, const OperatingPoint& at,
                                 const std::array<const Direction*, K>& d) {
  std::array<const Direction*, 5> all{};
  static const Direction kZero;
  for (int k = 0; k < 5; ++k) all[k] = k < K ? d[k] : &kZero;
  const auto f = EvaluateJets<ComplexJet5, 5>(model, at, all);
  Eigen::VectorXcd out(f.size());
  const int mask = (1 << K) - 1;
  for (size_t i = 0; i < f.size(); ++i) out[i] = f[i][mask];
  return out;
}

}  // namespace

OperatingPoint OperatingPoint::Defaults(const Model& model) {
  const ModelInfo& info = model.info();
  OperatingPoint at;
  const auto x = info.DefaultStates(), p = info.DefaultParameters(), u = info.DefaultInputs();
  at.x = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  at.p = Eigen::Map<const Eigen::VectorXd>(p.data(), p.size());
  at.u = Eigen::Map<const Eigen::VectorXd>(u.data(), u.size());
  return at;
}

Direction Direction::Parameter(int count, int index) {
  Direction d;
  d.p = Eigen::VectorXcd::Zero(count);
  d.p[index] = 1.0;
  return d;
}

Direction Direction::Input(int count, int index) {
  Direction d;
  d.u = Eigen::VectorXcd::Zero(count);
  d.u[index] = 1.0;
  return d;
}

Eigen::VectorXd Rhs(const Model& model, const OperatingPoint& at) {
  Eigen::VectorXd f(at.x.size());
  model.Evaluate(at.x.data(), at.p.data(), at.u.data(), f.data());
  return f;
}

Eigen::MatrixXd ExtendedJacobian(const Model& model, const OperatingPoint& at, int parameter) {
  const int n = static_cast<int>(at.x.size());
  Eigen::MatrixXd J(n, parameter >= 0 ? n + 1 : n);
  Eigen::VectorXd f(n);
  JacobianWorkspace workspace;
  workspace.Evaluate(model, at.x.data(), at.p.data(), at.u.data(), parameter, f.data(), J.data());
  return J;
}

void JacobianWorkspace::Evaluate(const Model& model, const double* x, const double* p,
                                 const double* u, int parameter, double* rhs, double* jacobian) {
  if (model.EvaluateJacobian(x, p, u, parameter, rhs, jacobian)) return;
  const ModelInfo& info = model.info();
  const int n = info.state_count(), np = info.parameter_count(), nu = info.input_count();
  x_.resize(n), p_.resize(np), u_.resize(nu), f_.resize(n);
  for (int i = 0; i < n; ++i) x_[i] = Dual(x[i]);
  for (int i = 0; i < np; ++i) p_[i] = Dual(p[i]);
  for (int i = 0; i < nu; ++i) u_[i] = Dual(u[i]);
  const int columns = parameter >= 0 ? n + 1 : n;
  for (int j = 0; j < columns; ++j) {
    Dual& seeded = j < n ? x_[j] : p_[parameter];
    seeded[1] = 1.0;
    model.Evaluate(x_.data(), p_.data(), u_.data(), f_.data());
    seeded[1] = 0.0;
    for (int i = 0; i < n; ++i) jacobian[static_cast<size_t>(j) * n + i] = f_[i][1];
  }
  for (int i = 0; i < n; ++i) rhs[i] = f_[i][0];
}

Eigen::MatrixXd StateJacobian(const Model& model, const OperatingPoint& at) {
  return ExtendedJacobian(model, at, -1);
}

Eigen::VectorXd ParameterDerivative(const Model& model, const OperatingPoint& at, int parameter) {
  const Direction d = Direction::Parameter(static_cast<int>(at.p.size()), parameter);
  const auto f = EvaluateJets<Dual, 1>(model, at, {&d});
  Eigen::VectorXd out(f.size());
  for (size_t i = 0; i < f.size(); ++i) out[i] = f[i][1];
  return out;
}

Eigen::MatrixXd InputJacobian(const Model& model, const OperatingPoint& at) {
  const int n = static_cast<int>(at.x.size()), m = static_cast<int>(at.u.size());
  Eigen::MatrixXd G(n, m);
  for (int j = 0; j < m; ++j) {
    const Direction d = Direction::Input(m, j);
    const auto f = EvaluateJets<Dual, 1>(model, at, {&d});
    for (int i = 0; i < n; ++i) G(i, j) = f[i][1];
  }
  return G;
}

Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1) {
  return TopCoefficient<1>(model, at, {&d1});
}
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2) {
  return TopCoefficient<2>(model, at, {&d1, &d2});
}
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3) {
  return TopCoefficient<3>(model, at, {&d1, &d2, &d3});
}

Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3, const Direction& d4) {
  return HighCoefficient<4>(model, at, {&d1, &d2, &d3, &d4});
}
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3, const Direction& d4,
                            const Direction& d5) {
  return HighCoefficient<5>(model, at, {&d1, &d2, &d3, &d4, &d5});
}

Eigen::VectorXcd Q0(const Model& model, const OperatingPoint& at, const Eigen::VectorXcd& a,
                    const Eigen::VectorXcd& b) {
  return 0.5 * Derivative(model, at, Direction::State(a), Direction::State(b));
}

Eigen::VectorXcd C0(const Model& model, const OperatingPoint& at, const Eigen::VectorXcd& a,
                    const Eigen::VectorXcd& b, const Eigen::VectorXcd& c) {
  return Derivative(model, at, Direction::State(a), Direction::State(b), Direction::State(c)) / 6.0;
}

Eigen::VectorXcd StateForms::B(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) const {
  return Derivative(model_, at_, Direction::State(a), Direction::State(b));
}

Eigen::VectorXcd StateForms::C(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                               const Eigen::VectorXcd& c) const {
  return Derivative(model_, at_, Direction::State(a), Direction::State(b), Direction::State(c));
}

Eigen::VectorXcd StateForms::D(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                               const Eigen::VectorXcd& c, const Eigen::VectorXcd& d) const {
  return Derivative(model_, at_, Direction::State(a), Direction::State(b), Direction::State(c),
                    Direction::State(d));
}

Eigen::VectorXcd StateForms::E(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                               const Eigen::VectorXcd& c, const Eigen::VectorXcd& d,
                               const Eigen::VectorXcd& e) const {
  return Derivative(model_, at_, Direction::State(a), Direction::State(b), Direction::State(c),
                    Direction::State(d), Direction::State(e));
}

Eigen::MatrixXd JacobianDerivative(const Model& model, const OperatingPoint& at,
                                   const Eigen::VectorXd& tx, const Eigen::VectorXd& tp) {
  const int n = static_cast<int>(at.x.size());
  const int np = static_cast<int>(at.p.size()), nu = static_cast<int>(at.u.size());
  std::vector<Jet2> x(n), p(np), u(nu), f(n);
  for (int i = 0; i < n; ++i) {
    x[i] = Jet2(at.x[i]);
    x[i][2] = tx[i];
  }
  for (int i = 0; i < np; ++i) {
    p[i] = Jet2(at.p[i]);
    if (tp.size()) p[i][2] = tp[i];
  }
  for (int i = 0; i < nu; ++i) u[i] = Jet2(at.u[i]);
  Eigen::MatrixXd D(n, n);
  for (int j = 0; j < n; ++j) {
    x[j][1] = 1.0;
    model.Evaluate(x.data(), p.data(), u.data(), f.data());
    x[j][1] = 0.0;
    for (int i = 0; i < n; ++i) D(i, j) = f[i][3];
  }
  return D;
}

void RequireFinite(const Model& model, const OperatingPoint& at, const std::string& context) {
  const Eigen::VectorXd f = Rhs(model, at);
  const ModelInfo& info = Info(model);
  for (int i = 0; i < f.size(); ++i) {
    if (std::isfinite(f[i])) continue;
    std::string point;
    for (int k = 0; k < at.x.size(); ++k)
      point += fmt::format("{}{}={}", k ? ", " : "", info.states[k].name, at.x[k]);
    throw InputError(
        fmt::format("the equation for '{}' evaluates to {} {} ({}); check the parameter "
                    "values and the starting point",
                    info.states[i].name, std::isnan(f[i]) ? "NaN" : (f[i] > 0 ? "+Inf" : "-Inf"),
                    context, point));
  }
}

}  // namespace bifctl
