// Options and set-up shared by the analysis commands.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/io/output_files.hpp"
#include "bifctl/io/saved_point.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// MODEL, --set, --x0, --input, --json, --csv.
struct CommonArgs {
  std::string model;
  std::vector<std::string> sets;
  std::vector<std::string> x0;
  std::vector<std::string> inputs;
  std::string json_path;
  std::string csv_path;
  std::string start;  // --start FILE:LABEL (io/saved_point.hpp), where the command has it
};
void AddCommonOptions(CLI::App* cmd, CommonArgs* args, bool with_csv);
// --start FILE:LABEL, with `what` saying which points the command starts from.
CLI::Option* AddStartOption(CLI::App* cmd, CommonArgs* args, const std::string& what);

// --param, --from, --to and the continuation controls.
struct BranchArgs {
  std::string parameter;
  std::string from;
  std::string to;
  // --min, --max: the range the branch may explore when it is wider than
  // from..to (a branch that folds back past its start goes on inside it).
  std::string range_min, range_max;
  double ds = 0.01, ds_min = 1e-8, ds_max = 0.05;
  int max_steps = 2000;
  double max_norm = 1e6;
  // --max-memory: the most memory the results may take (empty: the
  // machine's default, MemoryBudgetFromOption).
  std::string max_memory;
  // The memory the command's outputs need per byte of the branches
  // (OutputCosts::Of), set by the command: the branches get the rest.
  double output_cost = 0.0;
  bool no_detect = false;
  bool switch_branches = false;
  int every = 0;
  bool quiet = false;  // --quiet: no progress bar
  // The value of --from, or `current` (the parameter's value in the model)
  // when it is not given.
  double From(double current) const;
};
void AddBranchOptions(CLI::App* cmd, BranchArgs* args, bool to_required);

// CLI11 checks for numeric options, whose messages say what is wanted: a
// positive number, one >= 0 (both finite), an integer in [lo, hi].
CLI::Validator IsPositive();
CLI::Validator IsNonNegative();
CLI::Validator IsCount(long long lo, long long hi);
// A whole number from 0 to 2^64 - 1 (CLI11 takes "-1" for 2^64 - 1).
CLI::Validator IsUnsigned64();

// --max-memory SIZE on `cmd`, into *text.
void AddMemoryOption(CLI::App* cmd, std::string* text);
// The memory budget --max-memory gives: its value ("2G", "500M", ...), or
// the machine's default (DefaultMemoryBudget) when empty. InputError when
// the text is malformed or asks for more than the machine has.
MemoryBudget MemoryBudgetFromOption(const std::string& text);

// The memory a command's outputs need beside its results, per byte of
// the results: what it builds whatever it writes (the JSON tree and CSV
// text of a branch are built for every run of continue and hopf), and what
// --json (the tree's text), --csv and --report add. The results themselves
// may then take budget.Share(1 / (1 + cost)).
struct OutputCosts {
  double always = 0.0, json = 0.0, csv = 0.0, report = 0.0;
  double Of(bool with_json, bool with_csv, bool with_report) const {
    return always + (with_json ? json : 0.0) + (with_csv ? csv : 0.0) +
           (with_report ? report : 0.0);
  }
};
// Measured as peak resident memory on HP115 (README, "Limits"), with a
// margin: per byte of a branch of equilibria (BranchPointBytes), of a
// branch of orbits (CycleBranch::StoredBytes; the JSON holds every orbit
// or every multiplier and measure as a tree of values), and of a
// simulation's samples (SimulationSampleBytes).
inline constexpr OutputCosts kBranchOutputCosts{14.5, 4.0, 0.0, 9.0};
inline constexpr OutputCosts kCycleOutputCosts{1.0, 20.0, 0.0, 10.0};
inline constexpr OutputCosts kSampleOutputCosts{1.0, 1.5, 0.0, 4.5};

// The hint an error about the memory budget ends with.
std::string MemoryBudgetHint(const std::string& text);

// Where to draw progress bars: `err` when it is a terminal (stderr) and
// --quiet is not given, otherwise nowhere (nullptr), so that logs and pipes
// get no control characters.
std::ostream* ProgressStream(bool quiet, std::ostream& err);

// --quiet (no progress bar), for commands without the branch options.
void AddQuietOption(CLI::App* cmd, bool* quiet);

// An option naming an output file: its value must not be empty ("-" is
// standard output). Outputs are registered with an OutputFiles before the
// run computes and committed together at its end (io/output_files.hpp).
CLI::Option* AddOutputOption(CLI::App* cmd, const std::string& name, std::string* path,
                             const std::string& description);

// --report FILE: also write the results as a self-contained HTML report.
void AddReportOption(CLI::App* cmd, std::string* path);

// Registers `path` given to `option` with `outputs` when it is not empty.
void AddOutput(const std::string& path, const std::string& option, OutputFiles* outputs);

// Stages `document` as the HTML report at `path` (when not empty); returns
// the line that says where it goes and how large it is ("" without a report).
struct ReportDocument;
std::string StageReport(const std::string& path, const ReportDocument& document,
                        OutputFiles* outputs);

// Where the readable summary goes: `out`, or `err` when an output goes to
// standard output (so that `bifctl ... --json - | jq .` works).
std::ostream& SummaryStream(const OutputFiles& outputs, std::ostream& out, std::ostream& err);

// A file name from a model name: letters, digits, '-', '_' and '.' kept,
// everything else '_' (model names are free text).
std::string SafeFileStem(const std::string& name);

// A number or angle ("15deg") given to `option`; InputError otherwise.
double ParseOptionValue(const std::string& text, const std::string& option);

// The model and the operating point the options describe.
struct Setup {
  ModelPtr model;
  OperatingPoint at;
  // With --start: the point read back (at is its state, parameters and
  // inputs, with --set, --x0 and --input applied on top).
  std::optional<SavedPoint> saved;
};
Setup PrepareModel(const CommonArgs& args);

ContinuationOptions MakeContinuationOptions(const BranchArgs& args, double from, double to);

// Registers --json and --csv (those given) with `outputs`.
void AddOutputs(const CommonArgs& args, OutputFiles* outputs);
// Stages --json and --csv (those given).
void StageOutputs(const CommonArgs& args, const nlohmann::json& json, const std::string& csv,
                  OutputFiles* outputs);

}  // namespace bifctl
