#include "bifctl/io/cycle_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bifctl {

namespace {

std::string StabilityWord(Stability s) {
  return s == Stability::kStable ? "yes" : s == Stability::kNeutral ? "neutral" : "no";
}

}  // namespace

std::string FormatNontrivialMultipliers(const FloquetMultipliers& m) {
  std::string out;
  for (int k = 0; k < m.values.size(); ++k) {
    if (k == m.trivial) continue;
    const auto z = m.values[k];
    if (!out.empty()) out += ", ";
    if (std::abs(z.imag()) > 1e-12 * std::max(1.0, std::abs(z))) {
      out += fmt::format("{:.6g}{:+.6g}i", z.real(), z.imag());
    } else {
      out += fmt::format("{:.6g}", z.real());
    }
  }
  return out;
}

std::string FormatCycleBranch(const ModelInfo& info, const CycleBranch& branch, int every) {
  const int total = static_cast<int>(branch.points.size());
  if (every <= 0) every = std::max(1, total / 30);
  std::string out = fmt::format("Periodic orbits in {} from {}: {} points; {}\n",
                                branch.parameter_name, branch.origin, total, branch.message);
  const int n = info.state_count();
  const int shown = std::min(n, 5);
  out +=
      fmt::format("  {:>5} {:<5} {:>14} {:>12}", "index", "type", branch.parameter_name, "period");
  for (int k = 0; k < shown; ++k)
    out += fmt::format(" {:>11}", ("A_" + info.states[k].name).substr(0, 11));
  out += fmt::format(" {:>8}  {}\n", "stable", "max |multiplier|");
  for (int i = 0; i < total; ++i) {
    const CyclePoint& p = branch.points[i];
    const bool special = p.type != CyclePointType::kRegular;
    if (!special && i % every != 0) continue;
    double largest = 0.0;
    const Eigen::VectorXcd mu = p.multipliers.Nontrivial();
    for (int k = 0; k < mu.size(); ++k) largest = std::max(largest, std::abs(mu[k]));
    out += fmt::format("  {:>5} {:<5} {:>14.10g} {:>12.8g}", i, ToString(p.type), p.parameter,
                       p.period());
    for (int k = 0; k < shown; ++k) out += fmt::format(" {:>11.5g}", p.Amplitude(k));
    out += fmt::format(" {:>8}  {:.6g}\n", StabilityWord(p.multipliers.stability), largest);
  }
  if (branch.special.empty()) {
    out += "  no cycle bifurcations on this branch\n";
  } else {
    out += "  special points:\n";
    for (int i : branch.special) {
      const CyclePoint& p = branch.points[i];
      out += fmt::format("    {:<4} {} = {:.10g}  period {:.10g}  multipliers {}\n",
                         ToString(p.type), branch.parameter_name, p.parameter, p.period(),
                         FormatNontrivialMultipliers(p.multipliers));
      if (p.fold_of_cycles)
        out += fmt::format("         normal form: b = {:.8g}: {}\n", p.fold_of_cycles->b,
                           p.fold_of_cycles->Verdict());
      if (p.period_doubling)
        out +=
            fmt::format("         normal form: c = {:.8g}, a = {:.6g}: {}\n", p.period_doubling->c,
                        p.period_doubling->a, p.period_doubling->Verdict());
      if (p.neimark_sacker)
        out += fmt::format("         normal form: d = {:.8g} {:+.8g}i, a = {:.6g}: {}\n",
                           p.neimark_sacker->d.real(), p.neimark_sacker->d.imag(),
                           p.neimark_sacker->a, p.neimark_sacker->Verdict());
    }
  }
  for (const std::string& w : branch.warnings) out += "  warning: " + w + "\n";
  return out;
}

}  // namespace bifctl
