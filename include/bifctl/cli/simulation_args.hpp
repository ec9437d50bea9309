// Options shared by `bifctl simulate` and `bifctl basin`: the integration
// method and tolerances, events, steady-state criteria, threads and the
// progress bar, and the --input forms beyond a constant (signals, feedback).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "bifctl/cli/common.hpp"
#include "bifctl/simulate/driven_model.hpp"
#include "bifctl/simulate/events.hpp"
#include "bifctl/simulate/simulation.hpp"

namespace bifctl {

struct SimulationArgs {
  std::string t_end;
  std::string t0 = "0";
  std::string method = "dopri5";
  double rtol = 1e-8, atol = 1e-10;
  double dt = 0.0, initial_step = 0.0, max_step = 0.0;
  double output_step = 0.0;
  std::vector<std::string> events;
  double event_tolerance = 1e-10;
  double window = 0.0;
  double equilibrium_tolerance = 1e-6, orbit_tolerance = 1e-4;
  int min_cycles = 3;
  double bound = 1e6;
  int threads = 0;
  bool quiet = false;
  // --max-memory, and the memory the command's outputs need per byte of the
  // samples (OutputCosts, SimulationSampleBytes), set by the command: the
  // run gets the rest.
  std::string max_memory;
  double output_cost = 0.0;
};
// The most threads --threads may ask for.
inline constexpr int kMaxThreads = 1024;

// `t_required`: --t is required (simulate) or defaults to args->t_end.
void AddSimulationOptions(CLI::App* cmd, SimulationArgs* args, bool t_required);
// Replaces the help of the common --input option with the full forms.
void DescribeInputOption(CLI::App* cmd);

// The driven model, start point, events and options the arguments describe.
// InputError for anything malformed, before anything runs.
struct SimulationSetup {
  std::shared_ptr<const DrivenModel> model;
  SimulationProblem problem;
  SimulationOptions options;
};
SimulationSetup PrepareSimulation(const CommonArgs& common, const SimulationArgs& args);

// Whether to draw a progress bar (stderr is a terminal and no --quiet).
bool ShowProgress(const SimulationArgs& args);

}  // namespace bifctl
