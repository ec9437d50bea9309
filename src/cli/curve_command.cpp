// bifctl curve MODEL --params FIRST,SECOND --range FIRST=A:B --range SECOND=C:D:
// a sweep in the first parameter at the current value of the second, then
// the curve of folds or Hopf points through each of its special points (or
// the one --start names) in both parameters, with codimension-two points.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/twoparam_args.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/io/cycle_curve_output.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/io/twoparam_output.hpp"
#include "bifctl/io/twoparam_report.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/generalised_hopf_cycles.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

int FirstFold(const CycleBranch& branch) {
  for (int i : branch.special)
    if (branch.points[i].type == CyclePointType::kFold) return i;
  throw NumericalError("the orbits near the GH point have no fold of cycles");
}

// The box of the fold and Hopf curves, with the steps of cycle curves.
CycleCurveOptions LpcCurveOptions(const TwoParameterOptions& two) {
  CycleCurveOptions o;
  o.first_min = two.first_min;
  o.first_max = two.first_max;
  o.second_min = two.second_min;
  o.second_max = two.second_max;
  o.detect_codim2 = two.detect_codim2;
  // Steps in the arclength of the orbits too: large orbits need long steps.
  o.max_step = 0.2;
  o.max_steps = 500;
  return o;
}

class CurveCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand(
        "curve",
        "continue the folds and Hopf points of a sweep in two parameters, with codimension-two "
        "points (BT, CP, GH, ZH, HH) and their coefficients");
    AddCommonOptions(cmd, &args_, true);
    AddTwoParameterOptions(cmd, &two_);
    cmd->add_option("--normalise", normalise_,
                    "state with r_k = 1 in the Hopf eigenvectors (beta2; default: the first)");
    cmd->add_option("--start", start_,
                    "start only from this special point of the sweep (HB1, LP2, ...; default: "
                    "every fold and Hopf point)");
    cmd->add_flag("--down", down_,
                  "sweep towards decreasing first parameter (default: increasing)");
    cmd->add_flag("--lpc", lpc_,
                  "at each generalised Hopf point, find the fold of cycles born there (the "
                  "orbits of a nearby Hopf point continued until they turn) and continue the "
                  "curve of folds of cycles (LPC) from it in both parameters");
    cmd->add_option("--lpc-offset", lpc_offset_,
                    "distance from the GH point in the second parameter of that Hopf point "
                    "(default: 2% of the curve's extent)")
        ->check(IsNonNegative());
    AddQuietOption(cmd, &quiet_);
    AddReportOption(cmd, &report_path_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const Setup s = PrepareModel(args_);
    const ModelInfo& info = s.model->info();
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    AddOutput(report_path_, "--report", &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    const TwoParameterSetup setup = ParseTwoParameterArgs(info, two_);
    const ParameterPair pair = setup.parameters;
    HopfOptions hopf_options;
    hopf_options.normalise_component = normalise_.empty() ? 0 : info.StateIndex(normalise_);
    const std::string& first = info.parameters[pair.first].name;
    const std::string& second = info.parameters[pair.second].name;
    const double second_value = s.at.p[pair.second];
    if (second_value < setup.options.second_min || second_value > setup.options.second_max)
      throw InputError(fmt::format("{} = {} (the sweep's value) lies outside --range {}", second,
                                   second_value, second));

    // The sweep starts where the model is (its equilibrium guess belongs
    // there), upwards (or with --down downwards) in the first parameter.
    const double from = s.at.p[pair.first];
    if (from < setup.options.first_min || from > setup.options.first_max)
      throw InputError(fmt::format("{} = {} (where the sweep starts) lies outside --range {}",
                                   first, from, first));
    // Like `continue --min --max`: a branch that folds back goes on inside
    // the whole range.
    ContinuationOptions sweep_options = setup.sweep;
    sweep_options.direction = down_ ? -1 : +1;
    const Branch sweep = Continue(s.model, s.at, pair.first, sweep_options);
    out << fmt::format(
        "Model {}\n\nSweep in {} within {} .. {} from {} at {} = {}: {} points; {}\n", info.name,
        first, setup.options.first_min, setup.options.first_max, from, second, second_value,
        sweep.points.size(), sweep.message);
    {
      int folds = 0, hopfs = 0;
      for (int index : sweep.special) {
        const BranchPoint& p = sweep.points[index];
        if (p.type != PointType::kFold && p.type != PointType::kHopf) continue;
        const bool hopf = p.type == PointType::kHopf;
        // The pair on the axis: of the upper half plane, the nearest to it.
        double omega = 0.0, nearest = std::numeric_limits<double>::infinity();
        for (int k = 0; k < p.eigenvalues.size(); ++k) {
          if (p.eigenvalues[k].imag() > 0 && std::abs(p.eigenvalues[k].real()) < nearest) {
            nearest = std::abs(p.eigenvalues[k].real());
            omega = p.eigenvalues[k].imag();
          }
        }
        out << fmt::format("  {}{:<3} {} = {:.12g}{}{}\n", hopf ? "HB" : "LP",
                           hopf ? ++hopfs : ++folds, first, p.parameter,
                           p.located ? "" : " (not located)",
                           hopf ? fmt::format("  omega = {:.6g}", omega) : "");
      }
    }
    std::vector<TwoParameterCurve> curves;
    std::vector<std::string> labels;
    int folds = 0, hopfs = 0;
    bool chosen = start_.empty();
    bool early = false;
    for (int index : sweep.special) {
      const BranchPoint& p = sweep.points[index];
      if (p.type != PointType::kFold && p.type != PointType::kHopf) continue;
      const bool hopf = p.type == PointType::kHopf;
      const std::string label = fmt::format("{}{}", hopf ? "HB" : "LP", hopf ? ++hopfs : ++folds);
      if (!start_.empty() && label != start_) continue;
      chosen = true;
      out << fmt::format("\n{} at {} = {:.12g}:\n", label, first, p.parameter);
      if (!p.located) {
        out << "  not located on the sweep (" << p.note << "): no curve from it\n";
        continue;
      }
      try {
        const TwoParameterCurve curve =
            hopf ? ContinueHopfCurve(
                       s.model,
                       ComputeHopfNormalForm(*s.model, sweep.At(index), pair.first, hopf_options),
                       pair, setup.options)
                 : ContinueFoldCurve(s.model, sweep.At(index), pair, setup.options);
        const std::string name = fmt::format("{} curve from {}", ToString(curve.kind), label);
        out << FormatTwoParameterCurve(info, curve, name, two_.every);
        for (const auto& [termination, message] : curve.ends)
          early = early || termination == CurveTermination::kStepTooSmall ||
                  termination == CurveTermination::kSingular;
        curves.push_back(curve);
        labels.push_back(label);
      } catch (const NumericalError& e) {
        out << "  no curve: " << e.what() << "\n";
        early = true;
      }
    }
    if (!chosen)
      throw InputError(fmt::format("--start {}: the sweep has {} Hopf point(s) and {} fold(s)",
                                   start_, hopfs, folds));
    if (curves.empty() && start_.empty()) out << "\nNo fold or Hopf point on the sweep.\n";

    json curve_json = json::array();
    for (size_t k = 0; k < curves.size(); ++k)
      curve_json.push_back(ToJson(info, curves[k], labels[k]));
    std::vector<CycleCurve> lpc_curves;
    if (lpc_) {
      // The fold of cycles at every GH point (codim2 order as in the JSON),
      // and the curve of folds of cycles through it in both parameters.
      FoldOfCyclesOptions fold_options;
      fold_options.offset = lpc_offset_;
      fold_options.cycles.keep_orbits = false;
      for (size_t k = 0; k < curves.size(); ++k) {
        for (size_t m = 0; m < curves[k].codim2.size(); ++m) {
          const CodimTwoPoint& gh = curves[k].codim2[m];
          if (gh.type != CodimTwoType::kGeneralisedHopf || !gh.located) continue;
          const CurveSample& at = curves[k].points[gh.index];
          json& entry = curve_json[k]["codim2_points"][m]["fold_of_cycles"];
          try {
            const FoldOfCyclesNearGH f =
                FindFoldOfCyclesNearGeneralisedHopf(s.model, curves[k], gh, fold_options);
            entry = {{second, f.second},
                     {"hopf_point", f.mu_c},
                     {"predicted", f.predicted},
                     {"found", f.found}};
            if (f.found) {
              entry[first] = f.first;
              entry["period"] = f.period;
              out << fmt::format(
                  "\nFold of cycles near GH ({} = {:.10g}, {} = {:.10g}): at {} = {:.10g} the "
                  "orbits of the Hopf point {} = {:.10g} turn at {} = {:.10g} (period {:.8g}); "
                  "the normal form predicts {:.10g}\n",
                  first, at.first, second, at.second, second, f.second, first, f.mu_c, first,
                  f.first, f.period, f.predicted);
              const std::string name = fmt::format("LPC curve from the GH point of {}", labels[k]);
              try {
                const CycleCurve lpc =
                    ContinueCycleCurve(s.model, f.branch, FirstFold(f.branch), pair.second,
                                       LpcCurveOptions(setup.options));
                out << FormatCycleCurve(info, lpc, name, two_.every);
                entry["curve"] = ToJson(info, lpc, name);
                for (const auto& [termination, message] : lpc.ends)
                  early = early || termination == CycleCurveTermination::kStepTooSmall;
                lpc_curves.push_back(lpc);
              } catch (const NumericalError& e) {
                out << fmt::format("{}: no curve: {}\n", name, e.what());
                entry["curve_note"] = e.what();
                early = true;
              } catch (const InputError& e) {
                // The fold found is not one the curve can start from (the
                // curves above are kept and written).
                out << fmt::format("{}: no curve: {}\n", name, e.what());
                entry["curve_note"] = e.what();
                early = true;
              }
            } else {
              entry["note"] = f.note;
              out << fmt::format("\nFold of cycles near GH ({} = {:.10g}): {}\n", second, at.second,
                                 f.note);
            }
          } catch (const NumericalError& e) {
            entry = {{"found", false}, {"note", e.what()}};
            out << fmt::format("\nFold of cycles near GH ({} = {:.10g}): {}\n", second, at.second,
                               e.what());
          }
        }
      }
    }
    const json j = {{"format", "bifctl-curves"},
                    {"version", 1},
                    {"model", ToJson(info)},
                    {"sweep", ToJson(info, sweep)},
                    {"curves", curve_json}};
    StageOutputs(args_, j, TwoParameterCurvesToCsv(info, curves, labels), &outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      ReportDocument doc{fmt::format("bifctl curve: {}", info.name),
                         fmt::format("curve in ({}, {})", first, second),
                         {ModelSection(info, s.at)}};
      ReportSection diagram{"two-parameter", "Two-parameter diagram", {}};
      TwoParameterPicture picture{"", curves, lpc_curves};
      diagram.blocks.push_back(TwoParameterDiagramPlot({picture}, "two-parameter-diagram"));
      diagram.blocks.push_back(CodimTwoTable(picture));
      doc.sections.push_back(std::move(diagram));
      BifurcationStudy study;
      study.info = info;
      study.branches = {sweep};
      for (auto& section : StudySections(study, "sweep", " (the sweep)"))
        doc.sections.push_back(std::move(section));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    outputs.Commit();
    out << report_line;
    return early ? 1 : 0;
  }

 private:
  CommonArgs args_;
  TwoParameterArgs two_;
  std::string normalise_;
  std::string start_;
  std::string report_path_;
  bool quiet_ = false;
  bool down_ = false;
  bool lpc_ = false;
  double lpc_offset_ = 0.0;
};

}  // namespace

std::unique_ptr<Command> MakeCurveCommand() { return std::make_unique<CurveCommand>(); }

}  // namespace bifctl
