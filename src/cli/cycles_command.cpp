// bifctl cycles MODEL --param NAME --to VALUE: periodic orbits by
// collocation, from every Hopf point of the equilibrium branch between
// --from and --to (or one of them: --hopf HB2, --at VALUE), or from a given
// orbit (--orbit FILE.csv), with Floquet multipliers and cycle bifurcations.
#include <fmt/format.h>

#include <ostream>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cli/branch_runner.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/cycle_curve_runner.hpp"
#include "bifctl/cli/cycle_runner.hpp"
#include "bifctl/io/cycle_curve_output.hpp"
#include "bifctl/io/cycle_json.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_files.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

class CyclesCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand(
        "cycles",
        "continue periodic orbits (collocation) from Hopf points or a given orbit, with "
        "Floquet multipliers and cycle bifurcations (LPC, PD, NS, BP)");
    AddCommonOptions(cmd, &args_, true);
    AddBranchOptions(cmd, &branch_, true);
    cmd->add_option("--hopf", hopf_label_,
                    "start only from this Hopf point of the branch (HB1, HB2, ...)");
    cmd->add_option("--at", at_, "start from the Hopf point refined near this parameter value");
    cmd->add_option("--orbit", orbit_path_,
                    "start from an orbit: CSV time series over one period (columns t, states)");
    cmd->add_option("--normalise", normalise_, "state with r_k = 1 in the Hopf eigenvector");
    AddStartOption(cmd, &args_,
                   "a Hopf point (HB1), an orbit (UZ1, C1.40), a period doubling (PD1: the "
                   "doubled branch) or a branch point of cycles (BPC1: the other branch)")
        ->excludes("--orbit")
        ->excludes("--at")
        ->excludes("--hopf");
    AddCycleOptions(cmd, &cycles_);
    AddCycleCurveOptions(cmd, &curves_);
    AddReportOption(cmd, &report_path_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const Setup s = PrepareModel(args_);
    if (s.saved && s.saved->kind == SavedPointKind::kEquilibrium)
      throw InputError(fmt::format(
          "--start {}: an equilibrium{}, not a Hopf point or an orbit: orbits start from those "
          "(an equilibrium branch starts there with `continue --start`)",
          args_.start, s.saved->type.empty() ? "" : " (" + s.saved->type + ")"));
    const ModelInfo& info = s.model->info();
    RecordInputFile(orbit_path_);  // read later; no output may replace it
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    AddOutput(report_path_, "--report", &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    const int parameter = info.ParameterIndex(branch_.parameter);
    const double from = branch_.From(s.at.p[parameter]);
    const double to = ParseOptionValue(branch_.to, "--to");
    if (from == to) throw InputError("--from and --to must differ");
    // Malformed options, and a collocation system that cannot fit, are
    // reported before anything runs.
    cycles_.max_memory = branch_.max_memory;
    cycles_.switch_branch_points = branch_.switch_branches;
    cycles_.output_cost = kCycleOutputCosts.Of(!args_.json_path.empty(), !args_.csv_path.empty(),
                                               !report_path_.empty());
    MakeCycleOptions(cycles_, info.state_count(), from, to);
    int second_parameter = -1;
    CycleCurveOptions curve_options;
    if (!curves_.range.empty())
      curve_options = MakeCycleCurveOptions(info, curves_, parameter, from, to, &second_parameter);
    // The curves' corrector to the orbits' tolerance (--cycle-tol).
    curve_options.newton_tolerance = cycles_.tolerance;
    branch_.output_cost =
        kBranchOutputCosts.Of(!args_.json_path.empty(), false, !report_path_.empty());
    HopfOptions hopf_options;
    hopf_options.normalise_component = normalise_.empty() ? 0 : info.StateIndex(normalise_);
    const std::string model_text = FormatModel(*s.model);
    out << model_text.substr(0, model_text.find('\n') + 1);
    json j = {{"model", ToJson(info)}};

    cycles_.with_json = !args_.json_path.empty();
    cycles_.keep_orbits = cycles_.with_json && !cycles_.no_orbits;
    cycles_.progress = ProgressStream(branch_.quiet, err);
    CycleReport report;
    BifurcationStudy study;
    study.info = info;
    bool equilibrium_memory_limit = false;
    if (s.saved && s.saved->kind == SavedPointKind::kOrbit) {
      report = ContinueCyclesFromSavedOrbit(s, parameter, *s.saved, cycles_, from, to);
    } else if (!orbit_path_.empty()) {
      Setup start = s;
      start.at.p[parameter] = from;
      report = ContinueCyclesFromOrbitFile(start, parameter, orbit_path_, cycles_, from, to);
    } else {
      std::vector<HopfNormalForm> hopf;
      std::vector<std::string> labels;
      if (s.saved) {  // a Hopf point
        hopf.push_back(ComputeHopfNormalForm(*s.model, s.at, parameter, hopf_options));
        labels.push_back(s.saved->label);
      } else if (!at_.empty()) {
        OperatingPoint at = s.at;
        at.p[parameter] = ParseOptionValue(at_, "--at");
        hopf.push_back(ComputeHopfNormalForm(*s.model, at, parameter, hopf_options));
        labels.push_back("HB1");
      } else {
        OperatingPoint start = s.at;
        start.p[parameter] = from;
        const Branch equilibria =
            ContinueWithProgress(s.model, start, parameter,
                                 MakeContinuationOptions(branch_, from, to), cycles_.progress);
        out << fmt::format("Equilibrium branch in {} from {} to {}: {} points; {}\n",
                           branch_.parameter, from, to, equilibria.points.size(),
                           equilibria.message);
        equilibrium_memory_limit = equilibria.termination == ContinuationTermination::kMemoryLimit;
        j["equilibrium_branch"] = ToJson(info, equilibria);
        study.branches.push_back(equilibria);
        int count = 0;
        for (int index : equilibria.special) {
          if (equilibria.points[index].type != PointType::kHopf) continue;
          const std::string label = fmt::format("HB{}", ++count);
          if (!hopf_label_.empty() && label != hopf_label_) continue;
          try {
            hopf.push_back(
                ComputeHopfNormalForm(*s.model, equilibria.At(index), parameter, hopf_options));
            labels.push_back(label);
            json nf = ToJson(info, hopf.back());
            nf["label"] = label;
            nf["index"] = index;
            nf["branch"] = 0;
            study.normal_forms.push_back(std::move(nf));
          } catch (const NumericalError& e) {
            out << fmt::format("  {} at {} = {:.10g}: normal form not computed: {}\n", label,
                               branch_.parameter, equilibria.points[index].parameter, e.what());
          }
        }
        if (!hopf_label_.empty() && hopf.empty())
          throw InputError(
              fmt::format("--hopf {}: the branch has {} Hopf point(s)", hopf_label_, count));
      }
      json hopf_json = json::array();
      for (size_t k = 0; k < hopf.size(); ++k) {
        out << fmt::format("  {:<4} {} = {:.12g}  omega = {:.8g}  beta2 = {:.8g}  ({})\n",
                           labels[k], hopf[k].parameter_name, hopf[k].mu_c, hopf[k].omega,
                           hopf[k].beta2, hopf[k].Verdict());
        json h = ToJson(info, hopf[k]);
        h["label"] = labels[k];
        hopf_json.push_back(h);
      }
      j["hopf_points"] = hopf_json;
      if (hopf.empty()) {
        out << fmt::format(
            "No Hopf point between {} = {} and {}: no periodic orbits to "
            "continue.\n",
            branch_.parameter, from, to);
      }
      report = ContinueCyclesFromHopfPoints(s, parameter, hopf, labels, cycles_, from, to);
    }
    out << report.text;
    LabelCycleSpecialPoints(&report.json);
    j["cycle_branches"] = report.json;
    CycleCurveReport curves;
    if (!curves_.range.empty()) {
      curves = ContinueCycleCurves(s.model, report.branches, second_parameter, curve_options);
      out << curves.text;
      j["cycle_curves"] = curves.json;
    }
    // Written also when a branch stopped early (exit code 1 below).
    StageOutputs(args_, j,
                 curves_.range.empty() ? CycleBranchesToCsv(info, report.branches)
                                       : CycleCurvesToCsv(info, curves.curves, curves.labels),
                 &outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      study.cycles = report.branches;
      ReportDocument doc{"bifctl cycles: " + info.name,
                         fmt::format("cycles in {} from {} to {}", branch_.parameter, from, to),
                         {ModelSection(info, s.at)}};
      for (auto& section : StudySections(study, "cycles"))
        doc.sections.push_back(std::move(section));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    outputs.Commit();
    out << report_line;
    if (curves.failed) {
      err << "error: a curve of cycle bifurcations could not start or stopped early (see its "
             "message above); the points computed so far are in the output\n";
    }
    if (report.failed) {
      err << "error: a branch of periodic orbits stopped early (see its message above); the "
             "points computed so far are in the output\n";
      return 1;
    }
    if (equilibrium_memory_limit) {
      err << "error: the equilibrium branch stopped early at the memory budget; "
          << MemoryBudgetHint(branch_.max_memory) << "\n";
      return 1;
    }
    return curves.failed ? 1 : 0;
  }

 private:
  CommonArgs args_;
  BranchArgs branch_;
  CycleArgs cycles_;
  CycleCurveArgs curves_;
  std::string hopf_label_, at_, orbit_path_, normalise_, report_path_;
};

}  // namespace

std::unique_ptr<Command> MakeCyclesCommand() { return std::make_unique<CyclesCommand>(); }

}  // namespace bifctl
