// bifctl continue / bifctl hopf: a branch of equilibria with its special
// points, their normal forms, and (hopf) the sensitivity tables.
#include <fmt/format.h>

#include <ostream>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/sensitivity.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/cli/branch_runner.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/cycle_runner.hpp"
#include "bifctl/io/cycle_json.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

class BranchCommand : public Command {
 public:
  explicit BranchCommand(bool hopf) : hopf_(hopf) {}

  CLI::App* Add(CLI::App& app) override {
    CLI::App* cmd =
        hopf_ ? app.add_subcommand("hopf",
                                   "find Hopf points along a branch and compute "
                                   "their normal forms and sensitivities")
              : app.add_subcommand("continue", "continue a branch of equilibria in one parameter");
    AddCommonOptions(cmd, &args_, true);
    AddBranchOptions(cmd, &branch_, !hopf_);
    AddReportOption(cmd, &report_path_);
    AddStartOption(cmd, &args_,
                   "an equilibrium: a fold (LP1), branch point (BP1), Hopf point (HB1) or any "
                   "point (E1.12)");
    cmd->add_option("--normalise", normalise_,
                    "state with r_k = 1 in the eigenvectors (default: the first)");
    if (hopf_) {
      cmd->add_option("--at", at_,
                      "refine a Hopf point near this parameter value instead "
                      "of continuing");
      cmd->add_flag("--no-sensitivity", no_sensitivity_,
                    "skip the table of sensitivities to every parameter");
    } else {
      cmd->add_flag("--cycles", with_cycles_,
                    "also continue the periodic orbits from every Hopf point (see 'cycles')");
      AddOutputOption(cmd, "--cycles-csv", &cycles_.csv_path,
                      "write the orbit summary as CSV (with --cycles)");
      AddCycleOptions(cmd, &cycles_);
    }
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const Setup s = PrepareModel(args_);
    const ModelInfo& info = s.model->info();
    if (s.saved && s.saved->kind == SavedPointKind::kOrbit)
      throw InputError(
          fmt::format("--start {}: a periodic orbit; {} follows equilibria (orbits "
                      "start there with `cycles --start`)",
                      args_.start, hopf_ ? "hopf" : "continue"));
    if (!cycles_.csv_path.empty() && !with_cycles_)
      throw InputError("--cycles-csv needs --cycles (the orbits it tabulates)");
    if (!report_path_.empty() && hopf_ && !at_.empty())
      throw InputError("--report needs a branch (--to); with --at there is only one point");
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    AddOutput(cycles_.csv_path, "--cycles-csv", &outputs);
    AddOutput(report_path_, "--report", &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    const int parameter = info.ParameterIndex(branch_.parameter);
    const int normalise = normalise_.empty() ? 0 : info.StateIndex(normalise_);
    HopfOptions hopf_options;
    hopf_options.normalise_component = normalise;

    if (hopf_ && !at_.empty()) {
      OperatingPoint at = s.at;
      at.p[parameter] = ParseOptionValue(at_, "--at");
      const HopfNormalForm h = ComputeHopfNormalForm(*s.model, at, parameter, hopf_options);
      out << FormatHopf(info, h, "HB1");
      json point = ToJson(info, h);
      out << DescribeDegenerateHopf(*s.model, h, true, &point);
      json j = {{"model", ToJson(info)}, {"hopf_points", json::array({point})}};
      if (!no_sensitivity_) {
        const auto rows = ComputeHopfSensitivities(*s.model, h, hopf_options);
        out << "\n" << FormatSensitivity(h, rows);
        j["sensitivity"] = ToJson(rows);
      }
      StageOutputs(args_, j, "", &outputs);
      outputs.Commit();
      return 0;
    }
    if (branch_.to.empty()) {
      throw InputError(
          "hopf needs --to (continue from --from to --to) or --at "
          "(refine near a value)");
    }

    // Malformed cycle options are reported before anything runs.
    if (with_cycles_) {
      cycles_.max_memory = branch_.max_memory;
      cycles_.switch_branch_points = branch_.switch_branches;
      cycles_.output_cost = kCycleOutputCosts.Of(!args_.json_path.empty(),
                                                 !cycles_.csv_path.empty(), !report_path_.empty());
      MakeCycleOptions(cycles_, info.state_count(), branch_.From(s.at.p[parameter]),
                       ParseOptionValue(branch_.to, "--to"));
    }
    branch_.output_cost = kBranchOutputCosts.Of(!args_.json_path.empty(), !args_.csv_path.empty(),
                                                !report_path_.empty());
    double from = 0.0;
    std::ostream* progress = ProgressStream(branch_.quiet, err);
    const std::vector<Branch> branches = ComputeBranches(s, branch_, parameter, &from, progress);
    const std::string model_text = FormatModel(*s.model);
    out << model_text.substr(0, model_text.find('\n') + 1);
    json branch_json = json::array();
    BifurcationStudy study;
    study.info = info;
    study.branches = branches;
    int hopf_count = 0;
    std::vector<HopfNormalForm> hopf_points;
    for (size_t k = 0; k < branches.size(); ++k) {
      const Branch& b = branches[k];
      out << "\n"
          << (k == 0 ? "" : fmt::format("Secondary branch {}: ", k))
          << FormatBranch(info, b, branch_.every);
      SpecialAnalysis a = AnalyseSpecialPoints(*s.model, b, normalise, hopf_, &hopf_count);
      if (b.special.empty()) {
        out << "  no bifurcation points on this branch\n";
      } else {
        out << (hopf_ ? "" : "\nSpecial points:\n") << a.text;
      }
      for (json nf : a.normal_forms) {
        nf["branch"] = k;
        study.normal_forms.push_back(std::move(nf));
      }
      json bj = ToJson(info, b);
      bj["normal_forms"] = a.normal_forms;
      branch_json.push_back(bj);
      hopf_points.insert(hopf_points.end(), a.hopf.begin(), a.hopf.end());
    }
    json j = {{"model", ToJson(info)}, {"branches", branch_json}};
    if (hopf_ && hopf_points.empty()) {
      out << fmt::format("\nNo Hopf point between {} = {} and {}.\n", branch_.parameter, from,
                         branch_.to);
    } else if (hopf_ && !no_sensitivity_) {
      json sensitivity = json::array();
      for (const auto& h : hopf_points) {
        const auto rows = ComputeHopfSensitivities(*s.model, h, hopf_options);
        out << "\n" << FormatSensitivity(h, rows);
        sensitivity.push_back(ToJson(rows));
      }
      j["sensitivity"] = sensitivity;
    }
    CycleReport cycles;
    if (with_cycles_) {
      std::vector<std::string> labels;
      for (size_t k = 0; k < hopf_points.size(); ++k) labels.push_back(fmt::format("HB{}", k + 1));
      cycles_.with_json = !args_.json_path.empty();
      cycles_.keep_orbits = cycles_.with_json && !cycles_.no_orbits;
      cycles_.progress = progress;
      cycles = ContinueCyclesFromHopfPoints(s, parameter, hopf_points, labels, cycles_, from,
                                            ParseOptionValue(branch_.to, "--to"));
      out << cycles.text;
      LabelCycleSpecialPoints(&cycles.json);
      j["cycle_branches"] = cycles.json;
      if (!cycles_.csv_path.empty())
        outputs.Stage(cycles_.csv_path, CycleBranchesToCsv(info, cycles.branches));
    }
    // A branch that stopped early is written too (exit code 1 below): the
    // JSON says why it stopped.
    StageOutputs(args_, j, BranchToCsv(info, branches.front()), &outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      study.cycles = cycles.branches;
      ReportDocument doc{fmt::format("bifctl {}: {}", hopf_ ? "hopf" : "continue", info.name),
                         fmt::format("{} in {} from {} to {}", hopf_ ? "hopf" : "continue",
                                     branch_.parameter, from, branch_.to),
                         {ModelSection(info, s.at)}};
      for (auto& section : StudySections(study, hopf_ ? "hopf" : "continue"))
        doc.sections.push_back(std::move(section));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    outputs.Commit();
    out << report_line;
    if (cycles.failed) err << "error: a branch of periodic orbits stopped early\n";
    const Branch& main = branches.front();
    if (main.termination == ContinuationTermination::kStepTooSmall ||
        main.termination == ContinuationTermination::kSingular) {
      err << "error: the branch stopped early: " << main.message << "\n";
      return 1;
    }
    for (const Branch& b : branches) {
      if (b.termination == ContinuationTermination::kMemoryLimit) {
        err << "error: the branch stopped early: " << b.message << "; "
            << MemoryBudgetHint(branch_.max_memory) << "\n";
        return 1;
      }
    }
    return cycles.failed ? 1 : 0;
  }

 private:
  bool hopf_;
  bool with_cycles_ = false;
  CycleArgs cycles_;
  CommonArgs args_;
  BranchArgs branch_;
  std::string normalise_;
  std::string at_;
  std::string report_path_;
  bool no_sensitivity_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeContinueCommand() { return std::make_unique<BranchCommand>(false); }
std::unique_ptr<Command> MakeHopfCommand() { return std::make_unique<BranchCommand>(true); }

}  // namespace bifctl
