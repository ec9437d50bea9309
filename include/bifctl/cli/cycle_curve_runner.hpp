// `cycles --curve NAME=LOW:HIGH`: from every fold of cycles, period doubling
// and Neimark-Sacker point of the orbit branches, the curve of that
// bifurcation in (the branch's parameter, NAME), both ways within the box
// [--from, --to] x [LOW, HIGH], with its codimension-two points.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/cli/common.hpp"
#include "bifctl/cli/cycle_runner.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"

namespace bifctl {

struct CycleCurveArgs {
  std::string range;  // "NAME=LOW:HIGH"; empty: no curves
  double ds = 0.01, ds_max = 0.05;
  int max_steps = 300;
  bool no_detect = false;
};
// --curve, --curve-ds, --curve-ds-max, --curve-steps, --no-curve-detect.
void AddCycleCurveOptions(CLI::App* cmd, CycleCurveArgs* args);

struct CycleCurveReport {
  std::vector<CycleCurve> curves;
  std::vector<std::string> labels;  // "LPC curve from LPC1", ...
  std::string text;
  nlohmann::json json = nlohmann::json::array();
  bool failed = false;  // a curve could not start or stopped early
};

// The options for the box of `args.range` and [from, to] in the branches'
// parameter; InputError for a malformed range or the branches' parameter.
CycleCurveOptions MakeCycleCurveOptions(const ModelInfo& info, const CycleCurveArgs& args,
                                        int parameter, double from, double to,
                                        int* second_parameter);

// The curves through the LPC, PD and NS points of `branches` (labelled as
// in the JSON: LPC1, PD1, NS1, ... over all branches in order).
CycleCurveReport ContinueCycleCurves(ModelPtr model, const std::vector<CycleBranch>& branches,
                                     int second_parameter, const CycleCurveOptions& options);

}  // namespace bifctl
