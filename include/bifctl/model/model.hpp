// The model interface every analysis works on: x' = f(x, p, u) with states x,
// parameters p and control inputs u. A model evaluates f on each of the scalar
// types in jet.hpp, so derivatives are exact (automatic differentiation).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/model/jet.hpp"

namespace bifctl {

// A named quantity of a model: a state (value = default initial value), a
// parameter (value = default) or an input (value = nominal, usually 0).
struct Symbol {
  std::string name;
  std::string unit;
  std::string description;
  double value = 0.0;
};

struct ModelInfo {
  std::string name;
  std::string description;
  std::string source;  // file path, or "built-in"
  std::vector<Symbol> states;
  std::vector<Symbol> parameters;
  std::vector<Symbol> inputs;
  std::vector<Symbol> outputs;  // value unused

  int state_count() const { return static_cast<int>(states.size()); }
  int parameter_count() const { return static_cast<int>(parameters.size()); }
  int input_count() const { return static_cast<int>(inputs.size()); }
  // Index of a name, or nullopt.
  std::optional<int> FindState(const std::string& name) const;
  std::optional<int> FindParameter(const std::string& name) const;
  std::optional<int> FindInput(const std::string& name) const;
  // As above, but an InputError naming the alternatives when absent.
  int StateIndex(const std::string& name) const;
  int ParameterIndex(const std::string& name) const;
  int InputIndex(const std::string& name) const;
  std::vector<double> DefaultParameters() const;
  std::vector<double> DefaultStates() const;
  std::vector<double> DefaultInputs() const;
};

// x' = f(x, p, u). Arrays have the sizes given by info(). Implementations are
// immutable after construction and safe to evaluate from several threads.
class Model {
 public:
  virtual ~Model() = default;
  virtual const ModelInfo& info() const = 0;

  virtual void Evaluate(const double* x, const double* p, const double* u, double* f) const = 0;
  virtual void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const = 0;
  virtual void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const = 0;
  virtual void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                        ComplexJet3* f) const = 0;
  virtual void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                        ComplexJet5* f) const = 0;

  // Optional capability: f and its Jacobian d f / d x (n x n) and, when
  // parameter >= 0, d f / d p_parameter as column n (column-major) in one
  // vector-mode pass (gradient.hpp). Models without it return false and
  // JacobianWorkspace seeds one direction at a time.
  virtual bool EvaluateJacobian(const double* /*x*/, const double* /*p*/, const double* /*u*/,
                                int /*parameter*/, double* /*f*/, double* /*jacobian*/) const {
    return false;
  }

  // Optional outputs y = h(x, p, u); models without outputs return false.
  virtual bool has_outputs() const { return false; }
  virtual void EvaluateOutputs(const double* x, const double* p, const double* u, double* y) const;

  // Human-readable equations, one line per state (for `bifctl info`).
  virtual std::vector<std::string> EquationText() const { return {}; }
};

using ModelPtr = std::shared_ptr<const Model>;

}  // namespace bifctl
