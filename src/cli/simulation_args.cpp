#include "bifctl/cli/simulation_args.hpp"

#include <fmt/format.h>

#include "bifctl/io/progress.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

void AddSimulationOptions(CLI::App* cmd, SimulationArgs* a, bool t_required) {
  auto* t = cmd->add_option(
      "--t", a->t_end, t_required ? "end time of the run" : "longest run per initial condition");
  if (t_required) {
    t->required();
  } else {
    t->capture_default_str();
  }
  cmd->add_option("--t0", a->t0, "start time")->capture_default_str();
  cmd->add_option("--method", a->method,
                  "dopri5 (adaptive, non-stiff), rosenbrock4 (adaptive, stiff, exact "
                  "Jacobian), rk4 (fixed step --dt)")
      ->capture_default_str();
  cmd->add_option("--rtol", a->rtol, "relative tolerance")
      ->capture_default_str()
      ->check(IsNonNegative());
  cmd->add_option("--atol", a->atol, "absolute tolerance")
      ->capture_default_str()
      ->check(IsNonNegative());
  cmd->add_option("--dt", a->dt, "step of rk4")->check(IsPositive());
  cmd->add_option("--initial-step", a->initial_step, "first step (default: automatic)")
      ->check(IsPositive());
  cmd->add_option("--max-step", a->max_step, "largest step (default: no limit)")
      ->check(IsPositive());
  cmd->add_option("--event", a->events,
                  "an event: \"LHS = RHS\" (crossing), \"LHS > RHS\" or \"LHS < RHS\" "
                  "(limit); then optionally \"if GLHS > GRHS\" (guard; also <, >=, <=) and "
                  "flags \", up\", \", down\", \", stop\", \", name=LABEL\". Example: "
                  "--event \"abs(phi) > 1.5, stop\"");
  cmd->add_option("--event-tol", a->event_tolerance, "accuracy of event times")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--window", a->window,
                  "length of the tail used to decide the steady state (default: a quarter "
                  "of the run)");
  cmd->add_option("--eq-tol", a->equilibrium_tolerance,
                  "equilibrium: largest range over the window, times max(1, |x|)")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--orbit-tol", a->orbit_tolerance,
                  "periodic orbit: largest relative change between cycles")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--min-cycles", a->min_cycles, "periodic orbit: cycles needed in the window")
      ->capture_default_str()
      ->check(IsCount(1, 1000000));
  cmd->add_option("--bound", a->bound, "diverged when some |x_i| exceeds this")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--threads", a->threads, "threads for ensembles (default: every core)")
      ->check(IsCount(0, kMaxThreads));
  AddMemoryOption(cmd, &a->max_memory);
  AddQuietOption(cmd, &a->quiet);
}

void DescribeInputOption(CLI::App* cmd) {
  if (CLI::Option* o = cmd->get_option_no_throw("--input")) {
    o->description(
        "a control input: name=VALUE (constant), name=step(t0=1, amplitude=0.01), "
        "pulse(t0, width, amplitude), doublet(t0, width, amplitude), sweep(t0, duration, f0, "
        "f1, amplitude), name=csv:FILE (time series), or name=EXPRESSION (a feedback law "
        "of the states, parameters and t, e.g. dCn=\"-2*beta^3\")");
  }
}

bool ShowProgress(const SimulationArgs& args) { return !args.quiet && StderrIsTerminal(); }

SimulationSetup PrepareSimulation(const CommonArgs& common, const SimulationArgs& a) {
  // Constants go through the shared set-up like everywhere else; the other
  // forms drive the inputs.
  CommonArgs constants = common;
  constants.inputs.clear();
  std::vector<std::string> driven;
  for (const auto& text : common.inputs) {
    const size_t eq = text.find('=');
    if (eq != std::string::npos && ParseValue(text.substr(eq + 1))) {
      constants.inputs.push_back(text);
    } else {
      driven.push_back(text);
    }
  }
  const Setup s = PrepareModel(constants);
  const ModelInfo driven_info = DrivenModel::MakeInfo(s.model->info());
  std::vector<InputSource> sources(s.model->info().inputs.size());
  std::vector<std::string> given(sources.size());
  for (const auto& text : common.inputs) {
    const auto [index, source] = ParseInputAssignment(driven_info, text, "--input");
    if (!given[index].empty())
      throw InputError(fmt::format("--input {}: '{}' is already given ('{}')", text,
                                   driven_info.inputs[index].name, given[index]));
    given[index] = text;
    if (source.kind != InputSource::Kind::kConstant) sources[index] = source;
  }
  SimulationSetup setup;
  setup.model = std::make_shared<const DrivenModel>(s.model, std::move(sources));
  setup.problem.model = setup.model;
  setup.problem.start = s.at;
  for (const auto& text : a.events) setup.problem.events.push_back(ParseEvent(text, driven_info));

  SimulationOptions& o = setup.options;
  const auto method = IntegrationMethodFromString(a.method);
  if (!method)
    throw InputError(
        fmt::format("--method {}: unknown (known: dopri5, rosenbrock4, rk4)", a.method));
  o.integrator.method = *method;
  o.integrator.relative_tolerance = a.rtol;
  o.integrator.absolute_tolerance = a.atol;
  o.integrator.fixed_step = a.dt;
  o.integrator.initial_step = a.initial_step;
  o.integrator.max_step = a.max_step;
  o.t0 = ParseOptionValue(a.t0, "--t0");
  o.t_end = ParseOptionValue(a.t_end, "--t");
  o.output_step = a.output_step;
  o.event_tolerance = a.event_tolerance;
  o.steady_state.window = a.window;
  o.steady_state.equilibrium_tolerance = a.equilibrium_tolerance;
  o.steady_state.orbit_tolerance = a.orbit_tolerance;
  o.steady_state.min_cycles = a.min_cycles;
  o.steady_state.divergence_bound = a.bound;
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  if (a.threads < 0 || a.threads > kMaxThreads)
    throw InputError(
        fmt::format("--threads {}: from 0 (every core) to {}", a.threads, kMaxThreads));
  // The samples, and what the outputs make of them, are known now: they
  // must fit, and the run keeps the rest of the budget (for its
  // steady-state window and events, which grow as it goes).
  const int n = s.model->info().state_count(), m = s.model->info().input_count();
  const MemoryBudget budget = MemoryBudgetFromOption(a.max_memory);
  const double samples = SimulationSampleBytes(o, n, m);
  const double outputs = samples * a.output_cost;
  if (!budget.Fits(samples + outputs))
    throw InputError(fmt::format(
        "the {:.0f} samples of the time history would take about {} with the outputs asked "
        "for; {}: a larger --output-step or a shorter run (--t)",
        SimulationSampleCount(o), FormatBytes(samples + outputs), MemoryBudgetHint(a.max_memory)));
  o.max_memory = budget.Less(outputs);
  // The right-hand side with the driven inputs, at the start.
  OperatingPoint at = s.at;
  at.p.conservativeResize(at.p.size() + 1);
  at.p[at.p.size() - 1] = o.t0;
  RequireFinite(*setup.model, at, "at the starting point with the --input laws");
  return setup;
}

}  // namespace bifctl
