// Exact derivatives of a model by automatic differentiation (jet.hpp): the
// Jacobians in state, parameter and input, and the multilinear Taylor forms
// Q0 = (1/2) D2f and C0 = (1/6) D3f with complex arguments. No finite
// differences anywhere.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "bifctl/model/model.hpp"

namespace bifctl {

// Where f is evaluated: state, parameters, inputs.
struct OperatingPoint {
  Eigen::VectorXd x;
  Eigen::VectorXd p;
  Eigen::VectorXd u;
  // Defaults of the model (states at their initial values).
  static OperatingPoint Defaults(const Model& model);
};

// A direction in (x, p, u) space; empty vectors mean zero.
struct Direction {
  Eigen::VectorXcd x;
  Eigen::VectorXcd p;
  Eigen::VectorXcd u;
  static Direction State(const Eigen::VectorXcd& v) { return {v, {}, {}}; }
  static Direction Parameter(int count, int index);
  static Direction Input(int count, int index);
};

Eigen::VectorXd Rhs(const Model& model, const OperatingPoint& at);
// f_x, n x n.
Eigen::MatrixXd StateJacobian(const Model& model, const OperatingPoint& at);
// [f_x f_p(index)], n x (n + 1): the Jacobian of the continuation problem.
Eigen::MatrixXd ExtendedJacobian(const Model& model, const OperatingPoint& at, int parameter);
// The same for inner loops (collocation): f and [f_x f_p(index)] written
// into the caller's storage, f at `rhs` (n) and the Jacobian column-major
// at `jacobian` (n x (n + 1), or n x n for index < 0), with work space that
// is reused between calls, so nothing is allocated.
class JacobianWorkspace {
 public:
  void Evaluate(const Model& model, const double* x, const double* p, const double* u,
                int parameter, double* rhs, double* jacobian);

 private:
  std::vector<Dual> x_, p_, u_, f_;
};
// df/dp_index.
Eigen::VectorXd ParameterDerivative(const Model& model, const OperatingPoint& at, int parameter);
// f_u, n x m.
Eigen::MatrixXd InputJacobian(const Model& model, const OperatingPoint& at);

// D^K f [d_1, ..., d_K] for K = 1, ..., 5 (complex directions allowed; four
// and five directions take the complex fifth-order jet, about 25 times the
// work of one evaluation of f per operation).
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1);
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2);
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3);
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3, const Direction& d4);
Eigen::VectorXcd Derivative(const Model& model, const OperatingPoint& at, const Direction& d1,
                            const Direction& d2, const Direction& d3, const Direction& d4,
                            const Direction& d5);

// Taylor forms in the state: Q0(a, b) = (1/2) D2f[a, b],
// C0(a, b, c) = (1/6) D3f[a, b, c].
Eigen::VectorXcd Q0(const Model& model, const OperatingPoint& at, const Eigen::VectorXcd& a,
                    const Eigen::VectorXcd& b);
Eigen::VectorXcd C0(const Model& model, const OperatingPoint& at, const Eigen::VectorXcd& a,
                    const Eigen::VectorXcd& b, const Eigen::VectorXcd& c);

// The multilinear forms of f in the state at one point, B = D2f, C = D3f,
// D = D4f, E = D5f, with complex arguments: the notation of the normal-form
// formulas (Kuznetsov, Elements of Applied Bifurcation Theory, ch. 8).
class StateForms {
 public:
  StateForms(const Model& model, const OperatingPoint& at) : model_(model), at_(at) {}
  Eigen::VectorXcd B(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) const;
  Eigen::VectorXcd C(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                     const Eigen::VectorXcd& c) const;
  Eigen::VectorXcd D(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                     const Eigen::VectorXcd& c, const Eigen::VectorXcd& d) const;
  Eigen::VectorXcd E(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b,
                     const Eigen::VectorXcd& c, const Eigen::VectorXcd& d,
                     const Eigen::VectorXcd& e) const;

 private:
  const Model& model_;
  const OperatingPoint& at_;
};

// d/ds f_x(x(s), p(s)) along a real direction t = (t_x, t_p): the rate of
// change of the Jacobian along a branch. Column j is D2f[e_j, t].
Eigen::MatrixXd JacobianDerivative(const Model& model, const OperatingPoint& at,
                                   const Eigen::VectorXd& tx, const Eigen::VectorXd& tp);

// Throws InputError naming the first equation that is NaN or Inf at `at`
// (use `context` to say which point, e.g. "at the starting point").
void RequireFinite(const Model& model, const OperatingPoint& at, const std::string& context);

}  // namespace bifctl
