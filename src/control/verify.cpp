#include "bifctl/control/verify.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl {

DesignVerification VerifyDesign(const HopfDesign& d, const std::string& closed_loop_toml,
                                double from, double to) {
  const auto model = TextModel::LoadString(closed_loop_toml, "closed_loop.toml");
  const int parameter = model->info().ParameterIndex(d.open_loop.parameter_name);
  OperatingPoint start = OperatingPoint::Defaults(*model);
  start.p[parameter] = from;
  ContinuationOptions options;
  options.parameter_min = std::min(from, to);
  options.parameter_max = std::max(from, to);
  options.direction = to > from ? 1 : -1;
  options.max_step = std::min(options.max_step, 0.1 * std::abs(to - from));
  options.initial_step = std::min(options.initial_step, options.max_step);
  const Branch branch = Continue(model, start, parameter, options);
  int best = -1;
  for (int i : branch.special) {
    if (branch.points[i].type != PointType::kHopf) continue;
    if (best < 0 || std::abs(branch.points[i].parameter - d.open_loop.mu_c) <
                        std::abs(branch.points[best].parameter - d.open_loop.mu_c))
      best = i;
  }
  if (best < 0) {
    throw NumericalError(
        fmt::format("verification: the closed loop has no Hopf point for {} in [{}, {}] "
                    "({})",
                    d.open_loop.parameter_name, from, to, branch.message));
  }
  HopfOptions options_hopf;
  options_hopf.normalise_component = d.open_loop.normalise_component;
  DesignVerification v;
  v.closed_loop = ComputeHopfNormalForm(*model, branch.At(best), parameter, options_hopf);
  v.mu_c_shift = v.closed_loop.mu_c - d.open_loop.mu_c;
  v.beta2_error = v.closed_loop.beta2 - d.target_beta2;
  v.mu_c_unchanged = std::abs(v.mu_c_shift) <= 1e-8 * std::max(1.0, std::abs(d.open_loop.mu_c));
  v.beta2_on_target = std::abs(v.beta2_error) <= 1e-6 * std::max(1.0, std::abs(d.target_beta2));
  return v;
}

}  // namespace bifctl
