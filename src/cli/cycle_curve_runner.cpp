#include "bifctl/cli/cycle_curve_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "bifctl/io/cycle_curve_output.hpp"
#include "bifctl/io/saved_point.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

void AddCycleCurveOptions(CLI::App* cmd, CycleCurveArgs* args) {
  cmd->add_option("--curve", args->range,
                  "continue every LPC, PD and NS point in two parameters: the branch's and "
                  "NAME=LOW:HIGH (within --from .. --to in the first)");
  cmd->add_option("--curve-ds", args->ds, "first step of those curves (default 0.01)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--curve-ds-max", args->ds_max, "largest step of those curves (default 0.05)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--curve-steps", args->max_steps, "steps each way (default 300)")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--no-curve-detect", args->no_detect, "no codimension-two points on those curves");
}

CycleCurveOptions MakeCycleCurveOptions(const ModelInfo& info, const CycleCurveArgs& args,
                                        int parameter, double from, double to,
                                        int* second_parameter) {
  const std::string& text = args.range;
  const size_t equals = text.find('='),
               colon = text.find(':', equals == std::string::npos ? 0 : equals);
  if (equals == std::string::npos || colon == std::string::npos || equals == 0)
    throw InputError(fmt::format("--curve {}: expected NAME=LOW:HIGH", text));
  const std::string name = text.substr(0, equals);
  const int second = info.ParameterIndex(name);
  if (second == parameter)
    throw InputError(fmt::format(
        "--curve {}: {} is the branches' own parameter; name the second parameter", text, name));
  const double low =
      ParseOptionValue(text.substr(equals + 1, colon - equals - 1), "--curve " + name);
  const double high = ParseOptionValue(text.substr(colon + 1), "--curve " + name);
  if (!(low < high) || !std::isfinite(low) || !std::isfinite(high))
    throw InputError(fmt::format("--curve {}: LOW must be below HIGH, both finite", text));
  CycleCurveOptions o;
  o.first_min = std::min(from, to);
  o.first_max = std::max(from, to);
  o.second_min = low;
  o.second_max = high;
  o.initial_step = std::min(args.ds, args.ds_max);
  o.max_step = args.ds_max;
  o.max_steps = args.max_steps;
  o.detect_codim2 = !args.no_detect;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("--curve options: " + why);
  *second_parameter = second;
  return o;
}

CycleCurveReport ContinueCycleCurves(ModelPtr model, const std::vector<CycleBranch>& branches,
                                     int second_parameter, const CycleCurveOptions& options) {
  const ModelInfo& info = model->info();
  CycleCurveReport report;
  std::map<std::string, int> counts;
  for (const CycleBranch& branch : branches) {
    for (int index : branch.special) {
      const CyclePoint& p = branch.points[index];
      const std::string prefix = CycleLabelPrefix(p.type);
      const std::string label = fmt::format("{}{}", prefix, ++counts[prefix]);
      if (p.type != CyclePointType::kFold && p.type != CyclePointType::kPeriodDoubling &&
          p.type != CyclePointType::kNeimarkSacker)
        continue;
      const std::string name = fmt::format("{} curve from {}", ToString(p.type), label);
      report.text += "\n";
      try {
        CycleCurve curve = ContinueCycleCurve(model, branch, index, second_parameter, options);
        report.text += FormatCycleCurve(info, curve, name);
        for (const auto& [termination, message] : curve.ends)
          report.failed = report.failed || termination == CycleCurveTermination::kStepTooSmall;
        report.json.push_back(ToJson(info, curve, name));
        report.curves.push_back(std::move(curve));
        report.labels.push_back(name);
      } catch (const NumericalError& e) {
        report.text += fmt::format("{}: no curve: {}\n", name, e.what());
        report.failed = true;
      }
    }
  }
  if (report.curves.empty() && !report.failed)
    report.text += "\nNo fold of cycles, period doubling or Neimark-Sacker point: no curves.\n";
  return report;
}

}  // namespace bifctl
