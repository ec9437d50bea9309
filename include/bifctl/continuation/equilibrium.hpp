// Equilibria x with f(x, p, u) = 0 by damped Newton iteration.
#pragma once

#include <string>

#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct NewtonOptions {
  double residual_tolerance = 1e-10;  // max |f_i|
  double step_tolerance = 1e-12;      // max |dx_i| / max(1, |x_i|)
  int max_iterations = 50;
  bool IsValid(std::string* why) const;
};

enum class NewtonTermination {
  kConverged,
  kMaxIterations,
  kSingularJacobian,
  kLineSearchFailed,
  kNonFinite,
};
std::string ToString(NewtonTermination t);

struct EquilibriumResult {
  OperatingPoint point;  // x is the equilibrium
  double residual = 0.0;
  int iterations = 0;
  NewtonTermination termination = NewtonTermination::kConverged;
  std::string message;  // why it stopped, in words
  Eigen::MatrixXd jacobian;
  Spectrum spectrum;
  bool converged() const { return termination == NewtonTermination::kConverged; }
};

// Damped Newton from the guess in `start.x`. Never throws for numerical
// failure: the result says why it stopped. Throws InputError when f is not
// finite at the guess.
EquilibriumResult SolveEquilibrium(const Model& model, const OperatingPoint& start,
                                   const NewtonOptions& options = {});

}  // namespace bifctl
