// bifctl simulate MODEL --t END: one time history (or an ensemble of runs
// from a CSV of initial conditions and parameter sets) with events and the
// steady-state verdict.
#include <fmt/format.h>

#include <cerrno>
#include <fstream>
#include <ostream>
#include <sstream>

#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/simulation_args.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/progress.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/io/simulation_output.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/limits/paths.hpp"
#include "bifctl/limits/utf8.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/values.hpp"
#include "bifctl/simulate/ensemble.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

// Runs of an ensemble file: a header of state, parameter or input names,
// one row per run (values replace the command line's).
struct EnsembleTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

EnsembleTable ReadEnsemble(const std::string& path) {
  std::istringstream in(ReadInputFile(path, "ensemble file"));
  EnsembleTable table;
  std::string line;
  int number = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    for (std::string cell; std::getline(ss, cell, ',');) {
      while (!cell.empty() && std::isspace(static_cast<unsigned char>(cell.back())))
        cell.pop_back();
      size_t a = 0;
      while (a < cell.size() && std::isspace(static_cast<unsigned char>(cell[a]))) ++a;
      cells.push_back(cell.substr(a));
    }
    return cells;
  };
  while (std::getline(in, line)) {
    ++number;
    if (const auto at = FindInvalidUtf8(line))
      throw InputError({path, number, static_cast<int>(*at) + 1}, "not valid UTF-8 text",
                       EscapeInvalidUtf8(line));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (table.columns.empty()) {
      table.columns = split(line);
      continue;
    }
    const auto cells = split(line);
    if (cells.size() != table.columns.size())
      throw InputError(
          {path, number, 0},
          fmt::format("{} values, the header has {}", cells.size(), table.columns.size()), line);
    std::vector<double> row;
    for (const auto& c : cells) {
      const auto v = ParseValue(c);
      if (!v) throw InputError({path, number, 0}, fmt::format("'{}' is not a number", c), line);
      row.push_back(*v);
    }
    table.rows.push_back(std::move(row));
  }
  if (table.rows.empty()) throw InputError({path, number, 0}, "the ensemble file has no runs");
  return table;
}

class SimulateCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand(
        "simulate", "integrate the model in time: time history, events, and where the run ends up");
    AddCommonOptions(cmd, &args_, true);
    DescribeInputOption(cmd);
    if (auto* x0 = cmd->get_option_no_throw("--x0")) x0->description("initial state, name=value");
    if (auto* csv = cmd->get_option_no_throw("--csv"))
      csv->description("write the time history (or the ensemble's runs) as CSV");
    AddSimulationOptions(cmd, &sim_, true);
    cmd->add_option("--output-step", sim_.output_step,
                    "sample interval of the time history (default: 1000 samples)")
        ->check(IsPositive());
    AddOutputOption(cmd, "--events-csv", &events_csv_, "write the events as CSV");
    cmd->add_flag("--until-settled", until_settled_,
                  "stop as soon as the run is at an equilibrium or on a periodic orbit");
    cmd->add_option("--ensemble", ensemble_,
                    "CSV of runs: a header of state, parameter or input names and one row "
                    "per run; runs in parallel");
    AddReportOption(cmd, &report_path_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    if (ensemble_.empty())
      sim_.output_cost = kSampleOutputCosts.Of(!args_.json_path.empty(), !args_.csv_path.empty(),
                                               !report_path_.empty());
    SimulationSetup setup = PrepareSimulation(args_, sim_);
    setup.options.stop_when_settled = until_settled_;
    const ModelInfo& info = setup.model->base().info();
    if (!ensemble_.empty() && !events_csv_.empty())
      throw InputError("--events-csv is for one run; an ensemble's runs are in --json");
    RecordInputFile(ensemble_);  // read below; no output may replace it
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    AddOutput(events_csv_, "--events-csv", &outputs);
    AddOutput(report_path_, "--report", &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    if (!ensemble_.empty()) return RunEnsemble(setup, &outputs, out, err);

    const SimulationResult r = Simulate(setup.problem, setup.options);
    const IntegratorOptions& io = setup.options.integrator;
    out << fmt::format("Simulated {} from t = {} to {:.10g} with {}", info.name, setup.options.t0,
                       r.t_final, ToString(io.method));
    if (io.method == IntegrationMethod::kRungeKutta4) {
      out << fmt::format(" (dt {})", io.fixed_step);
    } else {
      out << fmt::format(" (rtol {:g}, atol {:g})", io.relative_tolerance, io.absolute_tolerance);
    }
    out << fmt::format(": {} steps ({} rejected), {} evaluations\n", r.stats.accepted_steps,
                       r.stats.rejected_steps, r.stats.rhs_evaluations);
    // At the memory budget the time history so far is written like a
    // complete one; the exit code says that the run stopped early. Any other
    // failure: nothing is written, the outputs stay as they were.
    const bool memory_limit = r.termination == SimulationTermination::kMemoryLimit;
    if (r.failed() && !memory_limit) {
      err << "error: " << r.message << "\n";
      return 1;
    }
    out << "Run: " << r.message << "\n";
    out << "Steady state: " << r.steady_state.message << "\n"
        << FormatSteadyState(info, r.steady_state);
    if (!r.events.empty()) {
      out << fmt::format("Events: {}\n", r.events.size());
      for (size_t k = 0; k < r.events.size() && k < 10; ++k) {
        std::string state;
        for (int i = 0; i < info.state_count(); ++i)
          state += fmt::format("{}{}={:.8g}", i ? " " : "", info.states[i].name, r.events[k].x[i]);
        out << fmt::format("  {:<20} t = {:<16.12g} {}{}\n", r.events[k].name, r.events[k].t, state,
                           r.events[k].stopped ? "  (stop)" : "");
      }
      if (r.events.size() > 10) out << fmt::format("  ... {} more\n", r.events.size() - 10);
    }
    std::string final_state;
    for (int i = 0; i < info.state_count(); ++i)
      final_state += fmt::format("{}{}={:.10g}", i ? " " : "", info.states[i].name, r.x_final[i]);
    out << fmt::format("Final state (t = {:.10g}): {}\n", r.t_final, final_state);

    json j = {{"model", ToJson(info)}, {"simulation", ToJson(info, r, true)}};
    j["simulation"]["method"] = ToString(io.method);
    StageOutputs(args_, j, SamplesToCsv(setup.problem, r), &outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      ReportDocument doc{
          "bifctl simulate: " + info.name,
          fmt::format("simulate from t = {} to {}", setup.options.t0, setup.options.t_end),
          {ModelSection(info, setup.problem.start)}};
      doc.sections.push_back(SimulationSection(info, r, "simulation", "Simulation", ""));
      report_line = StageReport(report_path_, doc, &outputs);
    }
    if (!events_csv_.empty()) outputs.Stage(events_csv_, EventsToCsv(info, r));
    outputs.Commit();
    out << report_line;
    if (memory_limit) {
      err << "error: the run stopped early: " << r.message << "; "
          << MemoryBudgetHint(sim_.max_memory) << "\n";
      return 1;
    }
    return 0;
  }

 private:
  int RunEnsemble(const SimulationSetup& setup, OutputFiles* outputs, std::ostream& out,
                  std::ostream& err) {
    const ModelInfo& info = setup.model->base().info();
    const EnsembleTable table = ReadEnsemble(ensemble_);
    // Each run's result, its row of the CSV and its JSON: about 2 KB.
    constexpr double kRunBytes = 2e3;
    if (!MemoryBudgetFromOption(sim_.max_memory).Fits(table.rows.size() * kRunBytes))
      throw InputError(fmt::format("{}: {} runs would take about {}; {}", ensemble_,
                                   table.rows.size(), FormatBytes(table.rows.size() * kRunBytes),
                                   MemoryBudgetHint(sim_.max_memory)));
    struct Target {
      char kind;
      int index;
    };
    std::vector<Target> targets;
    for (const auto& c : table.columns) {
      if (auto i = info.FindState(c)) {
        targets.push_back({'x', *i});
      } else if (auto p = info.FindParameter(c)) {
        targets.push_back({'p', *p});
      } else if (auto u = info.FindInput(c)) {
        if (setup.model->sources()[*u].kind != InputSource::Kind::kConstant)
          throw InputError(
              fmt::format("{}: column '{}' is an input driven by --input", ensemble_, c));
        targets.push_back({'u', *u});
      } else {
        throw InputError(
            {ensemble_, 1, 0},
            fmt::format("column '{}' is not a state, parameter or input of {}", c, info.name));
      }
    }
    std::vector<SimulationProblem> problems(table.rows.size(), setup.problem);
    for (size_t k = 0; k < table.rows.size(); ++k) {
      for (size_t c = 0; c < targets.size(); ++c) {
        auto& start = problems[k].start;
        (targets[c].kind == 'x'   ? start.x
         : targets[c].kind == 'p' ? start.p
                                  : start.u)[targets[c].index] = table.rows[k][c];
      }
    }
    SimulationOptions options = setup.options;
    options.record_samples = false;
    ProgressBar bar(err, "simulate", static_cast<int64_t>(problems.size()), ShowProgress(sim_));
    const auto results =
        SimulateEnsemble(problems, options, sim_.threads, [&](int64_t done) { bar.Update(done); });
    bar.Finish();

    std::string csv = "index";
    for (const auto& c : table.columns) csv += "," + c;
    csv += ",termination,steady_state,period,t_final";
    for (const auto& s : info.states) csv += "," + s.name;
    csv += "\n";
    json runs = json::array();
    int failed = 0;
    out << fmt::format("Ensemble of {} runs of {}\n", results.size(), info.name);
    for (size_t k = 0; k < results.size(); ++k) {
      const SimulationResult& r = results[k];
      failed += r.failed();
      csv += fmt::format("{}", k);
      for (double v : table.rows[k]) csv += fmt::format(",{}", v);
      csv += fmt::format(
          ",{},{},{},{}", ToString(r.termination), ToString(r.steady_state.kind),
          r.steady_state.kind == SteadyStateKind::kPeriodic ? r.steady_state.period : 0.0,
          r.t_final);
      for (int i = 0; i < info.state_count(); ++i) csv += fmt::format(",{}", r.x_final[i]);
      csv += "\n";
      json run = ToJson(info, r, false);
      run["index"] = k;
      runs.push_back(run);
      if (k < 20)
        out << fmt::format("  {:>5}  {:<12} {}\n", k, ToString(r.steady_state.kind),
                           r.steady_state.message);
    }
    if (results.size() > 20) out << fmt::format("  ... {} more\n", results.size() - 20);
    // Written also when some runs failed (exit code 1 below): each run says how it ended.
    StageOutputs(args_, {{"model", ToJson(info)}, {"runs", runs}}, csv, outputs);
    std::string report_line;
    if (!report_path_.empty()) {
      ReportTable table;
      table.header = {"run", "steady state", "verdict", "t final"};
      for (size_t k = 0; k < results.size(); ++k)
        table.rows.push_back({fmt::format("{}", k), ToString(results[k].steady_state.kind),
                              results[k].steady_state.message,
                              fmt::format("{:.6g}", results[k].t_final)});
      ReportDocument doc{"bifctl simulate: " + info.name,
                         fmt::format("simulate --ensemble {}: {} runs", ensemble_, results.size()),
                         {ModelSection(info, setup.problem.start),
                          ReportSection{"ensemble", "Ensemble", {table}}}};
      report_line = StageReport(report_path_, doc, outputs);
    }
    outputs->Commit();
    out << report_line;
    if (failed > 0) {
      err << fmt::format("error: {} of {} runs failed numerically\n", failed, results.size());
      return 1;
    }
    return 0;
  }

  CommonArgs args_;
  SimulationArgs sim_;
  std::string events_csv_;
  std::string ensemble_;
  std::string report_path_;
  bool until_settled_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeSimulateCommand() { return std::make_unique<SimulateCommand>(); }

}  // namespace bifctl
