#include "bifctl/continuation/equilibrium.hpp"

#include <fmt/format.h>

#include <cmath>

namespace bifctl {

bool NewtonOptions::IsValid(std::string* why) const {
  if (!(residual_tolerance > 0)) {
    *why = "the residual tolerance must be positive";
    return false;
  }
  if (!(step_tolerance > 0)) {
    *why = "the step tolerance must be positive";
    return false;
  }
  if (max_iterations < 1) {
    *why = "the maximum number of Newton iterations must be at least 1";
    return false;
  }
  return true;
}

std::string ToString(NewtonTermination t) {
  switch (t) {
    case NewtonTermination::kConverged:
      return "converged";
    case NewtonTermination::kMaxIterations:
      return "max_iterations";
    case NewtonTermination::kSingularJacobian:
      return "singular_jacobian";
    case NewtonTermination::kLineSearchFailed:
      return "line_search_failed";
    case NewtonTermination::kNonFinite:
      return "non_finite";
  }
  return "";
}

EquilibriumResult SolveEquilibrium(const Model& model, const OperatingPoint& start,
                                   const NewtonOptions& options) {
  RequireFinite(model, start, "at the initial guess");
  EquilibriumResult result;
  result.point = start;
  Eigen::VectorXd& x = result.point.x;
  Eigen::VectorXd f = Rhs(model, result.point);
  auto norm = [](const Eigen::VectorXd& v) { return v.lpNorm<Eigen::Infinity>(); };
  for (;;) {
    result.residual = norm(f);
    result.jacobian = StateJacobian(model, result.point);
    if (result.residual <= options.residual_tolerance) break;
    if (result.iterations >= options.max_iterations) {
      result.termination = NewtonTermination::kMaxIterations;
      result.message = fmt::format(
          "Newton did not converge in {} iterations (residual {:.3e}); try "
          "a better initial guess with --x0",
          options.max_iterations, result.residual);
      break;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(result.jacobian);
    if (!lu.isInvertible()) {
      result.termination = NewtonTermination::kSingularJacobian;
      result.message = fmt::format(
          "the Jacobian is singular at iteration {} (residual {:.3e}): the "
          "equilibrium is not isolated here",
          result.iterations, result.residual);
      break;
    }
    const Eigen::VectorXd dx = lu.solve(-f);
    // Backtracking on the residual norm keeps far-away guesses from
    // diverging.
    double lambda = 1.0;
    OperatingPoint trial = result.point;
    Eigen::VectorXd trial_f;
    bool accepted = false;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      trial.x = x + lambda * dx;
      trial_f = Rhs(model, trial);
      if (trial_f.allFinite() && norm(trial_f) < (1.0 - 1e-4 * lambda) * result.residual) {
        accepted = true;
        break;
      }
    }
    ++result.iterations;
    if (!accepted) {
      // A full step that lands within rounding of the root is still fine.
      result.termination = trial_f.allFinite() ? NewtonTermination::kLineSearchFailed
                                               : NewtonTermination::kNonFinite;
      result.message = trial_f.allFinite() ? fmt::format(
                                                 "the damped Newton step cannot reduce the "
                                                 "residual {:.3e} further",
                                                 result.residual)
                                           : "the model is not finite along the Newton direction";
      break;
    }
    x = trial.x;
    f = trial_f;
    const double step =
        (lambda * dx).cwiseQuotient(x.cwiseAbs().cwiseMax(1.0)).lpNorm<Eigen::Infinity>();
    if (step <= options.step_tolerance && norm(f) <= 1e3 * options.residual_tolerance) {
      result.residual = norm(f);
      result.jacobian = StateJacobian(model, result.point);
      break;
    }
  }
  if (result.termination == NewtonTermination::kLineSearchFailed &&
      result.residual <= 1e3 * options.residual_tolerance) {
    result.termination = NewtonTermination::kConverged;  // at rounding level
    result.message.clear();
  }
  result.spectrum = ComputeSpectrum(result.jacobian);
  return result;
}

}  // namespace bifctl
