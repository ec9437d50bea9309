// bifctl basin MODEL --grid STATE=lo:hi:n [--grid STATE=lo:hi:n]: where
// every initial condition of a grid (or of random samples) ends up.
#include <fmt/format.h>

#include <chrono>
#include <limits>
#include <ostream>

#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/simulation_args.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/progress.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/simulation_output.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/basin.hpp"

namespace bifctl {
namespace {

class BasinCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand(
        "basin",
        "domain of attraction: classify initial conditions on a grid by where they end up");
    AddCommonOptions(cmd, &args_, true);
    DescribeInputOption(cmd);
    if (auto* x0 = cmd->get_option_no_throw("--x0"))
      x0->description("value of a state that is not on an axis, name=value");
    if (auto* csv = cmd->get_option_no_throw("--csv"))
      csv->description("write the map as CSV, one row per initial condition");
    sim_.t_end = "200";
    sim_.window = 20;
    sim_.rtol = 1e-7;
    sim_.atol = 1e-9;
    sim_.equilibrium_tolerance = 1e-5;
    sim_.orbit_tolerance = 1e-3;
    AddSimulationOptions(cmd, &sim_, false);
    cmd->add_option("--grid", grids_,
                    "an axis: state=lower:upper:count (one or two); with --samples, "
                    "state=lower:upper")
        ->required();
    cmd->add_option("--samples", samples_, "random initial conditions instead of the grid")
        ->check(IsCount(0, 4000000));
    cmd->add_option("--seed", seed_, "seed of the random samples")
        ->capture_default_str()
        ->check(IsUnsigned64());
    cmd->add_option("--cluster-tol", cluster_tolerance_,
                    "equilibria and orbits this close (relative) are one attractor")
        ->capture_default_str()
        ->check(IsPositive());
    AddOutputOption(cmd, "--boundary", &boundary_csv_, "write the estimated boundary as CSV");
    AddReportOption(cmd, &report_path_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const SimulationSetup setup = PrepareSimulation(args_, sim_);
    const ModelInfo& info = setup.model->base().info();
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    AddOutput(boundary_csv_, "--boundary", &outputs);
    AddOutput(report_path_, "--report", &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    BasinOptions basin;
    if (samples_ < 0) throw InputError("--samples must not be negative");
    for (const auto& g : grids_) basin.axes.push_back(ParseBasinAxis(info, g, samples_ == 0));
    basin.random_samples = samples_;
    basin.seed = seed_;
    basin.threads = sim_.threads;
    basin.cluster_tolerance = cluster_tolerance_;
    std::string why;
    if (!basin.IsValid(&why)) throw InputError(why);
    int64_t total = samples_;
    if (total == 0) {
      total = 1;
      for (const auto& a : basin.axes) total *= a.count;
    }
    const auto started = std::chrono::steady_clock::now();
    ProgressBar bar(err, "basin", total, ShowProgress(sim_));
    const BasinResult r =
        ComputeBasin(setup.problem, setup.options, basin, [&](int64_t done) { bar.Update(done); });
    bar.Finish();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    out << FormatBasin(info, r);
    out << fmt::format("  {} runs, {} steps, {:.2f} s\n", r.points.size(), r.stats.accepted_steps,
                       seconds);
    nlohmann::json j = {{"model", ToJson(info)}, {"basin", ToJson(info, r)}};
    StageOutputs(args_, j, BasinToCsv(r), &outputs);
    if (!boundary_csv_.empty()) outputs.Stage(boundary_csv_, BasinBoundaryToCsv(r));
    std::string report_line;
    if (!report_path_.empty()) {
      ReportDocument doc{"bifctl basin: " + info.name,
                         fmt::format("basin of {} initial conditions", r.points.size()),
                         {ModelSection(info, setup.problem.start)}};
      doc.sections.push_back(BasinSection(info, r, "basin", ""));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    outputs.Commit();
    out << report_line;
    return 0;
  }

 private:
  CommonArgs args_;
  SimulationArgs sim_;
  std::vector<std::string> grids_;
  int64_t samples_ = 0;
  uint64_t seed_ = 1;
  double cluster_tolerance_ = 1e-2;
  std::string boundary_csv_;
  std::string report_path_;
};

}  // namespace

std::unique_ptr<Command> MakeBasinCommand() { return std::make_unique<BasinCommand>(); }

}  // namespace bifctl
