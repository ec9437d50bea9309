// bifctl map MODEL --params FIRST,SECOND --range FIRST=A:B --range SECOND=C:D:
// the stability boundary in two parameters: every fold and Hopf curve
// through the box, found from sweeps in the first parameter at evenly spaced
// values of the second, each Hopf curve split into safe (supercritical) and
// dangerous (subcritical) stretches at its generalised Hopf points.
#include <fmt/format.h>

#include <ostream>

#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/twoparam_args.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/twoparam_output.hpp"
#include "bifctl/io/twoparam_report.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/boundary_map.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

class MapCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    CLI::App* cmd = app.add_subcommand(
        "map",
        "map the stability boundary in two parameters: every fold and Hopf curve through a box, "
        "its safe and dangerous stretches, codimension-two points");
    AddCommonOptions(cmd, &args_, true);
    AddTwoParameterOptions(cmd, &two_);
    cmd->add_option("--normalise", normalise_,
                    "state with r_k = 1 in the Hopf eigenvectors (beta2; default: the first)");
    cmd->add_option("--sweeps", sweeps_,
                    "sweeps in the first parameter, at evenly spaced values of the second")
        ->capture_default_str();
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
    BoundaryMapOptions options;
    options.curves = setup.options;
    options.sweeps = sweeps_;
    options.sweep = setup.sweep;
    options.normalise_component = normalise_.empty() ? 0 : info.StateIndex(normalise_);
    const BoundaryMap map = ComputeBoundaryMap(s.model, s.at, setup.parameters, options);
    const std::string& first = info.parameters[setup.parameters.first].name;
    const std::string& second = info.parameters[setup.parameters.second].name;
    out << fmt::format(
        "Model {}\n\nStability boundary in ({}, {}) over {} .. {} x {} .. {}: {} sweeps, {} "
        "curve{}\n",
        info.name, first, second, options.curves.first_min, options.curves.first_max,
        options.curves.second_min, options.curves.second_max, map.sweeps.size(), map.curves.size(),
        map.curves.size() == 1 ? "" : "s");
    std::vector<std::string> labels;
    for (size_t k = 0; k < map.curves.size(); ++k) {
      labels.push_back(fmt::format("{} curve {}", ToString(map.curves[k].kind), k + 1));
      out << "\n" << FormatTwoParameterCurve(info, map.curves[k], labels.back(), two_.every);
    }
    for (const std::string& note : map.notes) out << "note: " << note << "\n";

    json curve_json = json::array();
    for (size_t k = 0; k < map.curves.size(); ++k)
      curve_json.push_back(ToJson(info, map.curves[k], labels[k]));
    json sweeps = json::array();
    for (const Branch& b : map.sweeps) sweeps.push_back(ToJson(info, b));
    const json j = {{"format", "bifctl-map"},
                    {"version", 1},
                    {"model", ToJson(info)},
                    {"parameters", {first, second}},
                    {"box",
                     {{first, {options.curves.first_min, options.curves.first_max}},
                      {second, {options.curves.second_min, options.curves.second_max}}}},
                    {"curves", curve_json},
                    {"sweeps", sweeps},
                    {"notes", map.notes}};
    StageOutputs(args_, j, TwoParameterCurvesToCsv(info, map.curves, labels), &outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      ReportDocument doc{fmt::format("bifctl map: {}", info.name),
                         fmt::format("stability boundary in ({}, {})", first, second),
                         {ModelSection(info, s.at)}};
      ReportSection diagram{"two-parameter", "Stability boundary", {}};
      TwoParameterPicture picture{"", map.curves, {}};
      diagram.blocks.push_back(TwoParameterDiagramPlot({picture}, "two-parameter-diagram"));
      diagram.blocks.push_back(CodimTwoTable(picture));
      doc.sections.push_back(std::move(diagram));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    outputs.Commit();
    out << report_line;
    bool early = false;
    for (const TwoParameterCurve& c : map.curves)
      for (const auto& [termination, message] : c.ends)
        early = early || termination == CurveTermination::kStepTooSmall ||
                termination == CurveTermination::kSingular;
    return early ? 1 : 0;
  }

 private:
  CommonArgs args_;
  TwoParameterArgs two_;
  std::string normalise_;
  int sweeps_ = 5;
  std::string report_path_;
  bool quiet_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeMapCommand() { return std::make_unique<MapCommand>(); }

}  // namespace bifctl
