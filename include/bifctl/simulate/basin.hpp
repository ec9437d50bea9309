// Domains of attraction: initial conditions on a grid (or uniformly random)
// in one or two chosen states, the other states fixed, each run until it
// settles (simulation.hpp with stop_when_settled), then classified by where
// it ends up. Equilibria (E1, E2, ...) and periodic orbits (P1, P2, ...) are
// told apart by their location, resp. period and range, within
// cluster_tolerance; runs that diverge, stay undecided, fail, or are
// stopped by an event ("stopped:NAME", e.g. a departure limit) form classes
// of their own. Labels are given in order of first appearance in input
// order, so the map is the same for any thread count.
//
// The boundary estimate: for a grid, the midpoint of every pair of
// neighbouring points (along either axis) with different classes; for
// random samples, the midpoint between each point and its nearest
// neighbour (in coordinates scaled to the axis ranges) when their classes
// differ.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bifctl/simulate/simulation.hpp"

namespace bifctl {

struct BasinAxis {
  std::string name;
  int state = -1;
  double lower = 0.0, upper = 0.0;
  int count = 0;  // grid points (unused for random samples)
  double Value(int k) const {
    return count <= 1 ? lower : lower + (upper - lower) * k / (count - 1);
  }
};

// "beta=-0.5:0.5:101" (a grid of 101 points), or "beta=-0.5:0.5" when
// `count_required` is false (a range for random samples). Values may be
// angles ("-10deg"). InputError naming the offending part.
BasinAxis ParseBasinAxis(const ModelInfo& info, const std::string& text, bool count_required,
                         const std::string& option = "--grid");

struct BasinOptions {
  std::vector<BasinAxis> axes;  // one or two
  int64_t random_samples = 0;   // > 0: this many random points, not the grid
  uint64_t seed = 1;
  int threads = 0;  // 0: every core
  double cluster_tolerance = 1e-2;
  bool IsValid(std::string* why) const;
};

struct BasinClass {
  std::string label;
  SteadyStateKind kind = SteadyStateKind::kUndecided;
  SteadyState representative;  // the first run that ended here
  int64_t count = 0;
  double fraction = 0.0;
};

struct BasinPoint {
  double a = 0.0, b = 0.0;  // values of the first and second axis
  int label = -1;           // index into BasinResult::classes
  double t_final = 0.0;     // when the run settled or stopped
  double period = 0.0;      // for periodic runs
};

struct BasinBoundaryPoint {
  double a = 0.0, b = 0.0;
  int label_a = -1, label_b = -1;
};

struct BasinResult {
  std::vector<BasinAxis> axes;
  bool random = false;
  // Grid order: the first axis varies fastest.
  std::vector<BasinPoint> points;
  std::vector<BasinClass> classes;
  std::vector<BasinBoundaryPoint> boundary;
  SimulationStats stats;  // summed over all runs
};

// `base` gives the model, parameters, inputs, the fixed states and the
// events; `options` the integration (t_end: longest run per point, the
// steady-state window and tolerances). Runs in parallel, sharing
// options.max_memory as SimulateEnsemble's runs do; `progress(done)` as in
// ParallelFor.
BasinResult ComputeBasin(const SimulationProblem& base, const SimulationOptions& options,
                         const BasinOptions& basin,
                         const std::function<void(int64_t)>& progress = {});

// One row per initial condition: index, the axis values, class, kind,
// t_final, period.
std::string BasinToCsv(const BasinResult& result);
// One row per boundary point: the axis values and the two classes.
std::string BasinBoundaryToCsv(const BasinResult& result);

}  // namespace bifctl
