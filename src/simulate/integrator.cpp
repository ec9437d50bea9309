#include "bifctl/simulate/integrator.hpp"

#include <fmt/format.h>

#include <cmath>

namespace bifctl {

std::string ToString(IntegrationMethod m) {
  switch (m) {
    case IntegrationMethod::kDormandPrince:
      return "dopri5";
    case IntegrationMethod::kRosenbrock:
      return "rosenbrock4";
    case IntegrationMethod::kRungeKutta4:
      return "rk4";
  }
  return "";
}

std::optional<IntegrationMethod> IntegrationMethodFromString(const std::string& s) {
  for (auto m : {IntegrationMethod::kDormandPrince, IntegrationMethod::kRosenbrock,
                 IntegrationMethod::kRungeKutta4})
    if (ToString(m) == s) return m;
  return std::nullopt;
}

bool IntegratorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  const bool adaptive = method != IntegrationMethod::kRungeKutta4;
  if (adaptive) {
    if (!std::isfinite(relative_tolerance) || relative_tolerance < 0 ||
        !std::isfinite(absolute_tolerance) || absolute_tolerance < 0)
      return fail(
          fmt::format("tolerances must be finite and not negative (relative "
                      "{}, absolute {})",
                      relative_tolerance, absolute_tolerance));
    if (relative_tolerance == 0 && absolute_tolerance == 0)
      return fail("the relative and absolute tolerances cannot both be zero");
    if (relative_tolerance != 0 && relative_tolerance < 1e-14)
      return fail(
          fmt::format("relative tolerance {} is below what double precision "
                      "can deliver (use at least 1e-14)",
                      relative_tolerance));
    if (relative_tolerance >= 1)
      return fail(fmt::format("relative tolerance {} must be below 1", relative_tolerance));
    if (relative_tolerance == 0 && absolute_tolerance < 1e-300)
      return fail("the absolute tolerance is too small to be met");
  } else if (!(fixed_step > 0) || !std::isfinite(fixed_step)) {
    return fail("rk4 needs a positive fixed step (--dt)");
  }
  if (!(initial_step >= 0) || !std::isfinite(initial_step))
    return fail("the initial step must be positive (or 0 for automatic)");
  if (!(max_step >= 0) || !std::isfinite(max_step))
    return fail("the maximum step must be positive (or 0 for no limit)");
  if (max_steps <= 0) return fail("the maximum number of steps must be positive");
  return true;
}

}  // namespace bifctl
