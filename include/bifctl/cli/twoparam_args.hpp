// Options shared by `bifctl curve` and `bifctl map`: the two parameters, the
// box they range over, and the steps of the curves.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {

struct TwoParameterArgs {
  std::string params;               // "alpha,n3"
  std::vector<std::string> ranges;  // "alpha=0.05:0.6", "n3=-10:5"
  double ds = 0.01, ds_max = 0.1;
  int max_steps = 1000;
  bool no_detect = false;
  int every = 0;
  // The one-parameter sweeps that find the curves' starting points.
  double sweep_ds = 0.01, sweep_ds_max = 0.05;
  int sweep_steps = 2000;
};
void AddTwoParameterOptions(CLI::App* cmd, TwoParameterArgs* args);

// The parameter pair and the curve options with the box of --range;
// InputError for a malformed or missing range.
struct TwoParameterSetup {
  ParameterPair parameters;
  TwoParameterOptions options;
  ContinuationOptions sweep;  // steps only; the caller sets the range
};
TwoParameterSetup ParseTwoParameterArgs(const ModelInfo& info, const TwoParameterArgs& args);

}  // namespace bifctl
