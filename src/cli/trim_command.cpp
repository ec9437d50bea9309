// bifctl trim MODEL --condition level|turn|spin|roll: trim as an equilibrium
// of the trim conditions (aircraft/trim.hpp), the aircraft's stability at the
// trim point, and optionally the trim continued in one quantity (--sweep).
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <ostream>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

std::string Stability(const Model& aircraft, const OperatingPoint& at, Spectrum* out) {
  *out = ComputeSpectrum(StateJacobian(aircraft, at), false);
  return ToString(out->stability);
}

class TrimCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand(
        "trim", "trim an aircraft model (steady level flight, turn, spin, roll) as an equilibrium");
    AddCommonOptions(cmd, &args_, true);
    cmd->add_option("--condition", condition_, "level, turn, spin or roll")->capture_default_str();
    cmd->add_option("--fix", options_.fix, "hold this unknown at its given value");
    cmd->add_option("--free", options_.free, "solve for this given quantity instead");
    cmd->add_option("--sweep", sweep_, "continue the trim in this given quantity");
    cmd->add_option("--to", to_, "end value of --sweep");
    cmd->add_option("--ds-max", ds_max_, "maximum arclength step of --sweep")
        ->capture_default_str()
        ->check(IsPositive());
    cmd->add_option("--every", every_, "print every N-th point of --sweep")
        ->capture_default_str()
        ->check(IsCount(0, std::numeric_limits<int>::max()));
    AddMemoryOption(cmd, &max_memory_);
    return cmd;
  }

  int Run(std::ostream& standard_output, std::ostream& err) override {
    const auto condition = TrimConditionFromString(condition_);
    if (!condition) throw InputError("--condition: '" + condition_ + "' (level, turn, spin, roll)");
    options_.condition = *condition;
    const ModelPtr aircraft = LoadModel(args_.model);
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    auto trim = std::make_shared<TrimModel>(aircraft, options_);
    const ModelInfo& info = trim->info();
    OperatingPoint at = OperatingPoint::Defaults(*trim);
    for (const auto& text : args_.sets) {
      const auto [name, value] = ParseAssignment(text, "--set");
      if (info.FindState(name)) {
        throw InputError(
            fmt::format("--set {}: '{}' is a trim unknown; give a guess with --x0 "
                        "or hold it with --fix {}",
                        text, name, name));
      }
      at.p[info.ParameterIndex(name)] = value;
    }
    for (const auto& text : args_.x0) {
      const auto [name, value] = ParseAssignment(text, "--x0");
      at.x[info.StateIndex(name)] = value;
    }
    for (const auto& text : args_.inputs) {
      const auto [name, value] = ParseAssignment(text, "--input");
      at.u[info.InputIndex(name)] = value;
    }
    RequireFinite(*trim, at, "at the trim guess");
    const EquilibriumResult e = SolveEquilibrium(*trim, at);
    out << fmt::format("{} trim of {}\nconditions:\n", ToString(*condition), aircraft->info().name);
    for (const auto& line : trim->EquationText()) out << "  " << line << "\n";
    if (!e.converged()) {
      err << "error: the trim did not converge: " << e.message << "\n";
      return 1;
    }
    const OperatingPoint point = trim->AircraftPoint(e.point);
    const ModelInfo& a = aircraft->info();
    out << fmt::format("solution (residual {:.2e}, {} Newton iterations):\n", e.residual,
                       e.iterations);
    for (int i = 0; i < info.state_count(); ++i) {
      out << fmt::format(
          "  {:<10} = {:>14.8g} {}{}\n", info.states[i].name, e.point.x[i], info.states[i].unit,
          info.states[i].unit == "rad" ? fmt::format("  ({:.6g} deg)", e.point.x[i] * 180.0 / M_PI)
                                       : "");
    }
    out << "aircraft state:\n";
    std::string x0, sets;
    for (int i = 0; i < a.state_count(); ++i) {
      out << fmt::format("  {:<10} = {:>14.8g} {}\n", a.states[i].name, point.x[i],
                         a.states[i].unit);
      x0 += fmt::format(" --x0 {}={:.10g}", a.states[i].name, point.x[i]);
    }
    for (const char* control : {"throttle", "elevator", "aileron", "rudder"}) {
      if (auto k = a.FindParameter(control)) {
        sets += fmt::format(" --set {}={:.10g}", control, point.p[*k]);
      }
    }
    Spectrum spectrum;
    const std::string stability = Stability(*aircraft, point, &spectrum);
    out << "aircraft eigenvalues (" << stability << "):";
    for (int k = 0; k < spectrum.eigenvalues.size(); ++k) {
      out << (k % 4 == 0 ? "\n  " : "  ") << FormatComplex(spectrum.eigenvalues[k]);
    }
    out << "\n";
    if (auto f16 = std::dynamic_pointer_cast<const F16Model>(aircraft)) {
      if (auto why = f16->NonSmoothAt(point)) out << "warning: " << *why << "\n";
    }
    out << "as an equilibrium of " << a.name << ":" << x0 << sets << "\n";
    json j = {
        {"model", ToJson(a)},
        {"condition", ToString(*condition)},
        {"trim", ToJson(info, e)},
        {"aircraft_state", std::vector<double>(point.x.data(), point.x.data() + point.x.size())},
        {"aircraft_parameters",
         std::vector<double>(point.p.data(), point.p.data() + point.p.size())},
        {"stability", stability}};
    std::string csv;
    bool sweep_memory_limit = false;
    std::string sweep_message;
    if (!sweep_.empty()) {
      const int parameter = info.ParameterIndex(sweep_);
      const double from = e.point.p[parameter];
      const double to = ParseOptionValue(to_, "--to");
      BranchArgs b;
      b.ds_max = ds_max_;
      b.ds = std::min(b.ds, ds_max_);
      b.max_memory = max_memory_;
      b.output_cost =
          kBranchOutputCosts.Of(!args_.json_path.empty(), !args_.csv_path.empty(), false);
      const ContinuationOptions co = MakeContinuationOptions(b, from, to);
      ContinuationOptions options = co;
      options.detect_bifurcations = true;
      const Branch branch = Continue(trim, e.point, parameter, options);
      out << fmt::format("\ntrim continued in {} from {} to {} ({} points, {}):\n", sweep_, from,
                         to, branch.points.size(), ToString(branch.termination));
      std::string header = fmt::format("{:>12}", sweep_);
      csv = sweep_;
      for (const Symbol& s : info.states) {
        header += fmt::format(" {:>12}", s.name);
        csv += "," + s.name;
      }
      out << header << "  aircraft\n";
      csv += ",aircraft_stability,max_real_eigenvalue,type\n";
      const int every = every_ > 0 ? every_ : std::max<int>(1, branch.points.size() / 30);
      for (size_t k = 0; k < branch.points.size(); ++k) {
        const BranchPoint& bp = branch.points[k];
        const OperatingPoint ap = trim->AircraftPoint(branch.At(static_cast<int>(k)));
        Spectrum s;
        const std::string st = Stability(*aircraft, ap, &s);
        const double max_real = s.eigenvalues.size() ? s.eigenvalues[0].real() : 0.0;
        csv += fmt::format("{:.10g}", bp.parameter);
        for (int i = 0; i < bp.x.size(); ++i) csv += fmt::format(",{:.10g}", bp.x[i]);
        csv += fmt::format(",{},{:.6g},{}\n", st, max_real, ToString(bp.type));
        const bool special = bp.type != PointType::kRegular;
        if (!special && k % every != 0 && k + 1 != branch.points.size()) continue;
        std::string row = fmt::format("{:>12.6g}", bp.parameter);
        for (int i = 0; i < bp.x.size(); ++i) row += fmt::format(" {:>12.6g}", bp.x[i]);
        out << row << fmt::format("  {} (max Re {:.3g}) {}\n", st, max_real, ToString(bp.type));
      }
      j["sweep"] = ToJson(info, branch);
      sweep_memory_limit = branch.termination == ContinuationTermination::kMemoryLimit;
      if (sweep_memory_limit) sweep_message = branch.message;
    }
    StageOutputs(args_, j, csv, &outputs);
    outputs.Commit();
    if (sweep_memory_limit) {
      err << "error: the sweep stopped early: " << sweep_message << "; "
          << MemoryBudgetHint(max_memory_) << "\n";
      return 1;
    }
    return 0;
  }

 private:
  CommonArgs args_;
  TrimOptions options_;
  std::string condition_ = "level";
  std::string sweep_, to_;
  double ds_max_ = 0.05;
  int every_ = 0;
  std::string max_memory_;
};

}  // namespace

std::unique_ptr<Command> MakeTrimCommand() { return std::make_unique<TrimCommand>(); }

}  // namespace bifctl
