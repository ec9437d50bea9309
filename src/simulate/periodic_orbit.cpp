#include "bifctl/simulate/periodic_orbit.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

SimulatedOrbit SimulatePeriodicOrbit(std::shared_ptr<const DrivenModel> model,
                                     const OperatingPoint& start, const SimulationOptions& options,
                                     int samples_per_period) {
  SimulationOptions settle = options;
  settle.stop_when_settled = true;
  settle.record_samples = false;
  SimulationProblem problem{model, start, {}};
  const SimulationResult run = Simulate(problem, settle);
  const SteadyState& s = run.steady_state;
  if (s.kind != SteadyStateKind::kPeriodic)
    throw NumericalError(fmt::format("the run did not settle on a periodic orbit by t = {}: {}",
                                     run.t_final, s.message));
  SimulatedOrbit orbit;
  orbit.period = s.period;
  orbit.minimum = s.minimum;
  orbit.maximum = s.maximum;
  orbit.amplitude = s.amplitude;
  orbit.section_state = s.section_state;
  orbit.point = s.section_point;
  orbit.settle_time = run.t_final;
  orbit.period_spread = s.period_spread;
  orbit.orbit_mismatch = s.orbit_mismatch;
  orbit.cycles = s.cycles;

  SimulationOptions one = options;
  one.stop_when_settled = false;
  one.classify = false;
  one.t0 = 0.0;
  one.t_end = s.period;
  one.output_step = s.period / std::max(samples_per_period, 1);
  one.record_samples = true;
  problem.start.x = s.section_point;
  const SimulationResult cycle = Simulate(problem, one);
  if (cycle.failed()) throw NumericalError("sampling the orbit failed: " + cycle.message);
  orbit.times = cycle.times;
  orbit.states = cycle.states;
  return orbit;
}

SimulatedOrbit SimulatePeriodicOrbit(const ModelPtr& model, const OperatingPoint& start,
                                     const SimulationOptions& options, int samples_per_period) {
  return SimulatePeriodicOrbit(std::make_shared<const DrivenModel>(model), start, options,
                               samples_per_period);
}

OperatingPoint StartNearHopfCycle(const Model& model, const HopfNormalForm& hopf, double mu) {
  if (!hopf.predicts_orbits())
    throw InputError(fmt::format("the normal form predicts no orbits at the Hopf point {} = {}: {}",
                                 hopf.parameter_name, hopf.mu_c, hopf.Verdict()));
  const double eps = hopf.Epsilon(mu);
  if (!std::isfinite(eps))
    throw InputError(fmt::format(
        "{} = {} is on the side of the Hopf point without orbits "
        "(they exist for {} {} {})",
        hopf.parameter_name, mu, hopf.parameter_name, hopf.side() > 0 ? ">" : "<", hopf.mu_c));
  OperatingPoint at = hopf.point;
  at.p[hopf.parameter] = mu;
  const EquilibriumResult e = SolveEquilibrium(model, at);
  if (e.converged()) at = e.point;
  at.x += eps * hopf.r.real();
  return at;
}

}  // namespace bifctl
