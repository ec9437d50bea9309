// bifctl report MODEL --param NAME --from A --to B: the analyses of a
// one-parameter study in one self-contained HTML file: the equilibrium
// branch with its eigenvalues and normal forms, the periodic orbits from
// every Hopf point with their Floquet multipliers, a simulation near the
// first Hopf point, optionally a basin map, and with a design goal (the
// options of `bifctl design`) the closed loop beside the open loop.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <ostream>

#include "bifctl/cli/branch_runner.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/cycle_runner.hpp"
#include "bifctl/cli/design_runner.hpp"
#include "bifctl/cli/map_runner.hpp"
#include "bifctl/control/export.hpp"
#include "bifctl/io/progress.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/io/report_data.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/simulate/basin.hpp"
#include "bifctl/simulate/simulation.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

// A one-parameter study of one model: branches, normal forms, orbits.
struct StudyResult {
  BifurcationStudy study;
  std::vector<HopfNormalForm> hopf;
  bool failed = false;  // a branch stopped early
  std::string text;     // the summary printed on the terminal
};

StudyResult RunStudy(const Setup& s, const std::string& name, int parameter,
                     const BranchArgs& branch_args, CycleArgs cycle_args, bool with_cycles,
                     std::ostream* progress) {
  StudyResult r;
  r.study.name = name;
  r.study.info = s.model->info();
  double from = 0.0;
  r.study.branches = ComputeBranches(s, branch_args, parameter, &from, progress);
  const double to = ParseOptionValue(branch_args.to, "--to");
  int hopf_count = 0;
  for (size_t b = 0; b < r.study.branches.size(); ++b) {
    const Branch& branch = r.study.branches[b];
    SpecialAnalysis a = AnalyseSpecialPoints(*s.model, branch, 0, false, &hopf_count);
    for (json nf : a.normal_forms) {
      nf["branch"] = b;
      r.study.normal_forms.push_back(std::move(nf));
    }
    r.hopf.insert(r.hopf.end(), a.hopf.begin(), a.hopf.end());
    r.text +=
        fmt::format("{}equilibrium branch {}: {} points, {}\n{}", name.empty() ? "" : name + ": ",
                    b + 1, branch.points.size(), branch.message, a.text);
    if (branch.termination == ContinuationTermination::kStepTooSmall ||
        branch.termination == ContinuationTermination::kSingular ||
        branch.termination == ContinuationTermination::kMemoryLimit)
      r.failed = true;
  }
  if (with_cycles && !r.hopf.empty()) {
    std::vector<std::string> labels;
    for (size_t k = 0; k < r.hopf.size(); ++k) labels.push_back(fmt::format("HB{}", k + 1));
    cycle_args.with_json = false;
    cycle_args.keep_orbits = false;
    cycle_args.progress = progress;
    CycleReport cycles =
        ContinueCyclesFromHopfPoints(s, parameter, r.hopf, labels, cycle_args, from, to);
    for (const CycleBranch& c : cycles.branches)
      r.text += fmt::format("{}orbits from {}: {} points, {}\n", name.empty() ? "" : name + ": ",
                            c.origin, c.points.size(), c.message);
    r.study.cycles = std::move(cycles.branches);
    r.failed = r.failed || cycles.failed;
  }
  return r;
}

// Where the simulation runs and starts: on the side of the orbits of the
// first Hopf point, 10% of mu_c away (at least 0.01), from the equilibrium
// displaced along Re(r) by 1.5 times the predicted orbit amplitude when the
// orbits are stable (approached from outside) and by half of it when they
// are not (the unstable orbit is the threshold of the equilibrium). Without a Hopf point: the
// middle of the range, from the branch's equilibrium with the first state nudged.
struct SimulationStart {
  OperatingPoint start;
  double period = 10.0;  // of the orbit expected there
  std::string description;
};

SimulationStart ChooseSimulationStart(const Setup& s, const StudyResult& open, int parameter,
                                      double from, double to, const std::string& at_text) {
  SimulationStart r;
  const ModelInfo& info = s.model->info();
  const std::string& name = info.parameters[parameter].name;
  const double lo = std::min(from, to), hi = std::max(from, to);
  if (!open.hopf.empty()) {
    const HopfNormalForm& h = open.hopf.front();
    const double distance = 0.1 * std::max(0.1, std::abs(h.mu_c));
    double mu =
        at_text.empty() ? h.mu_c + h.side() * distance : ParseOptionValue(at_text, "--sim-at");
    if (at_text.empty() && (mu < lo || mu > hi)) mu = h.mu_c - h.side() * distance;
    double eps = h.Epsilon(mu);
    if (!std::isfinite(eps)) eps = h.Epsilon(h.mu_c + h.side() * distance);
    if (!std::isfinite(eps) || eps <= 0) eps = 0.01;
    r.start = h.point;
    r.start.p[parameter] = mu;
    // Outside a stable orbit (approached from above, faster than from
    // below), inside an unstable one (the threshold of the equilibrium).
    const double scale = h.supercritical() ? 1.5 : 0.5;
    r.start.x = h.point.x + scale * eps * h.r.real();
    r.period = h.PredictedPeriod(mu);
    if (!std::isfinite(r.period)) r.period = h.period();
    r.description = fmt::format(
        "At {} = {:.6g} ({} the first Hopf point {} = {:.6g}, on the side {} orbits), from the "
        "equilibrium of the Hopf point displaced by {} times the predicted orbit amplitude along "
        "Re(r).",
        name, mu, mu < h.mu_c ? "below" : "above", name, h.mu_c,
        mu == h.mu_c + h.side() * distance ? "with" : "without", scale);
    return r;
  }
  const double mu = at_text.empty() ? 0.5 * (lo + hi) : ParseOptionValue(at_text, "--sim-at");
  r.start = s.at;
  r.start.p[parameter] = mu;
  if (!open.study.branches.empty() && !open.study.branches.front().points.empty()) {
    const Branch& b = open.study.branches.front();
    size_t nearest = 0;
    for (size_t i = 0; i < b.points.size(); ++i)
      if (std::abs(b.points[i].parameter - mu) < std::abs(b.points[nearest].parameter - mu))
        nearest = i;
    r.start.x = b.points[nearest].x;
  }
  if (r.start.x.size() > 0) r.start.x[0] += 0.01 * (1.0 + std::abs(r.start.x[0]));
  r.description = fmt::format(
      "At {} = {:.6g} (no Hopf point in the range), from the equilibrium with {} displaced by 1%.",
      name, mu, info.states.empty() ? "" : info.states[0].name);
  return r;
}

SimulationResult RunSimulation(const ModelPtr& model, const OperatingPoint& start, double t_end,
                               const MemoryBudget& max_memory) {
  SimulationProblem problem;
  problem.model = std::make_shared<const DrivenModel>(model);
  problem.start = start;
  SimulationOptions options;
  options.t_end = t_end;
  options.output_step = t_end / 2000;
  options.max_memory = max_memory;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("--sim-t: " + why);
  return Simulate(problem, options);
}

// `start` for a model with other states or parameters (the closed loop,
// with washout filters): values taken over by name, the rest defaults.
OperatingPoint MapByName(const ModelInfo& from_info, const OperatingPoint& start, const Model& to) {
  const ModelInfo& info = to.info();
  OperatingPoint p = OperatingPoint::Defaults(to);
  for (int i = 0; i < info.state_count(); ++i)
    if (auto k = from_info.FindState(info.states[i].name)) p.x[i] = start.x[*k];
  for (int i = 0; i < info.parameter_count(); ++i)
    if (auto k = from_info.FindParameter(info.parameters[i].name)) p.p[i] = start.p[*k];
  return p;
}

std::string Cell(double v) { return std::isfinite(v) ? fmt::format("{:.8g}", v) : "none"; }

class ReportCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand(
        "report",
        "one-parameter study in one interactive HTML file: bifurcation diagram, eigenvalues, "
        "periodic orbits and Floquet multipliers, simulation, optional basin map and "
        "open-loop/closed-loop comparison of a design");
    cmd->add_option("MODEL", args_.model, "model file (.toml) or built-in name")->required();
    cmd->add_option("--set", args_.sets, "override a parameter, name=value");
    cmd->add_option("--x0", args_.x0, "initial guess of a state, name=value");
    AddBranchOptions(cmd, &branch_, true);
    AddOutputOption(cmd, "--out,-o", &out_path_,
                    "the HTML file (default: MODEL-report.html; - for stdout)");
    cmd->add_flag("--no-cycles", no_cycles_, "leave out the periodic orbits");
    cmd->add_option("--sim-at", sim_at_,
                    "parameter value of the simulation (default: 10% beside the first Hopf point, "
                    "on the side of its orbits)");
    cmd->add_option("--sim-t", sim_t_, "length of the simulation (default: 60 orbit periods)")
        ->check(IsPositive());
    cmd->add_option("--basin", basin_grids_,
                    "also a basin map on a grid, state=lower:upper:count (one or two)");
    cmd->add_option("--basin-at", basin_at_,
                    "parameter value of the basin map (default: the simulation's)");
    cmd->add_option("--basin-t", basin_t_, "longest run per initial condition")
        ->capture_default_str()
        ->check(IsPositive());
    AddDesignOptions(cmd, &design_, false);
    AddCycleOptions(cmd, &cycles_);
    AddMapOptions(cmd, &map_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const auto started = std::chrono::steady_clock::now();
    const Setup s = PrepareModel(args_);
    const ModelInfo& info = s.model->info();
    const std::string out_path =
        out_path_.empty() ? SafeFileStem(info.name) + "-report.html" : out_path_;
    OutputFiles outputs(standard_output);
    outputs.Add(out_path, "--out");
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    const int parameter = info.ParameterIndex(branch_.parameter);
    const double from = branch_.From(s.at.p[parameter]);
    const double to = ParseOptionValue(branch_.to, "--to");
    // Malformed options are reported before anything runs.
    std::optional<DesignOptions> design_options;
    if (design_.has_goal()) {
      if (design_.inputs.empty()) throw InputError("a design goal needs --input (the effector)");
      design_options = MakeDesignOptions(design_, info);
      range_options_ = MakeRangeCheckOptions(design_, info);
    } else if (!design_.inputs.empty()) {
      throw InputError("--input needs a design goal: --target-beta2 or --target-amplitude");
    }
    std::vector<BasinAxis> basin_axes;
    for (const auto& g : basin_grids_)
      basin_axes.push_back(ParseBasinAxis(info, g, true, "--basin"));
    const double sim_t = sim_t_.empty() ? 0.0 : ParseOptionValue(sim_t_, "--sim-t");
    const std::optional<MapRequest> map_request = ParseMapArgs(info, parameter, from, to, map_);
    // The report holds everything at once: the equilibrium branches, the
    // orbits and the simulations a third of the budget each, with what the
    // page needs of them.
    const MemoryBudget budget = MemoryBudgetFromOption(branch_.max_memory);
    branch_.output_cost = 3 * (1 + kBranchOutputCosts.Of(false, false, true)) - 1;
    cycles_.max_memory = branch_.max_memory;
    cycles_.switch_branch_points = branch_.switch_branches;
    cycles_.output_cost = 3 * (1 + kCycleOutputCosts.Of(false, false, true)) - 1;
    if (!no_cycles_) MakeCycleOptions(cycles_, info.state_count(), from, to);
    const MemoryBudget simulation_memory =
        budget.Share(1.0 / (3 * (1 + kSampleOutputCosts.Of(false, false, true))));
    std::ostream* progress = ProgressStream(branch_.quiet, err);
    const bool with_design = design_options.has_value();

    ReportDocument doc;
    doc.title = "bifctl report: " + info.name;
    doc.subtitle = CommandLine();
    doc.sections.push_back(ModelSection(info, s.at));

    const StudyResult open = RunStudy(s, with_design ? "open loop" : "", parameter, branch_,
                                      cycles_, !no_cycles_, progress);
    out << open.text;
    for (auto& section : StudySections(open.study, "open", with_design ? " (open loop)" : ""))
      doc.sections.push_back(std::move(section));

    const SimulationStart sim = ChooseSimulationStart(s, open, parameter, from, to, sim_at_);
    const double t_end = sim_t > 0 ? sim_t : 60 * sim.period;
    const SimulationResult run = RunSimulation(s.model, sim.start, t_end, simulation_memory);
    out << fmt::format("simulation: {} = {:.6g}, t = 0 .. {:.6g}: {}; {}\n", branch_.parameter,
                       sim.start.p[parameter], t_end, run.message, run.steady_state.message);
    doc.sections.push_back(SimulationSection(info, run, "simulation",
                                             with_design ? "Simulation (open loop)" : "Simulation",
                                             sim.description));

    if (!basin_axes.empty()) {
      BasinOptions basin;
      basin.axes = basin_axes;
      std::string why;
      if (!basin.IsValid(&why)) throw InputError("--basin: " + why);
      SimulationProblem problem;
      problem.model = std::make_shared<const DrivenModel>(s.model);
      problem.start = sim.start;
      if (!basin_at_.empty())
        problem.start.p[parameter] = ParseOptionValue(basin_at_, "--basin-at");
      SimulationOptions options;
      options.t_end = basin_t_;
      options.max_memory = simulation_memory;
      options.steady_state.window = std::min(20.0, 0.25 * basin_t_);
      options.integrator.relative_tolerance = 1e-7;
      options.integrator.absolute_tolerance = 1e-9;
      options.steady_state.equilibrium_tolerance = 1e-5;
      options.steady_state.orbit_tolerance = 1e-3;
      int64_t total = 1;
      for (const auto& a : basin.axes) total *= a.count;
      ProgressBar bar(progress ? *progress : err, "basin", total, progress != nullptr);
      const BasinResult r =
          ComputeBasin(problem, options, basin, [&](int64_t done) { bar.Update(done); });
      bar.Finish();
      out << fmt::format("basin: {} initial conditions at {} = {:.6g}, {} classes\n",
                         r.points.size(), branch_.parameter, problem.start.p[parameter],
                         r.classes.size());
      doc.sections.push_back(BasinSection(
          info, r, "basin",
          fmt::format("At {} = {:.6g}; the other states as in the simulation's start; each run "
                      "until it settles, at most t = {:.6g}.",
                      branch_.parameter, problem.start.p[parameter], basin_t_)));
    }

    std::vector<LoopMap> maps;
    if (map_request)
      maps.push_back(
          ComputeLoopMap(with_design ? "open loop" : info.name, s.model, s.at, *map_request));
    bool failed = open.failed;
    if (with_design) {
      if (open.hopf.empty())
        throw NumericalError(fmt::format("no Hopf point between {} = {} and {} to design at",
                                         branch_.parameter, from, to));
      const VerifiedDesign vd =
          DesignAndVerify(s, open.hopf.front().point, parameter, *design_options);
      if (vd.design.status == DesignStatus::kUnreachable) throw NumericalError(vd.design.message);
      Setup closed;
      closed.model = TextModel::LoadString(vd.closed_loop_toml, info.name + "_closed_loop.toml");
      closed.at = MapByName(info, s.at, *closed.model);
      const StudyResult closed_study =
          RunStudy(closed, "closed loop", parameter, branch_, cycles_, !no_cycles_, progress);
      out << closed_study.text;
      failed = failed || closed_study.failed;
      const SimulationResult closed_run = RunSimulation(
          closed.model, MapByName(info, sim.start, *closed.model), t_end, simulation_memory);
      out << fmt::format("closed-loop simulation: {}; {}\n", closed_run.message,
                         closed_run.steady_state.message);
      std::optional<RangeCheck> open_range, closed_range;
      if (!no_cycles_) {
        open_range = CheckRangeOf(open.study.branches, open.study.cycles, open.hopf.front().mu_c,
                                  range_options_);
        closed_range = CheckRangeOf(closed_study.study.branches, closed_study.study.cycles,
                                    vd.verification.closed_loop.mu_c, range_options_);
      }
      const std::string range_text =
          FormatRangeChecks(open_range, closed_range, vd.verification.passed());
      doc.sections.push_back(
          DesignSection(vd, open, closed_study, run, closed_run, *design_options, range_text));
      for (auto& section : StudySections(closed_study.study, "closed", " (closed loop)"))
        doc.sections.push_back(std::move(section));
      out << fmt::format(
          "design: {}; closed-loop beta2 = {:.8g} (target {:.8g}), at the design point {}\n{}",
          LawSummary(vd.design), vd.verification.closed_loop.beta2, vd.design.target_beta2,
          vd.verification.passed() ? "verified" : "NOT verified", range_text);
      failed = failed || !vd.verification.passed();
      if (map_request)
        maps.push_back(ComputeLoopMap("closed loop", closed.model, closed.at, *map_request));
    }
    if (map_request) {
      out << FormatLoopMaps(*map_request, maps);
      doc.sections.push_back(LoopMapsSection(*map_request, maps));
    }

    // Written also when a branch stopped early or the design did not verify
    // (exit code 1 below): the report shows what was computed.
    std::string html = RenderReportHtml(doc);
    const size_t bytes = html.size();
    outputs.Stage(out_path, std::move(html));
    outputs.Commit();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(out_path, ec);
    out << fmt::format("Report: {} ({:.1f} MB, {} plots, {:.2f} s)\n",
                       out_path == "-" ? "standard output"
                       : ec            ? out_path
                                       : absolute.string(),
                       bytes / 1e6, PlotIds(doc).size(), seconds);
    if (failed) {
      err << "error: a branch stopped early or the design did not verify; the report shows what "
             "was computed\n";
      return 1;
    }
    return 0;
  }

 private:
  // The command as given, for the report's subtitle.
  std::string CommandLine() const {
    std::string line = fmt::format("bifctl report {} --param {}", args_.model, branch_.parameter);
    if (!branch_.from.empty()) line += " --from " + branch_.from;
    line += " --to " + branch_.to;
    for (const auto& set : args_.sets) line += " --set " + set;
    for (const auto& input : design_.inputs) line += " --input " + input;
    for (const auto& m : design_.measured) line += " --measure " + m;
    for (const auto& t : design_.terms) line += " --terms " + t;
    if (!design_.target_beta2.empty()) line += " --target-beta2 " + design_.target_beta2;
    if (!design_.target_amplitude.empty())
      line += " --target-amplitude " + design_.target_amplitude + " --at " + design_.at;
    for (const auto& g : basin_grids_) line += " --basin " + g;
    if (!map_.spec.empty()) line += " --map " + map_.spec;
    return line;
  }

  static std::string LawSummary(const HopfDesign& d) {
    std::string text;
    for (size_t j = 0; j < d.law.inputs.size(); ++j)
      text += (j ? ", " : "") + d.law.input_names[j] + " = " + d.law.Formula(static_cast<int>(j));
    return text;
  }

  ReportSection DesignSection(const VerifiedDesign& vd, const StudyResult& open,
                              const StudyResult& closed, const SimulationResult& open_run,
                              const SimulationResult& closed_run, const DesignOptions& options,
                              const std::string& range_text) const {
    const HopfDesign& d = vd.design;
    const HopfNormalForm& o = d.open_loop;
    const HopfNormalForm& c = vd.verification.closed_loop;
    ReportSection s{"design", "Design: open loop and closed loop", {}};
    s.blocks.push_back(ReportParagraph{fmt::format(
        "Purely nonlinear feedback designed at the Hopf point {} = {:.10g} for beta2 = {:.6g} "
        "(open loop {:.6g}), then the closed loop written as a model file and analysed from "
        "scratch: mu_c shift {:.3e} ({}), beta2 - target {:.3e} ({}).",
        o.parameter_name, o.mu_c, d.target_beta2, o.beta2, vd.verification.mu_c_shift,
        vd.verification.mu_c_unchanged ? "unchanged" : "moved", vd.verification.beta2_error,
        vd.verification.beta2_on_target ? "on target" : "off target")});
    s.blocks.push_back(ReportPreformatted{LawText(d)});
    s.blocks.push_back(ReportParagraph{
        "Over the range, along the orbits born at the Hopf point (where they stop being stable, "
        "meet a bifurcation of cycles, exceed --max-amplitude, or the equilibria bifurcate "
        "again):"});
    s.blocks.push_back(ReportPreformatted{range_text});
    ReportTable t;
    t.header = {"", "open loop", "closed loop"};
    t.rows.push_back({o.parameter_name + "_c", Cell(o.mu_c), Cell(c.mu_c)});
    t.rows.push_back({"omega", Cell(o.omega), Cell(c.omega)});
    t.rows.push_back(
        {"d Re(lambda)/d " + o.parameter_name, Cell(o.transversality), Cell(c.transversality)});
    t.rows.push_back({"beta2", Cell(o.beta2), Cell(c.beta2)});
    t.rows.push_back({"l1 (Kuznetsov)", Cell(o.l1), Cell(c.l1)});
    auto mu2 = [](const HopfNormalForm& h) { return h.predicts_orbits() ? h.mu2 : std::nan(""); };
    t.rows.push_back({"mu2", Cell(mu2(o)), Cell(mu2(c))});
    const double dmu = options.goal.kind == DesignGoalKind::kAmplitude
                           ? options.goal.distance
                           : o.side() * 0.1 * std::max(0.1, std::abs(o.mu_c));
    const double mu = o.mu_c + dmu;
    const std::string state = d.design_model->info().states[o.normalise_component].name;
    t.rows.push_back(
        {fmt::format("predicted amplitude of {} at {} = {:.6g}", state, o.parameter_name, mu),
         Cell(o.PredictedAmplitude(mu, o.normalise_component)),
         Cell(c.PredictedAmplitude(mu, c.normalise_component))});
    t.rows.push_back({"verdict", o.Verdict(), c.Verdict()});
    s.blocks.push_back(t);
    s.blocks.push_back(BifurcationDiagramPlot({open.study, closed.study}, "design-diagram"));
    // The state that swings most in the open loop (and exists in both), in both runs.
    const ModelInfo& info = open.study.info;
    int largest = 0;
    double range = -1;
    for (int i = 0; i < open_run.states.cols(); ++i) {
      const double r = open_run.states.col(i).maxCoeff() - open_run.states.col(i).minCoeff();
      if (r > range && closed.study.info.FindState(info.states[i].name)) {
        range = r;
        largest = i;
      }
    }
    const int closed_index = *closed.study.info.FindState(info.states[largest].name);
    ReportPlot time = ComparisonTimePlot(
        {"open loop", "closed loop"}, {&open_run, &closed_run}, {largest, closed_index},
        AxisTitle(info.states[largest]), "design-time",
        fmt::format("{} from the same start, open and closed loop", info.states[largest].name));
    time.caption = "Open loop: " + open_run.steady_state.message +
                   ". Closed loop: " + closed_run.steady_state.message + ".";
    s.blocks.push_back(time);
    return s;
  }

  CommonArgs args_;
  BranchArgs branch_;
  CycleArgs cycles_;
  RangeCheckOptions range_options_;
  DesignArgs design_;
  MapArgs map_;
  std::string out_path_, sim_at_, sim_t_, basin_at_;
  std::vector<std::string> basin_grids_;
  double basin_t_ = 200.0;
  bool no_cycles_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeReportCommand() { return std::make_unique<ReportCommand>(); }

}  // namespace bifctl
