// One simulation run: integrate a driven model (its inputs constant, signals
// or feedback laws) from an initial state, sample the time history at
// requested times (dense output), locate events, and decide the steady
// state from the end of the run. Numerical failures (NaN, a step size that
// underflows) end the run with the time and state where they happened; they
// are reported in the result, never thrown.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/simulate/driven_model.hpp"
#include "bifctl/simulate/events.hpp"
#include "bifctl/simulate/integrator.hpp"
#include "bifctl/simulate/steady_state.hpp"

namespace bifctl {

struct SimulationOptions {
  IntegratorOptions integrator;
  double t0 = 0.0;
  double t_end = 10.0;
  // Samples every `output_step` from t0 (and at t_end, and where the run
  // stops); 0: 1000 intervals; negative: no samples.
  double output_step = 0.0;
  // Events are located to this accuracy in time.
  double event_tolerance = 1e-10;
  SteadyStateOptions steady_state;
  // Decide the steady state at the end (otherwise it stays undecided).
  bool classify = true;
  // Check the steady state every half window and stop once it is an
  // equilibrium or a periodic orbit (t_end is then the longest run).
  bool stop_when_settled = false;
  bool IsValid(std::string* why) const;
};

struct SimulationProblem {
  std::shared_ptr<const DrivenModel> model;
  // Initial state x, parameters p of the base model (without time) and
  // constant inputs u.
  OperatingPoint start;
  std::vector<EventSpec> events;
};

enum class SimulationTermination {
  kReachedEnd,
  kStoppedByEvent,
  kSettled,
  kDiverged,
  kNonFinite,
  kStepSizeTooSmall,
  kMaxSteps,
};
std::string ToString(SimulationTermination t);

struct SimulationStats {
  long long accepted_steps = 0;
  long long rejected_steps = 0;
  long long rhs_evaluations = 0;
  long long jacobian_evaluations = 0;
};

struct SimulationResult {
  SimulationTermination termination = SimulationTermination::kReachedEnd;
  std::string message;  // how the run ended, in words
  double t_final = 0.0;
  Eigen::VectorXd x_final;
  // Samples: times[k], states row k (n columns), inputs in effect row k.
  std::vector<double> times;
  Eigen::MatrixXd states;
  Eigen::MatrixXd inputs;
  std::vector<EventRecord> events;
  SteadyState steady_state;
  SimulationStats stats;
  // The run failed numerically (NaN, step size, step count).
  bool failed() const {
    return termination == SimulationTermination::kNonFinite ||
           termination == SimulationTermination::kStepSizeTooSmall ||
           termination == SimulationTermination::kMaxSteps;
  }
};

// Throws InputError when the options are invalid or the sizes of `start`
// do not match the model.
SimulationResult Simulate(const SimulationProblem& problem, const SimulationOptions& options);

}  // namespace bifctl
