#include "bifctl/cli/common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <ostream>

#include "bifctl/io/progress.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

void AddCommonOptions(CLI::App* cmd, CommonArgs* a, bool with_csv) {
  cmd->add_option("MODEL", a->model,
                  "model file (.toml) or built-in name (hp115, lorenz, "
                  "brusselator)")
      ->required();
  cmd->add_option("--set", a->sets, "override a parameter, name=value (angles also as 15deg)");
  cmd->add_option("--x0", a->x0, "initial guess of a state, name=value");
  cmd->add_option("--input", a->inputs, "constant control input, name=value");
  AddOutputOption(cmd, "--json", &a->json_path, "write the full result as JSON (- for stdout)");
  if (with_csv) AddOutputOption(cmd, "--csv", &a->csv_path, "write a table as CSV (- for stdout)");
}

double BranchArgs::From(double current) const {
  return from.empty() ? current : ParseOptionValue(from, "--from");
}

namespace {

// The number `text` holds in full, if any (CLI11 converts it later).
std::optional<double> FullNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') return std::nullopt;
  return v;
}

CLI::Validator NumberCheck(const std::string& name, const std::string& wanted,
                           bool (*accept)(double)) {
  return CLI::Validator(
      [wanted, accept](std::string& text) -> std::string {
        const auto v = FullNumber(text);
        if (!v || !std::isfinite(*v) || !accept(*v))
          return fmt::format("'{}' is not {}", text, wanted);
        return "";
      },
      "", name);
}

}  // namespace

CLI::Validator IsPositive() {
  return NumberCheck("POSITIVE", "a positive number", [](double v) { return v > 0; });
}
CLI::Validator IsNonNegative() {
  return NumberCheck("NONNEGATIVE", "a number >= 0", [](double v) { return v >= 0; });
}
CLI::Validator IsCount(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi)
          return fmt::format("'{}' is not a whole number from {} to {}", text, lo, hi);
        return "";
      },
      "", fmt::format("{}..{}", lo, hi));
}

CLI::Validator IsUnsigned64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        });
        if (digits) std::strtoull(text.c_str(), &end, 10);
        if (!digits || errno == ERANGE)
          return fmt::format("'{}' is not a whole number from 0 to 18446744073709551615", text);
        return "";
      },
      "", "UINT64");
}

void AddMemoryOption(CLI::App* cmd, std::string* text) {
  cmd->add_option("--max-memory", *text,
                  "the most memory the results may take, outputs included, e.g. 2G or 500M "
                  "(default: half the physical memory, at most 90% of what is available); a "
                  "branch or run that reaches it stops with what it has, a request that cannot "
                  "fit is refused");
}

MemoryBudget MemoryBudgetFromOption(const std::string& text) {
  if (text.empty()) return MemoryBudget();
  const auto bytes = ParseByteSize(text);
  if (!bytes)
    throw InputError(fmt::format(
        "--max-memory {}: not a size in bytes (examples: 2G, 1.5GB, 500M, 64KiB)", text));
  const MachineMemory& m = QueryMachineMemory();
  const double most = std::min({m.physical, m.address_space, m.control_group});
  if (*bytes > most)
    throw InputError(fmt::format(
        "--max-memory {}: more than this process can have ({}{})", text, FormatBytes(most),
        most < m.physical ? ", its address-space or cgroup limit" : " of physical memory"));
  return MemoryBudget::Bytes(*bytes);
}

std::string MemoryBudgetHint(const std::string& text) {
  return fmt::format("the budget is {} (--max-memory{}; the outputs take their share of it)",
                     FormatBytes(MemoryBudgetFromOption(text).bytes()),
                     text.empty() ? ", default" : " " + text);
}

void AddBranchOptions(CLI::App* cmd, BranchArgs* b, bool to_required) {
  cmd->add_option("--param", b->parameter, "continuation parameter")->required();
  cmd->add_option("--from", b->from, "start value (default: current value)");
  auto* to = cmd->add_option("--to", b->to, "end value");
  if (to_required) to->required();
  cmd->add_option("--min", b->range_min,
                  "lowest parameter value the branch may reach (default: the lower of --from "
                  "and --to); a branch that folds back past its start goes on down to it");
  cmd->add_option("--max", b->range_max,
                  "highest parameter value the branch may reach (default: the higher of --from "
                  "and --to)");
  cmd->add_option("--ds", b->ds, "initial arclength step")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--ds-min", b->ds_min, "minimum step")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--ds-max", b->ds_max, "maximum step")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--max-steps", b->max_steps, "maximum number of steps")
      ->capture_default_str()
      ->check(IsCount(1, std::numeric_limits<int>::max()));
  cmd->add_option("--max-norm", b->max_norm, "stop when |x| exceeds this")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_flag("--no-detect", b->no_detect, "do not detect bifurcations");
  cmd->add_flag(
      "--switch", b->switch_branches,
      "at each branch point (of equilibria, and of cycles where orbits are continued), also "
      "continue the other branch");
  cmd->add_option("--every", b->every, "print every N-th point (default: about 30 rows)")
      ->check(IsCount(0, std::numeric_limits<int>::max()));
  AddMemoryOption(cmd, &b->max_memory);
  AddQuietOption(cmd, &b->quiet);
}

std::ostream* ProgressStream(bool quiet, std::ostream& err) {
  return !quiet && StderrIsTerminal() ? &err : nullptr;
}

void AddQuietOption(CLI::App* cmd, bool* quiet) {
  cmd->add_flag("--quiet", *quiet, "no progress bar (none is drawn when stderr is not a terminal)");
}

CLI::Option* AddOutputOption(CLI::App* cmd, const std::string& name, std::string* path,
                             const std::string& description) {
  // An empty value would otherwise mean "not given" and write nothing.
  const CLI::Validator not_empty(
      [](std::string& value) {
        return value.empty() ? std::string(
                                   "the path is empty (give a file name, or - for standard "
                                   "output)")
                             : std::string();
      },
      "", "NotEmpty");
  return cmd->add_option(name, *path, description)->check(not_empty);
}

void AddReportOption(CLI::App* cmd, std::string* path) {
  AddOutputOption(cmd, "--report", path,
                  "also write the results as an interactive HTML report (one file, opens "
                  "offline)");
}

void AddOutput(const std::string& path, const std::string& option, OutputFiles* outputs) {
  if (!path.empty()) outputs->Add(path, option);
}

std::string StageReport(const std::string& path, const ReportDocument& document,
                        OutputFiles* outputs) {
  if (path.empty()) return "";
  std::string html = RenderReportHtml(document);
  const std::string line =
      fmt::format("Report: {} ({:.1f} MB, {} plots)\n", path == "-" ? "standard output" : path,
                  html.size() / 1e6, PlotIds(document).size());
  outputs->Stage(path, std::move(html));
  return line;
}

std::ostream& SummaryStream(const OutputFiles& outputs, std::ostream& out, std::ostream& err) {
  return outputs.WritesToStandardOutput() ? err : out;
}

std::string SafeFileStem(const std::string& name) {
  std::string stem;
  for (char c : name)
    stem +=
        std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  if (stem.empty() || stem.front() == '.') stem = "model" + stem;
  return stem;
}

double ParseOptionValue(const std::string& text, const std::string& option) {
  if (auto v = ParseValue(text)) return *v;
  throw InputError(
      fmt::format("{}: '{}' is not a number (examples: 0.25, "
                  "-1e-3, 15deg)",
                  option, text));
}

CLI::Option* AddStartOption(CLI::App* cmd, CommonArgs* args, const std::string& what) {
  return cmd->add_option("--start", args->start,
                         "start from a labelled point of an earlier run's --json output, "
                         "FILE:LABEL: " +
                             what + " (docs/restart.md)");
}

Setup PrepareModel(const CommonArgs& a) {
  Setup s;
  s.model = LoadModel(a.model);
  const ModelInfo& info = s.model->info();
  s.at = OperatingPoint::Defaults(*s.model);
  if (!a.start.empty()) {
    s.saved = ReadSavedPoint(a.start, info);
    s.at = s.saved->at;
  }
  for (const auto& text : a.sets) {
    const auto [name, value] = ParseAssignment(text, "--set");
    if (!info.FindParameter(name) && (info.FindState(name) || info.FindInput(name))) {
      const bool state = info.FindState(name).has_value();
      throw InputError(fmt::format("--set {}: '{}' is a {}, not a parameter (use {})", text, name,
                                   state ? "state" : "input", state ? "--x0" : "--input"));
    }
    s.at.p[info.ParameterIndex(name)] = value;
  }
  for (const auto& text : a.x0) {
    const auto [name, value] = ParseAssignment(text, "--x0");
    s.at.x[info.StateIndex(name)] = value;
  }
  for (const auto& text : a.inputs) {
    const auto [name, value] = ParseAssignment(text, "--input");
    s.at.u[info.InputIndex(name)] = value;
  }
  RequireFinite(*s.model, s.at, "at the starting point");
  return s;
}

ContinuationOptions MakeContinuationOptions(const BranchArgs& b, double from, double to) {
  if (from == to) throw InputError("--from and --to must differ");
  ContinuationOptions o;
  o.initial_step = b.ds;
  o.min_step = b.ds_min;
  o.max_step = b.ds_max;
  o.max_steps = b.max_steps;
  o.max_state_norm = b.max_norm;
  o.detect_bifurcations = !b.no_detect;
  o.parameter_min = std::min(from, to);
  o.parameter_max = std::max(from, to);
  if (!b.range_min.empty()) {
    const double lowest = ParseOptionValue(b.range_min, "--min");
    if (lowest > o.parameter_min)
      throw InputError(fmt::format("--min {} is above the range --from .. --to ({} .. {})",
                                   b.range_min, o.parameter_min, o.parameter_max));
    o.parameter_min = lowest;
  }
  if (!b.range_max.empty()) {
    const double highest = ParseOptionValue(b.range_max, "--max");
    if (highest < o.parameter_max)
      throw InputError(fmt::format("--max {} is below the range --from .. --to ({} .. {})",
                                   b.range_max, o.parameter_min, o.parameter_max));
    o.parameter_max = highest;
  }
  o.direction = to >= from ? +1 : -1;
  o.max_memory = MemoryBudgetFromOption(b.max_memory).Share(1.0 / (1.0 + b.output_cost));
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  return o;
}

void AddOutputs(const CommonArgs& a, OutputFiles* outputs) {
  AddOutput(a.json_path, "--json", outputs);
  AddOutput(a.csv_path, "--csv", outputs);
}

void StageOutputs(const CommonArgs& a, const nlohmann::json& j, const std::string& csv,
                  OutputFiles* outputs) {
  if (!a.json_path.empty()) outputs->Stage(a.json_path, j.dump(2) + "\n");
  if (!a.csv_path.empty()) outputs->Stage(a.csv_path, csv);
}

}  // namespace bifctl
