// bifctl design MODEL --param NAME --input NAME ...: purely nonlinear
// feedback that makes a Hopf (or stationary) bifurcation safe, verified on
// the closed loop from scratch, exported as model file, formulas, C and JSON.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>

#include "bifctl/cli/branch_runner.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/cli/design_runner.hpp"
#include "bifctl/cli/map_runner.hpp"
#include "bifctl/control/closed_loop.hpp"
#include "bifctl/control/design.hpp"
#include "bifctl/control/export.hpp"
#include "bifctl/control/verify.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

std::string SideBySide(const HopfDesign& d, const DesignVerification& v, double distance) {
  const HopfNormalForm& o = d.open_loop;
  const HopfNormalForm& c = v.closed_loop;
  std::string out = fmt::format("\n{:<34} {:>18} {:>18}\n", "", "open loop", "closed loop");
  auto row = [&](const std::string& name, double a, double b) {
    auto cell = [](double v) {
      return std::isnan(v) ? std::string("none") : fmt::format("{:.10g}", v);
    };
    out += fmt::format("  {:<32} {:>18} {:>18}\n", name, cell(a), cell(b));
  };
  row(o.parameter_name + "_c", o.mu_c, c.mu_c);
  row("omega", o.omega, c.omega);
  row("d Re(lambda)/d " + o.parameter_name, o.transversality, c.transversality);
  row("beta2", o.beta2, c.beta2);
  row("l1 (Kuznetsov)", o.l1, c.l1);
  auto mu2 = [](const HopfNormalForm& h) { return h.predicts_orbits() ? h.mu2 : std::nan(""); };
  row("mu2", mu2(o), mu2(c));
  // At the goal's distance, or 10% of mu_c on the side of stable orbits.
  const double dmu = distance != 0.0
                         ? distance
                         : -0.1 * std::max(0.1, std::abs(o.mu_c)) * (o.transversality > 0 ? -1 : 1);
  const double mu = o.mu_c + dmu;
  const std::string state = d.design_model->info().states[o.normalise_component].name;
  row(fmt::format("amplitude of {} at {} = {:.6g}", state, o.parameter_name, mu),
      o.PredictedAmplitude(mu, o.normalise_component),
      c.PredictedAmplitude(mu, c.normalise_component));
  out += fmt::format("  {:<32} {:>18} {:>18}\n", "verdict", o.ShortVerdict(), c.ShortVerdict());
  return out;
}

class DesignCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd =
        app.add_subcommand("design",
                           "design purely nonlinear feedback that reaches a stability coefficient, "
                           "verify it on the closed loop, export it");
    cmd->add_option("MODEL", args_.model, "model file or built-in name")->required();
    cmd->add_option("--set", args_.sets, "override a parameter, name=value");
    cmd->add_option("--x0", args_.x0, "initial guess of a state, name=value");
    cmd->add_option("--param", parameter_, "bifurcation parameter")->required();
    AddDesignOptions(cmd, &design_, true);
    cmd->add_option("--near", near_, "refine the Hopf point near this parameter value");
    cmd->add_option("--from", from_, "find the bifurcation by continuation from here ...");
    cmd->add_option("--to", to_, "... to here");
    cmd->add_option("--point", point_, "which special point: HB1 (default), HB2, BP1, ...");
    cmd->add_option("--schedule", schedule_,
                    "gains as functions of a second parameter, NAME=A:B:N");
    AddOutputOption(cmd, "--out", &out_dir_,
                    "write closed_loop.toml, law.txt, law.tex, law.c, law.json, design.json into "
                    "this directory (made when missing)");
    AddOutputOption(cmd, "--json", &args_.json_path,
                    "write the design report as JSON (- for stdout)");
    AddMemoryOption(cmd, &max_memory_);
    AddQuietOption(cmd, &quiet_);
    AddMapOptions(cmd, &map_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const Setup s = PrepareModel(args_);
    const ModelInfo& info = s.model->info();
    const int parameter = info.ParameterIndex(parameter_);
    progress_ = ProgressStream(quiet_, err);
    DesignOptions options = MakeDesignOptions(design_, info);
    const RangeCheckOptions range_options = MakeRangeCheckOptions(design_, info);
    OperatingPoint guess = s.at;
    const std::string point = point_.empty() ? "HB1" : point_;
    const bool well_formed =
        point.size() >= 3 && point.size() <= 9 &&
        (point.rfind("HB", 0) == 0 || point.rfind("BP", 0) == 0 || point.rfind("LP", 0) == 0) &&
        point[2] != '0' && std::all_of(point.begin() + 2, point.end(), [](char c) {
          return std::isdigit(static_cast<unsigned char>(c));
        });
    if (!well_formed)
      throw InputError(
          fmt::format("--point {}: expected HB, BP or LP and a number (HB1, BP2, ...)", point));
    const bool stationary = point.rfind("BP", 0) == 0;
    if (!out_dir_.empty() && !schedule_.empty())
      throw InputError("--out writes the files of one design, not with --schedule");
    if (out_dir_ == "-")
      throw InputError("--out names a directory (for six files), not standard output");
    std::optional<MapRequest> map_request;
    if (!map_.spec.empty()) {
      if (stationary || !schedule_.empty())
        throw InputError("--map is for one Hopf design, not with " +
                         (stationary ? "--point " + point : std::string("--schedule")));
      if (from_.empty() || to_.empty())
        throw InputError(
            fmt::format("--map needs --from and --to: the range of {} of the maps", parameter_));
      map_request = ParseMapArgs(info, parameter, ParseOptionValue(from_, "--from"),
                                 ParseOptionValue(to_, "--to"), map_);
    }
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    if (!out_dir_.empty()) {
      for (const char* name : kDesignFiles) outputs.Add(DesignFile(name), "--out", true);
    }
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    if (!from_.empty() || !to_.empty()) {
      guess = FindPoint(s, parameter, point);
    } else if (!near_.empty()) {
      guess.p[parameter] = ParseOptionValue(near_, "--near");
    }
    if (stationary) return RunStationary(s, guess, parameter, options, &outputs, out);
    if (!schedule_.empty()) return RunSchedule(s, guess, parameter, options, &outputs, out);

    const HopfDesign d = DesignHopfControl(s.model, guess, parameter, options);
    out << fmt::format("Hopf point of {} at {} = {:.12g} (omega = {:.8g}, beta2 = {:.8g}, {})\n",
                       info.name, d.open_loop.parameter_name, d.open_loop.mu_c, d.open_loop.omega,
                       d.open_loop.beta2, d.open_loop.ShortVerdict());
    out << FormatSeries(d);
    out << FormatPolynomial(d);
    out << fmt::format("\nTarget beta2 = {:.10g}\n", d.target_beta2);
    if (d.status == DesignStatus::kUnreachable) {
      // No law: nothing is written, the outputs stay as they were.
      err << "error: " << d.message << "\n";
      return 1;
    }
    out << "\nLaw (smallest gains, weighted 2-norm " << fmt::format("{:.6g}", d.law.gains.norm())
        << "):\n"
        << Indent(LawText(d));

    // The closed loop as a model file, analysed from scratch.
    const std::string closed_loop = ClosedLoopFileFor(s.model, d);
    const DesignVerification v = VerifyNearHopfPoint(d, closed_loop);
    out << "\nVerification on the closed-loop model file (continued and analysed from scratch):";
    out << SideBySide(
        d, v, options.goal.kind == DesignGoalKind::kAmplitude ? options.goal.distance : 0.0);
    out << fmt::format("  mu_c shift {:.3e} ({}), beta2 - target {:.3e} ({})\n", v.mu_c_shift,
                       v.mu_c_unchanged ? "unchanged" : "MOVED", v.beta2_error,
                       v.beta2_on_target ? "on target" : "OFF TARGET");

    // Over the range of --from/--to: the orbits of open and closed loop.
    std::optional<RangeCheck> open_range, closed_range;
    std::string range_note;
    if (!from_.empty() && !to_.empty()) {
      const double from = ParseOptionValue(from_, "--from"), to = ParseOptionValue(to_, "--to");
      const ModelPtr closed = TextModel::LoadString(closed_loop, info.name + "_closed_loop.toml");
      try {
        open_range = CheckRange(s.model, s.at, d.open_loop, parameter, from, to, range_options);
        closed_range = CheckRange(closed, OperatingPoint::Defaults(*closed), v.closed_loop,
                                  parameter, from, to, range_options);
      } catch (const NumericalError& e) {
        range_note = fmt::format("  range check not done: {}\n", e.what());
      }
    } else {
      range_note =
          "  range check not done: give --from and --to (the range of " + parameter_ + ")\n";
    }
    out << range_note << FormatRangeChecks(open_range, closed_range, v.passed());
    auto range_json = [](const std::optional<RangeCheck>& c) {
      if (!c) return json(nullptr);
      return json{{"passed", c->passed},           {"mu_c", c->mu_c},
                  {"verified_to", c->verified_to}, {"end", ToString(c->end)},
                  {"reason", c->reason},           {"largest_amplitude", c->largest_amplitude}};
    };

    json report = {
        {"model", ToJson(info)},
        {"open_loop", ToJson(d.design_model->info(), d.open_loop)},
        {"closed_loop", ToJson(d.design_model->info(), v.closed_loop)},
        {"law", LawJson(d)},
        {"series", SeriesJson(d)},
        {"beta2_polynomial", PolynomialJson(d)},
        {"verification",
         {{"mu_c_shift", v.mu_c_shift},
          {"beta2_error", v.beta2_error},
          {"at_design_point", v.passed()},
          {"range",
           {{"open_loop", range_json(open_range)}, {"closed_loop", range_json(closed_range)}}},
          {"passed", v.passed() && closed_range && closed_range->passed}}}};
    if (map_request) {
      // Open and closed loop over the same box: where the law keeps the
      // boundary safe.
      const ModelPtr closed = TextModel::LoadString(closed_loop, info.name + "_closed_loop.toml");
      const std::vector<LoopMap> maps = {
          ComputeLoopMap("open loop", s.model, s.at, *map_request),
          ComputeLoopMap("closed loop", closed, OperatingPoint::Defaults(*closed), *map_request)};
      out << "\n" << FormatLoopMaps(*map_request, maps);
      report["two_parameter"] = ToJson(*map_request, maps);
    }
    // Written also when the verification fails (exit code 1 below): design.json
    // and --json carry the verification's figures.
    StageOutputs(args_, report, "", &outputs);
    if (!out_dir_.empty()) {
      outputs.Stage(DesignFile("closed_loop.toml"), closed_loop);
      outputs.Stage(DesignFile("law.txt"), LawText(d));
      outputs.Stage(DesignFile("law.tex"), LawLatex(d));
      outputs.Stage(DesignFile("law.c"), LawCFunction(d, info.name));
      outputs.Stage(DesignFile("law.json"), LawJson(d).dump(2) + "\n");
      outputs.Stage(DesignFile("design.json"), report.dump(2) + "\n");
    }
    outputs.Commit();
    if (!out_dir_.empty()) {
      const std::string base = DesignFile("");
      out << "\nWrote " << base
          << "{closed_loop.toml, law.txt, law.tex, law.c, law.json, design.json}\n";
      out << "Analyse the closed loop like any model, e.g.\n  bifctl hopf " << base
          << "closed_loop.toml --param " << d.open_loop.parameter_name << " --at "
          << fmt::format("{:.6g}", d.open_loop.mu_c) << "\n";
    }
    if (!v.passed()) {
      err << "error: verification failed: the closed loop does not have the designed "
             "coefficients\n";
      return 1;
    }
    return 0;
  }

 private:
  // The labelled special point of a continuation from --from to --to.
  OperatingPoint FindPoint(const Setup& s, int parameter, const std::string& label) const {
    if (from_.empty() || to_.empty()) throw InputError("--from and --to go together");
    const double from = ParseOptionValue(from_, "--from"), to = ParseOptionValue(to_, "--to");
    BranchArgs b;
    b.max_memory = max_memory_;
    OperatingPoint start = s.at;
    start.p[parameter] = from;
    const Branch branch = ContinueWithProgress(s.model, start, parameter,
                                               MakeContinuationOptions(b, from, to), progress_);
    const std::string type = label.substr(0, 2);
    const int wanted = std::atoi(label.c_str() + 2);
    int count = 0;
    for (int i : branch.special) {
      if (ToString(branch.points[i].type) == type && ++count == wanted) return branch.At(i);
    }
    if (branch.termination == ContinuationTermination::kMemoryLimit)
      throw NumericalError(fmt::format("--point {}: not found before the branch stopped: {}", label,
                                       branch.message));
    throw InputError(fmt::format("--point {}: the branch from {} to {} has {} {} point{}", label,
                                 from, to, count, type, count == 1 ? "" : "s"));
  }

  // The range check of one loop: its equilibria from --from to --to and
  // the orbits from its Hopf point `hopf`.
  RangeCheck CheckRange(const ModelPtr& model, OperatingPoint start, const HopfNormalForm& hopf,
                        int parameter, double from, double to,
                        const RangeCheckOptions& options) const {
    BranchArgs b;
    b.max_memory = max_memory_;
    start.p[parameter] = from;
    const std::vector<Branch> equilibria = {ContinueWithProgress(
        model, start, parameter, MakeContinuationOptions(b, from, to), progress_)};
    CycleOptions o;
    o.parameter_min = std::min(from, to);
    o.parameter_max = std::max(from, to);
    const CycleBranch orbits =
        ContinueCycles(model, hopf.point, parameter, StartFromHopf(*model, hopf, o), o);
    return CheckOrbitsOverRange(orbits, equilibria, hopf.mu_c, options);
  }

  // The six files of --out, in the order they are written.
  static constexpr const char* kDesignFiles[] = {
      "closed_loop.toml", "law.txt", "law.tex", "law.c", "law.json", "design.json"};
  std::string DesignFile(const std::string& name) const {
    return (std::filesystem::path(out_dir_) / name).string();
  }

  int RunStationary(const Setup& s, const OperatingPoint& at, int parameter, const DesignOptions& o,
                    OutputFiles* outputs, std::ostream& out) const {
    const ModelInfo& info = s.model->info();
    const StationaryDesign d = DesignStationaryControl(s.model, at, o);
    const char* name = d.kind == BranchPointKind::kPitchfork ? "beta2" : "beta1";
    out << fmt::format("{} point: {} = {:.10g} open loop, target {:.10g}\n", ToString(d.kind), name,
                       d.open_loop_coefficient, d.target);
    if (d.status == DesignStatus::kUnreachable) throw NumericalError(d.message);
    const DesignedLaw law = Describe(d, info, parameter_, at);
    out << Indent(LawText(law));
    out << fmt::format("closed loop {} = {:.10g}\n", name, d.closed_loop_coefficient);

    // The closed loop as a model file, analysed from scratch: the point is
    // still an equilibrium with a zero eigenvalue (the law vanishes there
    // with its first derivatives), and its coefficient is the target.
    const std::string closed_loop = ClosedLoopFileAt(s.model, law, at);
    const ModelPtr closed = TextModel::LoadString(closed_loop, info.name + "_closed_loop.toml");
    const OperatingPoint closed_at = OperatingPoint::Defaults(*closed);
    const double residual = Rhs(*closed, closed_at).lpNorm<Eigen::Infinity>();
    const Spectrum spectrum = ComputeSpectrum(StateJacobian(*closed, closed_at), false);
    double nearest_zero = std::numeric_limits<double>::infinity();
    for (const auto& lambda : spectrum.eigenvalues)
      nearest_zero = std::min(nearest_zero, std::abs(lambda));
    const bool point_kept =
        residual <= 1e-9 * std::max(1.0, closed_at.x.lpNorm<Eigen::Infinity>()) &&
        nearest_zero <= 1e-8 * spectrum.scale;
    double from_file = std::numeric_limits<double>::quiet_NaN();
    std::string why;
    try {
      const StationaryCoefficients c =
          ComputeStationaryCoefficients(*closed, closed_at, o.normalise_component);
      from_file = d.kind == BranchPointKind::kPitchfork ? c.beta2 : c.beta1;
    } catch (const NumericalError& e) {
      why = e.what();
    }
    const bool on_target = std::isfinite(from_file) && std::abs(from_file - d.target) <=
                                                           1e-6 * std::max(1.0, std::abs(d.target));
    out << "\nVerification on the closed-loop model file (analysed from scratch):\n";
    out << fmt::format(
        "  the {} at {} = {:.12g}: residual {:.3e}, eigenvalue nearest 0 {:.3e} ({})\n",
        ToString(d.kind) + " point", parameter_, at.p[parameter], residual, nearest_zero,
        point_kept ? "kept" : "MOVED");
    if (std::isfinite(from_file))
      out << fmt::format("  {} = {:.10g}, {} - target {:.3e} ({})\n", name, from_file, name,
                         from_file - d.target, on_target ? "on target" : "OFF TARGET");
    else
      out << fmt::format("  {} not computed: {}\n", name, why);

    json law_json = json::array();
    for (size_t j = 0; j < d.law.inputs.size(); ++j)
      law_json.push_back(
          {{"input", d.law.input_names[j]}, {"formula", d.law.Formula(static_cast<int>(j), 17)}});
    json gains = json::object();
    for (int k = 0; k < d.law.gains.size(); ++k) gains[d.law.GainName(k)] = d.law.gains[k];
    const json report = {
        {"model", ToJson(info)},
        {"branch_point",
         {{"kind", ToString(d.kind)},
          {"coefficient", name},
          {"open_loop", d.open_loop_coefficient},
          {"target", d.target},
          {"closed_loop", d.closed_loop_coefficient},
          {"gains", gains},
          {"law", law_json}}},
        {"verification",
         {{"residual", residual},
          {"eigenvalue_nearest_zero", nearest_zero},
          {"point_kept", point_kept},
          {"closed_loop_from_file", std::isfinite(from_file) ? json(from_file) : json(nullptr)},
          {"passed", point_kept && on_target}}}};
    StageOutputs(args_, report, "", outputs);
    if (!out_dir_.empty()) {
      outputs->Stage(DesignFile("closed_loop.toml"), closed_loop);
      outputs->Stage(DesignFile("law.txt"), LawText(law));
      outputs->Stage(DesignFile("law.tex"), LawLatex(law));
      outputs->Stage(DesignFile("law.c"), LawCFunction(law, info.name));
      outputs->Stage(DesignFile("law.json"), LawJson(law).dump(2) + "\n");
      outputs->Stage(DesignFile("design.json"), report.dump(2) + "\n");
    }
    outputs->Commit();
    if (!out_dir_.empty())
      out << "\nWrote " << DesignFile("")
          << "{closed_loop.toml, law.txt, law.tex, law.c, law.json, design.json}\n";
    if (!(point_kept && on_target)) {
      out << "error: verification failed: the closed loop does not have the designed "
             "coefficient at the branch point\n";
      return 1;
    }
    return 0;
  }

  int RunSchedule(const Setup& s, const OperatingPoint& guess, int parameter,
                  const DesignOptions& o, OutputFiles* outputs, std::ostream& out) const {
    const size_t eq = schedule_.find('=');
    if (eq == std::string::npos) throw InputError("--schedule expects NAME=A:B:N");
    const int scheduled = s.model->info().ParameterIndex(schedule_.substr(0, eq));
    std::stringstream range(schedule_.substr(eq + 1));
    std::string a, b, count;
    std::getline(range, a, ':');
    std::getline(range, b, ':');
    std::getline(range, count, ':');
    char* end = nullptr;
    errno = 0;
    const long long parsed = std::strtoll(count.c_str(), &end, 10);
    if (count.empty() || *end != '\0' || errno == ERANGE || parsed < 1 || parsed > 10000)
      throw InputError(fmt::format(
          "--schedule {}: the number of values N must be a whole number from 1 to 10000",
          schedule_));
    const int n = static_cast<int>(parsed);
    const double lo = ParseOptionValue(a, "--schedule"), hi = ParseOptionValue(b, "--schedule");
    std::vector<double> values;
    for (int i = 0; i < n; ++i) values.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
    const ScheduledDesign sd = DesignHopfSchedule(s.model, guess, parameter, scheduled, values, o);
    const FeedbackLaw& law0 = sd.designs.front().law;
    out << fmt::format("{:>12} {:>14} {:>12}", sd.scheduled_parameter, parameter_ + "_c", "beta2");
    for (size_t k = 0; k < law0.monomials.size(); ++k)
      out << fmt::format(" {:>16}", law0.GainName(static_cast<int>(k)));
    out << "\n";
    json rows = json::array();
    for (size_t i = 0; i < values.size(); ++i) {
      const HopfDesign& d = sd.designs[i];
      out << fmt::format("{:>12.6g} {:>14.10g} {:>12.6g}", values[i], d.open_loop.mu_c,
                         d.closed_loop_beta2);
      for (int k = 0; k < d.law.gains.size(); ++k) out << fmt::format(" {:>16.8g}", d.law.gains[k]);
      out << "\n";
      rows.push_back({{"value", values[i]}, {"mu_c", d.open_loop.mu_c}, {"law", LawJson(d)}});
    }
    StageOutputs(args_, {{"schedule", sd.scheduled_parameter}, {"designs", rows}}, "", outputs);
    outputs->Commit();
    return 0;
  }

  static std::string Indent(const std::string& text) {
    std::string out;
    std::stringstream s(text);
    for (std::string line; std::getline(s, line);) out += "  " + line + "\n";
    return out;
  }

  static std::string FormatSeries(const HopfDesign& d) {
    std::string out = "\nSeries terms at the critical point, per input:\n";
    for (const auto& in : d.series.inputs) {
      out += fmt::format("  {}: gamma = [", in.name);
      for (int i = 0; i < in.gamma.size(); ++i)
        out += fmt::format("{}{:.6g}", i ? ", " : "", in.gamma[i]);
      out += fmt::format(
          "], l gamma = {} ({}), condition (3.7) = {:.6g}\n", FormatComplex(in.l_gamma),
          std::abs(in.l_gamma) > 1e-12 ? "critical mode controllable" : "uncontrollable",
          in.condition_3_7);
    }
    return out;
  }

  // The nonzero terms, largest first; at most 12 printed (all in design.json).
  static std::string FormatPolynomial(const HopfDesign& d) {
    const QuadraticPolynomial& q = d.beta2_of_gains;
    std::vector<std::pair<double, std::string>> terms;
    for (int k = 0; k < q.linear.size(); ++k)
      if (q.linear[k] != 0.0) terms.emplace_back(q.linear[k], d.law.GainName(k));
    for (int i = 0; i < q.linear.size(); ++i)
      for (int j = i; j < q.linear.size(); ++j) {
        const double h = (i == j ? 1.0 : 2.0) * q.quadratic(i, j);
        if (h != 0.0)
          terms.emplace_back(
              h, i == j ? d.law.GainName(i) + "^2" : d.law.GainName(i) + "*" + d.law.GainName(j));
      }
    std::stable_sort(terms.begin(), terms.end(), [](const auto& a, const auto& b) {
      return std::abs(a.first) > std::abs(b.first);
    });
    std::string out = fmt::format(
        "\nClosed-loop beta2 as a polynomial in the gains ({} nonzero terms):\n  beta2 = {:.10g}",
        terms.size(), q.constant);
    const size_t shown = std::min<size_t>(terms.size(), 12);
    for (size_t t = 0; t < shown; ++t)
      out += fmt::format("\n          {} {:.6g} {}", terms[t].first < 0 ? "-" : "+",
                         std::abs(terms[t].first), terms[t].second);
    if (shown < terms.size())
      out += fmt::format("\n          ... {} smaller terms (all in design.json)",
                         terms.size() - shown);
    return out + "\n";
  }

  static json SeriesJson(const HopfDesign& d) {
    json a = json::array();
    for (const auto& in : d.series.inputs) {
      a.push_back(
          {{"input", in.name},
           {"gamma", std::vector<double>(in.gamma.data(), in.gamma.data() + in.gamma.size())},
           {"l_gamma", {{"re", in.l_gamma.real()}, {"im", in.l_gamma.imag()}}},
           {"condition_3_7", in.condition_3_7}});
    }
    return a;
  }

  static json PolynomialJson(const HopfDesign& d) {
    const QuadraticPolynomial& q = d.beta2_of_gains;
    json names = json::array();
    for (size_t k = 0; k < d.law.monomials.size(); ++k)
      names.push_back(d.law.GainName(static_cast<int>(k)));
    json quadratic = json::array();
    for (int i = 0; i < q.quadratic.rows(); ++i)
      quadratic.push_back(std::vector<double>(q.quadratic.row(i).data(),
                                              q.quadratic.row(i).data() + q.quadratic.cols()));
    Eigen::VectorXd linear = q.linear;
    return {{"gains", names},
            {"constant", q.constant},
            {"linear", std::vector<double>(linear.data(), linear.data() + linear.size())},
            {"quadratic", quadratic},
            {"form", "beta2 = constant + linear.K + K^T quadratic K"}};
  }

  CommonArgs args_;
  std::string parameter_;
  DesignArgs design_;
  std::string near_, from_, to_, point_, schedule_, out_dir_, max_memory_;
  MapArgs map_;
  bool quiet_ = false;
  std::ostream* progress_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> MakeDesignCommand() { return std::make_unique<DesignCommand>(); }

}  // namespace bifctl
