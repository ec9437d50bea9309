#include "bifctl/io/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bifctl {

namespace {

std::string Angle(const Symbol& s, double value) {
  if (s.unit == "rad") return fmt::format(" ({:.4g} deg)", value * 180.0 / M_PI);
  return "";
}

std::string ComplexVector(const std::vector<Symbol>& names, const Eigen::VectorXcd& v) {
  std::string out;
  for (int i = 0; i < v.size(); ++i)
    out += fmt::format("{}{} {}", i ? ", " : "", names[i].name, FormatComplex(v[i], 5));
  return out;
}

std::string RealVector(const std::vector<Symbol>& names, const Eigen::VectorXd& v) {
  std::string out;
  for (int i = 0; i < v.size(); ++i)
    out += fmt::format("{}{} {:.6g}", i ? ", " : "", names[i].name, v[i]);
  return out;
}

std::string EigenvalueList(const Eigen::VectorXcd& v) {
  std::string out;
  for (int i = 0; i < v.size(); ++i) {
    if (v[i].imag() < 0 && i > 0 &&
        std::abs(v[i] - std::conj(v[i - 1])) < 1e-12 * std::abs(v[i]) + 1e-300)
      continue;  // shown with its conjugate as +-
    if (!out.empty()) out += ", ";
    if (v[i].imag() > 0) {
      out += fmt::format("{:.6g} +- {:.6g}i", v[i].real(), v[i].imag());
    } else {
      out += FormatComplex(v[i]);
    }
  }
  return out;
}

}  // namespace

std::string FormatComplex(std::complex<double> z, int digits) {
  if (z.imag() == 0.0) return fmt::format("{:.{}g}", z.real(), digits);
  return fmt::format("{:.{}g}{}{:.{}g}i", z.real(), digits, z.imag() < 0 ? "-" : "+",
                     std::abs(z.imag()), digits);
}

std::string FormatModel(const Model& model) {
  const ModelInfo& info = model.info();
  std::string out = fmt::format("Model {} ({})\n", info.name, info.source);
  if (!info.description.empty()) out += "  " + info.description + "\n";
  out += fmt::format("\nStates ({}):\n", info.state_count());
  for (const auto& s : info.states)
    out +=
        fmt::format("  {:<12} {:<10} initial {:<10g} {}\n", s.name, s.unit, s.value, s.description);
  out += fmt::format("\nParameters ({}):\n", info.parameter_count());
  for (const auto& s : info.parameters)
    out += fmt::format("  {:<12} {:<12g} {:<10} {}\n", s.name, s.value, s.unit, s.description);
  if (!info.inputs.empty()) {
    out += fmt::format("\nInputs ({}):\n", info.input_count());
    for (const auto& s : info.inputs)
      out += fmt::format("  {:<12} {:<10} {}\n", s.name, s.unit, s.description);
  }
  if (!info.outputs.empty()) {
    out += fmt::format("\nOutputs ({}):\n", info.outputs.size());
    for (const auto& s : info.outputs)
      out += fmt::format("  {:<12} {:<10} {}\n", s.name, s.unit, s.description);
  }
  const auto equations = model.EquationText();
  if (!equations.empty()) {
    out += "\nEquations:\n";
    for (const auto& e : equations) out += "  " + e + "\n";
  }
  return out;
}

std::string FormatEquilibrium(const ModelInfo& info, const EquilibriumResult& e) {
  std::string out =
      fmt::format("Equilibrium: {} after {} Newton iterations, residual {:.3e}\n",
                  e.converged() ? "converged" : "NOT converged", e.iterations, e.residual);
  if (!e.message.empty()) out += "  " + e.message + "\n";
  for (int i = 0; i < e.point.x.size(); ++i)
    out += fmt::format("  {:<12} {:>16.10g} {}{}\n", info.states[i].name, e.point.x[i],
                       info.states[i].unit, Angle(info.states[i], e.point.x[i]));
  out += "Eigenvalues:\n";
  for (int i = 0; i < e.spectrum.eigenvalues.size(); ++i)
    out += fmt::format("  {}\n", FormatComplex(e.spectrum.eigenvalues[i], 8));
  out += fmt::format("Stability: {} ({} eigenvalue{} with positive real part)\n",
                     ToString(e.spectrum.stability), e.spectrum.unstable_count,
                     e.spectrum.unstable_count == 1 ? "" : "s");
  return out;
}

std::string FormatBranch(const ModelInfo& info, const Branch& branch, int every) {
  const int total = static_cast<int>(branch.points.size());
  if (every <= 0) every = std::max(1, total / 30);
  std::string out = fmt::format("Equilibrium branch in {}: {} points; {}\n", branch.parameter_name,
                                total, branch.message);
  out += fmt::format("  {:>5} {:<5} {:>14}", "index", "type", branch.parameter_name);
  const int n = info.state_count();
  const int shown_states = std::min(n, 6);
  for (int k = 0; k < shown_states; ++k)
    out += fmt::format(" {:>11}", info.states[k].name.substr(0, 11));
  out += fmt::format(" {:>8}  {}\n", "stable", "leading eigenvalue");
  for (int i = 0; i < total; ++i) {
    const BranchPoint& p = branch.points[i];
    const bool special = p.type != PointType::kRegular;
    if (!special && i % every != 0) continue;
    out += fmt::format("  {:>5} {:<5} {:>14.10g}", i, ToString(p.type), p.parameter);
    for (int k = 0; k < shown_states; ++k) out += fmt::format(" {:>11.4g}", p.x[k]);
    out += fmt::format(" {:>8}  {}\n",
                       p.stability == Stability::kStable    ? "yes"
                       : p.stability == Stability::kNeutral ? "neutral"
                                                            : "no",
                       FormatComplex(p.eigenvalues[0], 5));
  }
  for (const std::string& w : branch.warnings) out += "  warning: " + w + "\n";
  return out;
}

std::string FormatHopf(const ModelInfo& info, const HopfNormalForm& h, const std::string& label) {
  const Symbol& par = info.parameters[h.parameter];
  std::string out = fmt::format("Hopf point {}: {} = {:.12g}{}\n", label, h.parameter_name, h.mu_c,
                                Angle(par, h.mu_c));
  auto row = [&](const std::string& name, const std::string& value, const std::string& note = "") {
    out += fmt::format("  {:<26} {}{}\n", name, value, note.empty() ? "" : "   " + note);
  };
  row("equilibrium", RealVector(info.states, h.point.x));
  row("omega", fmt::format("{:.10g}", h.omega),
      fmt::format("(period 2 pi/omega = {:.8g})", h.period()));
  row(fmt::format("d Re(lambda)/d {}", h.parameter_name), fmt::format("{:.10g}", h.transversality),
      "transversality alpha'(mu_c)");
  row(fmt::format("d Im(lambda)/d {}", h.parameter_name), fmt::format("{:.10g}", h.frequency_rate));
  row("noncritical eigenvalues", EigenvalueList(h.noncritical_eigenvalues));
  row(fmt::format("r (r_{} = 1)", info.states[h.normalise_component].name),
      ComplexVector(info.states, h.r),
      h.normalise_component == h.requested_component
          ? ""
          : fmt::format("(r has no component in {}: normalised on {}, its largest)",
                        info.states[h.requested_component].name,
                        info.states[h.normalise_component].name));
  row("l (l r = 1)", ComplexVector(info.states, h.l));
  row("c1", FormatComplex(h.c1, 8), "z' = (lambda + c1 |z|^2) z, x = Re(z r)");
  const std::string zero = h.degenerate() ? " (0 within rounding)" : "";
  row("beta2", fmt::format("{:.10g}{}", h.beta2, zero),
      "2 Re{2 lQ0(r,a) + lQ0(conj r,b) + 3/4 lC0(r,r,conj r)}");
  row("l1 (Kuznetsov)", fmt::format("{:.10g}{}", h.l1, zero), "|q| = 1, <p,q> = 1");
  if (h.predicts_orbits()) {
    row("mu2", fmt::format("{:.10g}", h.mu2),
        fmt::format("{} - {:.6g} = mu2 eps^2", h.parameter_name, h.mu_c));
    row("tau2", fmt::format("{:.10g}", h.tau2), "T = (2 pi/omega)(1 + tau2 eps^2)");
  }
  row("verdict", h.Verdict());
  if (!h.predicts_orbits() || h.nearly_degenerate()) {
    out += h.nearly_degenerate()
               ? "  predicted orbits: not shown (nearly degenerate: the leading order holds only "
                 "very close to the Hopf point)\n"
               : "  predicted orbits: none (the leading-order normal form does not apply here)\n";
    return out;
  }
  out += "  predicted orbits (normal form, leading order):\n";
  out += fmt::format("    {:>14} {:>10}", h.parameter_name, "period");
  for (const auto& s : info.states) out += fmt::format(" {:>10}", "amp " + s.name.substr(0, 6));
  out += "\n";
  for (double d : {0.001, 0.005, 0.01, 0.02}) {
    const double mu = h.mu_c + h.side() * d * std::max(1.0, std::abs(h.mu_c));
    out += fmt::format("    {:>14.8g} {:>10.6g}", mu, h.PredictedPeriod(mu));
    for (int k = 0; k < static_cast<int>(info.states.size()); ++k)
      out += fmt::format(" {:>10.4g}", h.PredictedAmplitude(mu, k));
    out += "\n";
  }
  return out;
}

std::string FormatFold(const ModelInfo& info, const FoldNormalForm& f, const std::string& label) {
  std::string out = fmt::format("Fold {}: {} = {:.12g}\n", label, f.parameter_name, f.mu_c);
  out += fmt::format("  {:<26} {}\n", "equilibrium", RealVector(info.states, f.point.x));
  out += fmt::format("  {:<26} {}\n",
                     fmt::format("r (r_{} = 1)", info.states[f.vectors.normalise_component].name),
                     RealVector(info.states, f.vectors.r));
  out += fmt::format("  {:<26} {:.10g}\n", "l Q0(r,r)", f.l_q0_rr);
  out += fmt::format("  {:<26} {:.10g}\n", "l f_mu", f.l_f_mu);
  out += fmt::format("  {:<26} {:.10g}   {} - mu_c = curvature eps^2\n", "curvature", f.curvature(),
                     f.parameter_name);
  return out;
}

std::string FormatBranchPoint(const ModelInfo& info, const BranchPointNormalForm& b,
                              const std::string& label) {
  std::string out = fmt::format("Branch point {}: {} = {:.12g} ({})\n", label, b.parameter_name,
                                b.mu_c, ToString(b.kind));
  out += fmt::format("  {:<26} {}\n", "equilibrium", RealVector(info.states, b.point.x));
  out += fmt::format("  {:<26} {}\n",
                     fmt::format("r (r_{} = 1)", info.states[b.vectors.normalise_component].name),
                     RealVector(info.states, b.vectors.r));
  out += fmt::format("  {:<26} {:.10g}\n", "alpha'(mu_c)", b.transversality);
  out += fmt::format("  {:<26} {:.10g}   mu1 = {:.10g}\n", "beta1 = l Q0(r,r)", b.beta1, b.mu1);
  if (b.kind == BranchPointKind::kPitchfork)
    out += fmt::format("  {:<26} {:.10g}   mu2 = {:.10g}\n", "beta2", b.beta2, b.mu2);
  return out;
}

std::string FormatSensitivity(const HopfNormalForm& h, const std::vector<HopfSensitivity>& rows) {
  std::string out = fmt::format(
      "Sensitivity of the Hopf point at {} = {:.8g} (beta2 = {:.6g}) to each "
      "parameter:\n",
      h.parameter_name, h.mu_c, h.beta2);
  out += fmt::format("  {:<12} {:>12} {:>14} {:>14} {:>14}\n", "parameter", "value", "d mu_c/dp",
                     "d beta2/dp", "d2 beta2/dp2");
  // Undefined entries (no transversal crossing, or beta2 not computable
  // next to the point) are said, not printed as NaN.
  auto cell = [](double v, int digits) {
    return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string("undefined");
  };
  for (const auto& r : rows)
    out += fmt::format("  {:<12} {:>12} {:>14} {:>14} {:>14}\n", r.parameter, cell(r.value, 6),
                       cell(r.dmu_c, 6), cell(r.dbeta2, 6), cell(r.d2beta2, 3));
  out +=
      "  (d mu_c/dp exact; d beta2/dp from Richardson central differences "
      "of the exact beta2)\n";
  return out;
}

}  // namespace bifctl
