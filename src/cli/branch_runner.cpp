#include "bifctl/cli/branch_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/progress.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/degenerate_hopf.hpp"

namespace bifctl {

using nlohmann::json;

Branch ContinueWithProgress(ModelPtr model, const OperatingPoint& start, int parameter,
                            const ContinuationOptions& options, std::ostream* progress,
                            std::optional<Eigen::VectorXd> initial_tangent) {
  if (progress == nullptr)
    return Continue(std::move(model), start, parameter, options, std::move(initial_tangent));
  // Per mille of the work: the share of the parameter range covered, or of
  // the step budget when the branch turns back (folds) or stays put.
  constexpr int64_t kUnits = 1000;
  ProgressBar bar(*progress, "continuation", kUnits, true);
  Continuation run(std::move(model), start, parameter, options, std::move(initial_tangent));
  const double from = start.p[parameter];
  const double range =
      options.direction > 0 ? options.parameter_max - from : from - options.parameter_min;
  int64_t done = 0;
  while (!run.done()) {
    run.Step();
    const Branch& branch = run.branch();
    double fraction = static_cast<double>(branch.points.size()) / options.max_steps;
    if (std::isfinite(range) && range > 0 && !branch.points.empty())
      fraction = std::max(fraction, std::abs(branch.points.back().parameter - from) / range);
    done = std::max(done, static_cast<int64_t>(std::min(1.0, fraction) * kUnits));
    bar.Update(done);
  }
  bar.Finish();
  return run.TakeBranch();
}

std::vector<Branch> ComputeBranches(const Setup& s, const BranchArgs& b, int parameter,
                                    double* from_out, std::ostream* progress) {
  OperatingPoint start = s.at;
  const double from = b.From(start.p[parameter]);
  const double to = ParseOptionValue(b.to, "--to");
  start.p[parameter] = from;
  *from_out = from;
  const ContinuationOptions options = MakeContinuationOptions(b, from, to);
  std::vector<Branch> branches;
  branches.push_back(ContinueWithProgress(s.model, start, parameter, options, progress));
  if (!b.switch_branches) return branches;
  const Branch& main = branches.front();
  // The branches share the budget: each the part the earlier ones left.
  const double point_bytes = BranchPointBytes(static_cast<int>(start.x.size()));
  double held = static_cast<double>(main.points.size()) * point_bytes;
  for (int index : std::vector<int>(main.special)) {
    if (main.points[index].type != PointType::kBranchPoint) continue;
    const Eigen::VectorXd t = BranchSwitchTangent(*s.model, main, index);
    const OperatingPoint bp = main.At(index);
    const int n = static_cast<int>(bp.x.size());
    for (int sign : {+1, -1}) {
      // Start a little off the branch point, along the new tangent.
      OperatingPoint off = bp;
      const double h = 10 * options.initial_step;
      off.x += sign * h * t.head(n);
      off.p[parameter] += sign * h * t[n];
      if (off.p[parameter] < options.parameter_min || off.p[parameter] > options.parameter_max)
        continue;
      ContinuationOptions share = options;
      share.max_memory = options.max_memory.Less(held);
      try {
        branches.push_back(ContinueWithProgress(s.model, off, parameter, share, progress,
                                                Eigen::VectorXd(sign * t)));
        held += static_cast<double>(branches.back().points.size()) * point_bytes;
      } catch (const NumericalError&) {
        // No equilibrium there: that half of the branch is absent.
      }
    }
  }
  return branches;
}

SpecialAnalysis AnalyseSpecialPoints(const Model& model, const Branch& branch, int normalise,
                                     bool full, int* hopf_count) {
  SpecialAnalysis a;
  const ModelInfo& info = model.info();
  int folds = 0, branch_points = 0;
  for (int index : branch.special) {
    const BranchPoint& p = branch.points[index];
    try {
      json j;
      std::string label;
      if (!p.located && p.type != PointType::kHopf) {
        // A branch point or fold known only by its bracket: its coefficients
        // would be those of a nearby regular point.
        label = fmt::format("{}{}", ToString(p.type),
                            p.type == PointType::kFold ? ++folds : ++branch_points);
        a.text += fmt::format("  {:<5} {}\n", label, p.note);
        j = {{"type", ToString(p.type)}, {"located", false}, {"note", p.note}};
      } else if (p.type == PointType::kHopf) {
        if (!p.located)
          a.text += fmt::format("  HB near {} = {:.12g}: {}\n", branch.parameter_name, p.parameter,
                                p.note);
        HopfOptions ho;
        ho.normalise_component = normalise;
        const HopfNormalForm h =
            ComputeHopfNormalForm(model, branch.At(index), branch.parameter, ho);
        // A point known only by its bracket: the refinement must stay in it
        // (else it found some other Hopf point, or none of this branch).
        const double slack = 1e-8 * std::max(1.0, std::abs(h.mu_c));
        if (!p.located && (h.mu_c < p.bracket_low - slack || h.mu_c > p.bracket_high + slack))
          throw NumericalError(
              fmt::format("the refinement converged to {} = {:.12g}, outside the bracket",
                          h.parameter_name, h.mu_c));
        label = fmt::format("HB{}", ++*hopf_count);
        a.text += full ? "\n" + FormatHopf(info, h, label)
                       : fmt::format(
                             "  {:<5} {} = {:.12g}  omega = {:.8g}  beta2 = "
                             "{:.8g}  ({})\n",
                             label, h.parameter_name, h.mu_c, h.omega, h.beta2, h.ShortVerdict());
        j = ToJson(info, h);
        a.text += DescribeDegenerateHopf(model, h, full, &j);
        a.hopf.push_back(h);
      } else if (p.type == PointType::kFold) {
        const FoldNormalForm f =
            ComputeFoldNormalForm(model, branch.At(index), branch.parameter, normalise);
        label = fmt::format("LP{}", ++folds);
        a.text += full ? "\n" + FormatFold(info, f, label)
                       : fmt::format(
                             "  {:<5} {} = {:.12g}  l Q0(r,r) = {:.8g}  l f_mu = "
                             "{:.8g}\n",
                             label, f.parameter_name, f.mu_c, f.l_q0_rr, f.l_f_mu);
        j = ToJson(info, f);
      } else if (p.type == PointType::kBranchPoint) {
        const BranchPointNormalForm b =
            ComputeBranchPointNormalForm(model, branch, index, normalise);
        label = fmt::format("BP{}", ++branch_points);
        std::string coefficients = fmt::format("beta1 = {:.8g}", b.beta1);
        if (b.kind == BranchPointKind::kPitchfork)
          coefficients += fmt::format(", beta2 = {:.8g}", b.beta2);
        a.text += full ? "\n" + FormatBranchPoint(info, b, label)
                       : fmt::format("  {:<5} {} = {:.12g}  {}  {}\n", label, b.parameter_name,
                                     b.mu_c, ToString(b.kind), coefficients);
        j = ToJson(info, b);
      } else {
        continue;
      }
      j["label"] = label;
      j["index"] = index;
      a.normal_forms.push_back(j);
    } catch (const NumericalError& e) {
      a.text += fmt::format("  {} at {} = {:.12g}: normal form not computed: {}\n",
                            ToString(p.type), branch.parameter_name, p.parameter, e.what());
    }
  }
  return a;
}

std::string DescribeDegenerateHopf(const Model& model, const HopfNormalForm& h, bool full,
                                   nlohmann::json* j) {
  std::string note;
  const std::optional<DegenerateHopfAnalysis> d = AnalyseDegenerateHopf(model, h, &note);
  if (!d) {
    if (note.empty()) return "";
    (*j)["degenerate"] = {{"note", note}};
    return fmt::format("  {}\n", note);
  }
  (*j)["degenerate"] = {{"l1", d->l1}, {"l2", d->l2}, {"verdict", d->verdict}};
  if (!full) return fmt::format("        degenerate: l2 = {:.8g}; {}\n", d->l2, d->verdict);
  return fmt::format(
      "  {:<26} {:.10g}   (generalised Hopf normal form, Kuznetsov 1999)\n"
      "  {:<26} {}\n",
      "l2 (second Lyapunov)", d->l2, "at fifth order", d->verdict);
}

}  // namespace bifctl
