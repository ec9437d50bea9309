// Options and set-up shared by the analysis commands.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/io/output_files.hpp"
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
};
void AddCommonOptions(CLI::App* cmd, CommonArgs* args, bool with_csv);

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
  bool no_detect = false;
  bool switch_branches = false;
  int every = 0;
  bool quiet = false;  // --quiet: no progress bar
  // The value of --from, or `current` (the parameter's value in the model)
  // when it is not given.
  double From(double current) const;
};
void AddBranchOptions(CLI::App* cmd, BranchArgs* args, bool to_required);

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
};
Setup PrepareModel(const CommonArgs& args);

ContinuationOptions MakeContinuationOptions(const BranchArgs& args, double from, double to);

// Registers --json and --csv (those given) with `outputs`.
void AddOutputs(const CommonArgs& args, OutputFiles* outputs);
// Stages --json and --csv (those given).
void StageOutputs(const CommonArgs& args, const nlohmann::json& json, const std::string& csv,
                  OutputFiles* outputs);

}  // namespace bifctl
