#include "bifctl/cli/twoparam_args.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/cli/common.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

void AddTwoParameterOptions(CLI::App* cmd, TwoParameterArgs* a) {
  cmd->add_option("--params", a->params, "the two parameters, FIRST,SECOND (e.g. alpha,n3)")
      ->required();
  cmd->add_option("--range", a->ranges,
                  "the range of a parameter, NAME=LOW:HIGH (angles also as 5deg); both are "
                  "needed")
      ->required();
  cmd->add_option("--curve-ds", a->ds, "initial arclength step of the curves")
      ->capture_default_str();
  cmd->add_option("--curve-ds-max", a->ds_max, "maximum step of the curves")->capture_default_str();
  cmd->add_option("--curve-steps", a->max_steps, "maximum steps per direction of each curve")
      ->capture_default_str();
  cmd->add_flag("--no-codim2", a->no_detect, "do not detect codimension-two points");
  cmd->add_option("--ds", a->sweep_ds, "initial arclength step of the one-parameter sweeps")
      ->capture_default_str();
  cmd->add_option("--ds-max", a->sweep_ds_max, "maximum step of the sweeps")->capture_default_str();
  cmd->add_option("--max-steps", a->sweep_steps, "maximum steps of each sweep")
      ->capture_default_str();
  cmd->add_option("--curve-every", a->every,
                  "print every N-th point of a curve (default: ~30 rows)");
}

TwoParameterSetup ParseTwoParameterArgs(const ModelInfo& info, const TwoParameterArgs& a) {
  TwoParameterSetup s;
  const size_t comma = a.params.find(',');
  if (comma == std::string::npos || a.params.find(',', comma + 1) != std::string::npos)
    throw InputError(fmt::format("--params {}: give two parameters, FIRST,SECOND", a.params));
  const std::string first = a.params.substr(0, comma), second = a.params.substr(comma + 1);
  s.parameters.first = info.ParameterIndex(first);
  s.parameters.second = info.ParameterIndex(second);
  if (s.parameters.first == s.parameters.second)
    throw InputError(fmt::format("--params {}: the two parameters must differ", a.params));
  bool have_first = false, have_second = false;
  for (const std::string& text : a.ranges) {
    const size_t equals = text.find('='),
                 colon = text.find(':', equals == std::string::npos ? 0 : equals);
    if (equals == std::string::npos || colon == std::string::npos)
      throw InputError(fmt::format("--range {}: expected NAME=LOW:HIGH", text));
    const std::string name = text.substr(0, equals);
    const double low =
        ParseOptionValue(text.substr(equals + 1, colon - equals - 1), "--range " + name);
    const double high = ParseOptionValue(text.substr(colon + 1), "--range " + name);
    if (!(low < high) || !std::isfinite(low) || !std::isfinite(high))
      throw InputError(fmt::format("--range {}: LOW must be below HIGH, both finite", text));
    if (name == first) {
      s.options.first_min = low;
      s.options.first_max = high;
      have_first = true;
    } else if (name == second) {
      s.options.second_min = low;
      s.options.second_max = high;
      have_second = true;
    } else {
      throw InputError(
          fmt::format("--range {}: '{}' is not one of --params {}", text, name, a.params));
    }
  }
  if (!have_first || !have_second)
    throw InputError(fmt::format("--range is needed for both {} and {}", first, second));
  s.options.curve.initial_step = a.ds;
  s.options.curve.max_step = a.ds_max;
  s.options.curve.max_steps = a.max_steps;
  s.options.detect_codim2 = !a.no_detect;
  std::string why;
  if (!s.options.IsValid(&why)) throw InputError(why);
  s.sweep.initial_step = std::min(a.sweep_ds, a.sweep_ds_max);
  s.sweep.max_step = a.sweep_ds_max;
  s.sweep.max_steps = a.sweep_steps;
  s.sweep.parameter_min = s.options.first_min;
  s.sweep.parameter_max = s.options.first_max;
  if (!s.sweep.IsValid(&why)) throw InputError("the sweeps: " + why);
  return s;
}

}  // namespace bifctl
