// Polynomial state feedback u_j(x) = sum_k K_k m_k(y(x)): monomials of
// measured variables y, each a linear function of the state (a state's
// deviation from the design equilibrium, or a washout filter output).
// Evaluated on every scalar type of jet.hpp, so closed loops keep exact
// derivatives.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "bifctl/model/jet.hpp"

namespace bifctl {

// y = row . (x - reference), over the state vector of the model the law
// acts on.
struct Measurement {
  std::string name;        // "beta", or "y_beta" for a washout output
  std::string expression;  // in the model's symbols, e.g. "beta - 0.1"
  Eigen::VectorXd row;
};

struct Monomial {
  int input = 0;             // index into FeedbackLaw::inputs
  std::vector<int> factors;  // indices into measurements, sorted, 1..3
  int degree() const { return static_cast<int>(factors.size()); }
};

struct FeedbackLaw {
  std::vector<int> inputs;  // model input indices the law drives
  std::vector<std::string> input_names;
  std::vector<Measurement> measurements;
  Eigen::VectorXd reference;  // equilibrium the measurements are taken from
  std::vector<Monomial> monomials;
  Eigen::VectorXd gains;  // one per monomial

  // "beta^2*p", in measurement names.
  std::string MonomialText(int k) const;
  // A gain's parameter name in a closed-loop model file: "K_dCn_beta3".
  std::string GainName(int k) const;
  // u_input = ... in plain text, with numeric gains.
  std::string Formula(int input, int digits = 10) const;
  std::string LatexFormula(int input, int digits = 6) const;

  // u[inputs[j]] += law_j(x) for every input the law drives.
  template <class T>
  void AddTo(const T* x, T* u) const;
};

// Every monomial of the given degrees in the measurements, for each input,
// in a fixed order (input, degree, lexicographic factors).
std::vector<Monomial> AllMonomials(int input_count, int measurement_count,
                                   const std::vector<int>& degrees);

template <class T>
void FeedbackLaw::AddTo(const T* x, T* u) const {
  const int n = static_cast<int>(reference.size());
  std::vector<T> y(measurements.size());
  for (size_t i = 0; i < measurements.size(); ++i) {
    T acc(0.0);
    for (int k = 0; k < n; ++k) {
      const double c = measurements[i].row[k];
      if (c != 0.0) acc += c * (x[k] - T(reference[k]));
    }
    y[i] = acc;
  }
  for (size_t k = 0; k < monomials.size(); ++k) {
    if (gains[k] == 0.0) continue;
    T term(gains[k]);
    for (int f : monomials[k].factors) term = term * y[f];
    u[inputs[monomials[k].input]] += term;
  }
}

}  // namespace bifctl
