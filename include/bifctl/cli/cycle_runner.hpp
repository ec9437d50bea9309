// Periodic-orbit continuation from the command line, shared by
// `bifctl cycles` and `bifctl continue --cycles`: the options, and the runs
// from Hopf points (with period-doubling switches) or from a given orbit.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"

namespace bifctl {

struct CycleArgs {
  int ntst = 50;
  int ncol = 4;
  int adapt = 3;
  double ds = 0.01, ds_min = 1e-6, ds_max = 0.1;
  int max_steps = 500;
  double tolerance = 1e-9;
  double locate_tolerance = 1e-7;
  double period_weight = 0.0;
  double max_period_ratio = 100.0;
  std::vector<std::string> user_values;
  bool switch_doubling = false;
  // At each branch point of cycles, the other branch both ways (set from
  // the branch options' --switch).
  bool switch_branch_points = false;
  int max_doublings = 4;
  bool no_orbits = false;
  bool no_detect = false;
  int every = 0;
  std::string csv_path;  // the cycle summary (--cycles-csv in continue)
  // The text of --max-memory (the command's branch options hold it) and the
  // memory the outputs need per byte of the orbit branches (OutputCosts):
  // the branches share the rest of the budget.
  std::string max_memory;
  double output_cost = 0.0;
  bool with_json = true;  // fill CycleReport::json (false: no --json given)
  // Keep every orbit (false when no output shows them: the JSON is not
  // written or --no-orbits).
  bool keep_orbits = true;
  // Where to draw a progress bar per orbit branch (ProgressStream), or none.
  std::ostream* progress = nullptr;
};
// --ntst, --ncol, --adapt, --cycle-ds, --cycle-ds-min, --cycle-ds-max,
// --cycle-steps, --cycle-tol, --locate-tol, --period-weight, --max-period-ratio, --uz,
// --switch-pd, --max-doublings, --no-orbits, --no-cycle-detect,
// --cycle-every.
void AddCycleOptions(CLI::App* cmd, CycleArgs* args);

// The options for a range [from, to] of the parameter, for a model with
// `state_count` states; InputError when they are invalid or the
// collocation system cannot fit into the budget (CheckCycleOptions).
// Commands call it first, before anything runs.
CycleOptions MakeCycleOptions(const CycleArgs& args, int state_count, double from, double to);

struct CycleReport {
  std::string text;
  std::vector<CycleBranch> branches;
  nlohmann::json json = nlohmann::json::array();
  // A branch that ended early (step too small, memory budget): the exit
  // code is 1.
  bool failed = false;
  // The memory the branches take (CycleBranch::StoredBytes).
  double held_bytes = 0.0;
};

// From each Hopf point (labels HB1.. as given), with --switch-pd from
// each period-doubling point found, up to --max-doublings deep, and with
// switch_branch_points from each branch point of cycles of those branches.
CycleReport ContinueCyclesFromHopfPoints(const Setup& setup, int parameter,
                                         const std::vector<HopfNormalForm>& hopf_points,
                                         const std::vector<std::string>& labels,
                                         const CycleArgs& args, double from, double to);

// From an orbit given as a CSV time series over one period: a header row
// with the time column first ("t" or "time") and then the states by name,
// in any order.
CycleReport ContinueCyclesFromOrbitFile(const Setup& setup, int parameter, const std::string& path,
                                        const CycleArgs& args, double from, double to);

// From an orbit of an earlier run (--start FILE:LABEL): the orbit itself,
// corrected at the parameters of `setup`; at a period doubling (PD) the
// doubled branch; at a branch point of cycles (BPC) the other branch.
CycleReport ContinueCyclesFromSavedOrbit(const Setup& setup, int parameter, const SavedPoint& saved,
                                         const CycleArgs& args, double from, double to);

}  // namespace bifctl
