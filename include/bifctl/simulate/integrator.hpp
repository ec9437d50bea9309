// Time integration methods and their controls.
//
// The steppers are Boost.Odeint's (libboost-dev, header-only): it is a
// well-kept library whose steppers are templates over the state and the
// system, so the right-hand side is called directly with no adapter layer,
// and its Rosenbrock method takes a user Jacobian, for which we pass the
// exact one (automatic differentiation through the model and the feedback
// laws; derivatives.hpp), never finite differences. SUNDIALS would bring a
// C interface with its own vector types and callbacks for the same methods.
//
//   dopri5   Dormand-Prince 5(4), adaptive, FSAL, with its 4th-order dense
//            output: the default, for non-stiff models.
//   rosenbrock4  Rosenbrock 4(3) (Shampine's L-stable coefficients),
//            adaptive, with the exact Jacobian and df/dt: stiff models.
//   rk4      classical Runge-Kutta, fixed step `fixed_step`, cubic Hermite
//            dense output: cheapest per step, no error control.
//
// Error control is odeint's: a step is accepted when, for every state i,
// |err_i| <= absolute_tolerance + relative_tolerance (|x_i| + dt |x_i'|).
#pragma once

#include <optional>
#include <string>

namespace bifctl {

enum class IntegrationMethod { kDormandPrince, kRosenbrock, kRungeKutta4 };
std::string ToString(IntegrationMethod m);
// "dopri5", "rosenbrock4", "rk4"; nullopt otherwise.
std::optional<IntegrationMethod> IntegrationMethodFromString(const std::string& s);

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::kDormandPrince;
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  // 0: chosen from the tolerances and |f| at the start (adaptive methods).
  double initial_step = 0.0;
  // 0: no limit (adaptive methods).
  double max_step = 0.0;
  // Step of rk4 (required there, ignored otherwise).
  double fixed_step = 0.0;
  // A run stops with an error after this many steps.
  long long max_steps = 100000000;
  bool IsValid(std::string* why) const;
};

}  // namespace bifctl
