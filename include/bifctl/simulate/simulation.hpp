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

#include "bifctl/limits/memory.hpp"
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
  // stops); 0: 1000 intervals.
  double output_step = 0.0;
  // Whether to keep the time history (the samples); without it a run keeps
  // only where it ends, its events and the verdict.
  bool record_samples = true;
  // Events are located to this accuracy in time.
  double event_tolerance = 1e-10;
  SteadyStateOptions steady_state;
  // Decide the steady state at the end (otherwise it stays undecided).
  bool classify = true;
  // Check the steady state every half window and stop once it is an
  // equilibrium or a periodic orbit (t_end is then the longest run).
  bool stop_when_settled = false;
  // The most memory the run may keep, in bytes: the samples (known in
  // advance: Simulate refuses a run whose samples do not fit,
  // SimulationSampleBytes) and what grows as the run goes, the steady-state
  // window and the events (the run stops at the budget, kMemoryLimit, with
  // what it has).
  MemoryBudget max_memory;
  bool IsValid(std::string* why) const;
};

// How many samples a run of these options records (0 without
// record_samples), and what they take in memory for a model with
// `state_count` states and `input_count` inputs (time, states and inputs
// of each, in the run's buffers and in the result).
double SimulationSampleCount(const SimulationOptions& options);
double SimulationSampleBytes(const SimulationOptions& options, int state_count, int input_count);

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
  kMemoryLimit,  // what the run keeps reached SimulationOptions::max_memory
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
  // The run failed (NaN, step size, step count, memory); the samples up to
  // where it stopped are kept.
  bool failed() const {
    return termination == SimulationTermination::kNonFinite ||
           termination == SimulationTermination::kStepSizeTooSmall ||
           termination == SimulationTermination::kMaxSteps ||
           termination == SimulationTermination::kMemoryLimit;
  }
};

// Throws InputError when the options are invalid or the sizes of `start`
// do not match the model.
SimulationResult Simulate(const SimulationProblem& problem, const SimulationOptions& options);

}  // namespace bifctl
