#include "bifctl/cli/design_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "bifctl/control/closed_loop.hpp"
#include "bifctl/control/export.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl {
namespace {

std::vector<std::string> SplitList(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    std::stringstream s(item);
    for (std::string part; std::getline(s, part, ',');)
      if (!part.empty()) out.push_back(part);
  }
  return out;
}

// The model file a closed loop is derived from.
std::shared_ptr<const TextModel> SourceOf(const ModelPtr& model) {
  if (auto text = std::dynamic_pointer_cast<const TextModel>(model)) return text;
  if (auto builtin = BuiltinModelText(model->info().name))
    return TextModel::LoadString(*builtin, model->info().name + ".toml");
  throw InputError("this model has no model file to derive the closed loop from");
}

}  // namespace

void AddDesignOptions(CLI::App* cmd, DesignArgs* a, bool inputs_required) {
  auto* inputs = cmd->add_option("--input", a->inputs, "control input the law may drive (repeat)");
  if (inputs_required) inputs->required();
  cmd->add_option("--measure", a->measured,
                  "states the law may use, comma-separated (default: all)");
  cmd->add_option("--terms", a->terms, "quadratic,cubic (default both)");
  auto* beta2 = cmd->add_option("--target-beta2", a->target_beta2,
                                "closed-loop beta2 to reach (pitchfork: beta2, "
                                "transcritical: beta1)");
  auto* amplitude = cmd->add_option("--target-amplitude", a->target_amplitude,
                                    "orbit amplitude of the normalising state to reach at --at");
  cmd->add_option("--at", a->at, "mu - mu_c of the target amplitude (e.g. -0.025)");
  beta2->excludes(amplitude);
  cmd->add_option("--weight", a->weights,
                  "weight of a gain in the norm, NAME=w (K_dCn_beta3=2 or dCn:beta^3=2)");
  cmd->add_option("--washout", a->washout, "washout filter constant d > 0");
  cmd->add_option("--normalise", a->normalise, "state with r_k = 1 (default: first)");
  cmd->add_option("--max-amplitude", a->max_amplitude,
                  "range check: the largest amplitude (max - min)/2 of the normalising state the "
                  "closed-loop orbits may have");
}

RangeCheckOptions MakeRangeCheckOptions(const DesignArgs& a, const ModelInfo& info) {
  RangeCheckOptions o;
  o.amplitude_state = a.normalise.empty() ? 0 : info.StateIndex(a.normalise);
  if (!a.max_amplitude.empty()) {
    o.max_amplitude = ParseOptionValue(a.max_amplitude, "--max-amplitude");
    if (!(o.max_amplitude > 0))
      throw InputError(fmt::format("--max-amplitude {}: must be positive", a.max_amplitude));
  }
  return o;
}

std::optional<RangeCheck> CheckRangeOf(const std::vector<Branch>& equilibria,
                                       const std::vector<CycleBranch>& cycles, double mu_c,
                                       const RangeCheckOptions& options) {
  const CycleBranch* from_hopf = nullptr;
  double nearest = std::numeric_limits<double>::infinity();
  for (const CycleBranch& c : cycles) {
    if (c.points.empty() || c.origin.rfind("HB", 0) != 0) continue;
    const double distance = std::abs(c.points.front().parameter - mu_c);
    if (distance < nearest) {
      nearest = distance;
      from_hopf = &c;
    }
  }
  if (from_hopf == nullptr || nearest > 1e-2 * std::max(1.0, std::abs(mu_c))) return std::nullopt;
  return CheckOrbitsOverRange(*from_hopf, equilibria, mu_c, options);
}

std::string FormatRangeChecks(const std::optional<RangeCheck>& open,
                              const std::optional<RangeCheck>& closed, bool local_passed) {
  std::string out;
  if (open) out += fmt::format("  range check, open loop:   {}\n", open->reason);
  if (closed) out += fmt::format("  range check, closed loop: {}\n", closed->reason);
  if (!local_passed) return out + "  verification FAILED at the design point\n";
  if (!closed)
    return out + "  verification passed at the design point only (no orbits over the range)\n";
  if (closed->passed)
    return out + "  verification passed: at the design point and over the range\n";
  return out + fmt::format(
                   "  verification passed at the design point only: over the range the law "
                   "does its job between {:.10g} and {:.10g}\n",
                   closed->mu_c, closed->verified_to);
}

DesignOptions MakeDesignOptions(const DesignArgs& a, const ModelInfo& info) {
  DesignOptions o;
  o.inputs = SplitList(a.inputs);
  o.measured = SplitList(a.measured);
  if (!a.terms.empty()) {
    o.terms.clear();
    for (const auto& t : SplitList(a.terms)) {
      const auto kind = TermKindFromString(t);
      if (!kind)
        throw InputError(fmt::format("--terms: '{}' is not one of linear, quadratic, cubic", t));
      o.terms.push_back(*kind);
    }
  }
  if (!a.target_beta2.empty()) {
    o.goal.kind = DesignGoalKind::kBeta2;
    o.goal.beta2 = ParseOptionValue(a.target_beta2, "--target-beta2");
  } else if (!a.target_amplitude.empty()) {
    o.goal.kind = DesignGoalKind::kAmplitude;
    o.goal.amplitude = ParseOptionValue(a.target_amplitude, "--target-amplitude");
    if (a.at.empty()) throw InputError("--target-amplitude needs --at (mu - mu_c)");
    o.goal.distance = ParseOptionValue(a.at, "--at");
  } else {
    throw InputError("give the goal: --target-beta2 X, or --target-amplitude A --at DMU");
  }
  for (const auto& text : a.weights) {
    const size_t eq = text.rfind('=');
    if (eq == std::string::npos) throw InputError("--weight expects NAME=w, got '" + text + "'");
    o.weights.emplace_back(text.substr(0, eq), ParseOptionValue(text.substr(eq + 1), "--weight"));
  }
  if (!a.washout.empty()) o.washout = ParseOptionValue(a.washout, "--washout");
  o.normalise_component = a.normalise.empty() ? 0 : info.StateIndex(a.normalise);
  std::string why;
  if (!o.IsValid(&why)) throw InputError("design: " + why);
  return o;
}

std::string ClosedLoopFileAt(const ModelPtr& model, const DesignedLaw& law,
                             const OperatingPoint& at) {
  const ModelInfo& info = model->info();
  ModelSource source = SourceOf(model)->source();
  for (int i = 0; i < info.parameter_count(); ++i) source.info.parameters[i].value = at.p[i];
  for (int i = 0; i < info.state_count(); ++i) source.info.states[i].value = at.x[i];
  ClosedLoopFile file;
  file.open_loop = &source;
  file.law = law.law;
  file.washout_states = law.washout_states;
  file.washout_d = law.washout_d;
  file.comment = fmt::format(
      "Closed loop written by `bifctl design`: {} with purely nonlinear feedback\n"
      "designed at the {} {} = {:.12g} for {} = {:.10g} (open loop {:.10g}).\n{}",
      info.name, law.point, law.parameter_name, law.mu_c, law.coefficient, law.target,
      law.open_loop, LawText(law));
  return WriteClosedLoopToml(file);
}

std::string ClosedLoopFileFor(const ModelPtr& model, const HopfDesign& d) {
  return ClosedLoopFileAt(model, Describe(d), d.open_loop.point);
}

DesignVerification VerifyNearHopfPoint(const HopfDesign& d, const std::string& closed_loop) {
  const double span = 0.1 * std::max(0.1, std::abs(d.open_loop.mu_c));
  return VerifyDesign(d, closed_loop, d.open_loop.mu_c - span, d.open_loop.mu_c + span);
}

VerifiedDesign DesignAndVerify(const Setup& s, const OperatingPoint& guess, int parameter,
                               const DesignOptions& options) {
  VerifiedDesign v;
  v.design = DesignHopfControl(s.model, guess, parameter, options);
  if (v.design.status == DesignStatus::kUnreachable) return v;
  v.closed_loop_toml = ClosedLoopFileFor(s.model, v.design);
  v.verification = VerifyNearHopfPoint(v.design, v.closed_loop_toml);
  return v;
}

}  // namespace bifctl
