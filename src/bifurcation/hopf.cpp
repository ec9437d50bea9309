#include "bifctl/bifurcation/hopf.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

using Complex = std::complex<double>;

// Index of the eigenvalue with Im > 0 nearest to the imaginary axis.
int CriticalIndex(const Spectrum& s) {
  int best = -1;
  for (int k = 0; k < s.eigenvalues.size(); ++k) {
    if (s.eigenvalues[k].imag() <= 0) continue;
    if (best < 0 || std::abs(s.eigenvalues[k].real()) < std::abs(s.eigenvalues[best].real()))
      best = k;
  }
  return best;
}

}  // namespace

std::string ToString(HopfCriticality c) {
  switch (c) {
    case HopfCriticality::kSupercritical:
      return "supercritical";
    case HopfCriticality::kSubcritical:
      return "subcritical";
    case HopfCriticality::kDegenerate:
      return "degenerate";
  }
  return "";
}

std::string ToString(OrbitStability s) {
  switch (s) {
    case OrbitStability::kStable:
      return "stable";
    case OrbitStability::kUnstable:
      return "unstable";
    case OrbitStability::kUnknown:
      return "unknown";
  }
  return "";
}

std::complex<double> EigenvalueRate(const Model& model, const OperatingPoint& at,
                                    const Eigen::VectorXd& dp, const Eigen::VectorXcd& r,
                                    const Eigen::VectorXcd& l, double* scale) {
  const Eigen::MatrixXd J = StateJacobian(model, at);
  // f_p dp, then the equilibrium's motion dx = -J^-1 f_p dp.
  Direction d;
  d.p = dp.cast<Complex>();
  const Eigen::VectorXd fp = Derivative(model, at, d).real();
  const Eigen::VectorXd dx = J.partialPivLu().solve(-fp);
  const Eigen::MatrixXd dJ = JacobianDerivative(model, at, dx, dp);
  const Complex lr = (l.transpose() * r)(0, 0);
  if (scale) *scale = l.norm() * dJ.norm() * r.norm() / std::abs(lr);
  return (l.transpose() * dJ.cast<Complex>() * r)(0, 0) / lr;
}

OperatingPoint RefineHopfPoint(const Model& model, const OperatingPoint& guess, int parameter,
                               double tolerance) {
  OperatingPoint at = guess;
  NewtonOptions newton;
  newton.residual_tolerance = 1e-13;
  for (int it = 0; it < 30; ++it) {
    const EquilibriumResult eq = SolveEquilibrium(model, at, newton);
    if (!eq.converged()) throw NumericalError("Hopf refinement: " + eq.message);
    at = eq.point;
    const int k = CriticalIndex(eq.spectrum);
    if (k < 0)
      throw NumericalError(fmt::format("no complex eigenvalue pair at {} = {}: not a Hopf point",
                                       model.info().parameters[parameter].name, at.p[parameter]));
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(at.p.size());
    dp[parameter] = 1.0;
    const Complex rate = EigenvalueRate(model, at, dp, eq.spectrum.right.col(k),
                                        eq.spectrum.left.row(k).transpose());
    if (rate.real() == 0.0)
      throw NumericalError(
          "Hopf refinement: the eigenvalues do not cross the "
          "imaginary axis transversally");
    const double shift = -eq.spectrum.eigenvalues[k].real() / rate.real();
    at.p[parameter] += shift;
    if (std::abs(shift) <= tolerance * std::max(1.0, std::abs(at.p[parameter]))) {
      const EquilibriumResult final_eq = SolveEquilibrium(model, at, newton);
      if (final_eq.converged()) at = final_eq.point;
      return at;
    }
  }
  throw NumericalError("Hopf refinement did not converge in 30 iterations");
}

HopfCriticality HopfNormalForm::criticality() const {
  if (!(std::abs(beta2) > 1e-8 * beta2_scale)) return HopfCriticality::kDegenerate;
  return beta2 < 0 ? HopfCriticality::kSupercritical : HopfCriticality::kSubcritical;
}

bool HopfNormalForm::nearly_degenerate() const {
  return !degenerate() && std::abs(beta2) <= 1e-4 * beta2_scale;
}

bool HopfNormalForm::transversal() const {
  return std::abs(transversality) > 1e-10 * transversality_scale;
}

OrbitStability HopfNormalForm::orbit_stability() const {
  if (other_unstable_count > 0) return OrbitStability::kUnstable;
  if (other_neutral_count > 0) return OrbitStability::kUnknown;
  switch (criticality()) {
    case HopfCriticality::kSupercritical:
      return OrbitStability::kStable;
    case HopfCriticality::kSubcritical:
      return OrbitStability::kUnstable;
    case HopfCriticality::kDegenerate:
      break;
  }
  return OrbitStability::kUnknown;
}

bool HopfNormalForm::predicts_orbits() const {
  return !degenerate() && transversal() && other_neutral_count == 0 && std::isfinite(mu2) &&
         std::isfinite(tau2);
}

double HopfNormalForm::Epsilon(double mu) const {
  if (!predicts_orbits()) return std::nan("");
  const double e2 = (mu - mu_c) / mu2;
  return e2 >= 0 ? std::sqrt(e2) : std::nan("");
}

double HopfNormalForm::PredictedAmplitude(double mu, int state) const {
  return Epsilon(mu) * std::abs(r[state]);
}

double HopfNormalForm::PredictedPeriod(double mu) const {
  const double e = Epsilon(mu);
  return period() * (1.0 + tau2 * e * e);
}

std::string HopfNormalForm::Verdict() const {
  const std::string largest =
      other_unstable_count > 0
          ? fmt::format(" (largest real part {:.4g})", noncritical_eigenvalues[0].real())
          : "";
  const std::string others = fmt::format("{} other unstable eigenvalue{}{}", other_unstable_count,
                                         other_unstable_count == 1 ? "" : "s", largest);
  if (!transversal()) {
    return fmt::format(
        "degenerate: the eigenvalues touch the imaginary axis without crossing it (d Re(lambda)/d "
        "{} = 0 within rounding), so no family of orbits is predicted",
        parameter_name);
  }
  if (other_neutral_count > 0) {
    return fmt::format(
        "non-generic: {} other eigenvalue{} on the imaginary axis (a double Hopf point): beta2 "
        "does not decide the stability of the orbits",
        other_neutral_count, other_neutral_count == 1 ? " lies" : "s lie");
  }
  const std::string where =
      fmt::format("orbits exist for {} {} {:.12g}", parameter_name, side() > 0 ? ">" : "<", mu_c);
  std::string text;
  switch (criticality()) {
    case HopfCriticality::kDegenerate:
      return fmt::format(
          "degenerate: beta2 = 0 within rounding ({:.1e} of the size of its terms), a generalised "
          "Hopf (Bautin) point: the cubic terms cannot tell whether the orbits are stable{}",
          beta2_scale > 0 ? std::abs(beta2) / beta2_scale : 0.0,
          other_unstable_count > 0
              ? fmt::format("; they are unstable anyway: the equilibrium has {}", others)
              : "");
    case HopfCriticality::kSupercritical:
      text = other_unstable_count == 0
                 ? "supercritical (stable orbits, 'safe'); " + where
                 : fmt::format(
                       "supercritical in the centre manifold, but the orbits are unstable: the "
                       "equilibrium has {}; {}",
                       others, where);
      break;
    case HopfCriticality::kSubcritical:
      text = "subcritical (unstable orbits, 'dangerous'); " + where;
      if (other_unstable_count > 0) text += "; the equilibrium also has " + others;
      break;
  }
  if (nearly_degenerate()) {
    text += fmt::format(
        "; nearly degenerate: |beta2| is {:.1e} of the size of its terms, so the cubic normal "
        "form holds only very close to the Hopf point",
        std::abs(beta2) / beta2_scale);
  }
  return text;
}

std::string HopfNormalForm::ShortVerdict() const {
  if (!transversal()) return "not transversal";
  if (other_neutral_count > 0) return "non-generic";
  const std::string kind = ToString(criticality());
  if (criticality() == HopfCriticality::kSupercritical && other_unstable_count > 0)
    return kind + ", orbits unstable";
  return kind;
}

HopfNormalForm ComputeHopfNormalForm(const Model& model, const OperatingPoint& guess, int parameter,
                                     const HopfOptions& options) {
  const int n = static_cast<int>(guess.x.size());
  if (options.normalise_component < 0 || options.normalise_component >= n)
    throw InputError(
        fmt::format("normalising component {} out of range", options.normalise_component));
  HopfNormalForm h;
  h.parameter = parameter;
  h.parameter_name = model.info().parameters[parameter].name;
  h.point =
      options.refine ? RefineHopfPoint(model, guess, parameter, options.refine_tolerance) : guess;
  h.refined_shift = h.point.p[parameter] - guess.p[parameter];
  h.mu_c = h.point.p[parameter];
  const OperatingPoint& at = h.point;
  const Eigen::MatrixXd J = StateJacobian(model, at);
  const Spectrum s = ComputeSpectrum(J);
  const int k = CriticalIndex(s);
  if (k < 0) throw NumericalError("no complex eigenvalue pair: not a Hopf point");
  h.omega = s.eigenvalues[k].imag();
  const Complex critical = s.eigenvalues[k];
  const double close = 1e-6 * std::max(1.0, h.omega);
  // Noncritical: all but the pair +-i omega (sorted by decreasing real part).
  std::vector<Complex> others;
  int repeats = 0;
  for (int j = 0; j < n; ++j) {
    if (j == k) continue;
    if (std::abs(s.eigenvalues[j] - std::conj(critical)) < 1e-8 * std::max(1.0, h.omega)) continue;
    if (std::abs(s.eigenvalues[j] - critical) < close) ++repeats;
    others.push_back(s.eigenvalues[j]);
  }
  h.noncritical_eigenvalues = Eigen::Map<Eigen::VectorXcd>(others.data(), others.size());
  const std::string where = fmt::format("at {} = {:.12g}", h.parameter_name, h.mu_c);
  if (repeats > 0) {
    throw NumericalError(fmt::format(
        "non-generic Hopf point {}: the critical pair +-i {:.8g} is repeated ({} pairs on the "
        "axis, e.g. by symmetry); the normal form of a simple Hopf point does not apply",
        where, h.omega, repeats + 1));
  }
  // Next to a double zero (a Bogdanov-Takens point) the pair's eigenvectors
  // become parallel: the eigenvalue's condition number |l| |r| / |l r|
  // grows like 1/omega and every coefficient with it.
  const double condition = s.left.row(k).norm() * s.right.col(k).norm() /
                           std::abs((s.left.row(k) * s.right.col(k))(0, 0));
  if (!(condition < 1e8)) {
    throw NumericalError(fmt::format(
        "the critical pair +-i {:.3g} {} is ill-conditioned (condition number {:.1e}): a "
        "double zero eigenvalue (a Bogdanov-Takens point) is near, where the normal form of a "
        "simple Hopf point does not apply",
        h.omega, where, condition));
  }
  // The real parts count as zero within the spectrum's own tolerance.
  const double zero = 1e-9 * s.scale;
  for (const Complex& v : others) {
    if (v.real() > zero) {
      ++h.other_unstable_count;
    } else if (v.real() >= -zero) {
      if (std::abs(v.imag()) <= close) {
        throw NumericalError(fmt::format(
            "non-generic Hopf point {}: a zero eigenvalue beside the pair +-i {:.8g} (a zero-Hopf "
            "point), where the coefficients of a simple Hopf point do not exist",
            where, h.omega));
      }
      if (v.imag() > 0) ++h.other_neutral_count;
    }
    if (std::abs(v - Complex(0, 2 * h.omega)) <= close) {
      throw NumericalError(
          fmt::format("non-generic Hopf point {}: 2 i omega = {:.8g}i is an eigenvalue too (a 1:2 "
                      "resonance), where the cubic coefficient does not exist",
                      where, 2 * h.omega));
    }
  }

  // r_k = 1 on the requested state, or on the largest component of r when
  // r has none there.
  h.requested_component = options.normalise_component;
  int component = options.normalise_component;
  if (std::abs(s.right(component, k)) < 1e-12 * s.right.col(k).norm())
    s.right.col(k).cwiseAbs().maxCoeff(&component);
  h.normalise_component = component;
  const Complex rk = s.right(component, k);
  h.r = s.right.col(k) / rk;
  h.l = s.left.row(k).transpose() * rk;  // keeps l r = 1

  Eigen::VectorXd dp = Eigen::VectorXd::Zero(at.p.size());
  dp[parameter] = 1.0;
  const Complex rate = EigenvalueRate(model, at, dp, h.r, h.l, &h.transversality_scale);
  h.transversality = rate.real();
  h.frequency_rate = rate.imag();

  const Eigen::VectorXcd rbar = h.r.conjugate();
  const Eigen::MatrixXcd L0 = J.cast<Complex>();
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(n, n);
  const Eigen::VectorXcd q_rrbar = Q0(model, at, h.r, rbar);
  const Eigen::VectorXcd q_rr = Q0(model, at, h.r, h.r);
  h.a = -0.5 * L0.partialPivLu().solve(q_rrbar);
  h.b = -0.5 * (L0 - Complex(0, 2 * h.omega) * I).partialPivLu().solve(q_rr);
  auto lv = [&](const Eigen::VectorXcd& v) { return (h.l.transpose() * v)(0, 0); };
  const Complex term_a = 2.0 * lv(Q0(model, at, h.r, h.a));
  const Complex term_b = lv(Q0(model, at, rbar, h.b));
  const Complex term_c = 0.75 * lv(C0(model, at, h.r, h.r, rbar));
  h.c1 = term_a + term_b + term_c;
  h.beta2 = 2.0 * h.c1.real();
  h.beta2_scale = 2.0 * (std::abs(term_a) + std::abs(term_b) + std::abs(term_c));
  if (h.transversal()) {
    h.mu2 = -h.beta2 / (2.0 * h.transversality);
    h.tau2 = -(h.c1.imag() + h.mu2 * h.frequency_rate) / h.omega;
  } else {
    // No family of orbits: mu2 and tau2 do not exist.
    h.mu2 = 0.0;
    h.tau2 = 0.0;
  }

  // Kuznetsov: |q| = 1, <p, q> = conj(p)^T q = 1, A^T p = -i omega p.
  const Eigen::VectorXcd q = h.r / h.r.norm();
  const Complex lq = lv(q);
  const Eigen::VectorXcd p = h.l.conjugate() * std::conj(1.0 / lq);
  auto B = [&](const Eigen::VectorXcd& x, const Eigen::VectorXcd& y) {
    return Eigen::VectorXcd(2.0 * Q0(model, at, x, y));
  };
  const Eigen::VectorXcd qbar = q.conjugate();
  const Eigen::VectorXcd bracket =
      6.0 * C0(model, at, q, q, qbar) +
      B(qbar, (Complex(0, 2 * h.omega) * I - L0).partialPivLu().solve(B(q, q))) -
      2.0 * B(q, L0.partialPivLu().solve(B(q, qbar)));
  const Complex c1_kuznetsov = 0.5 * p.dot(bracket);  // dot conjugates p
  h.l1 = c1_kuznetsov.real() / h.omega;
  return h;
}

}  // namespace bifctl
