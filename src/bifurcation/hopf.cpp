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

std::complex<double> EigenvalueRate(const Model& model, const OperatingPoint& at,
                                    const Eigen::VectorXd& dp, const Eigen::VectorXcd& r,
                                    const Eigen::VectorXcd& l) {
  const Eigen::MatrixXd J = StateJacobian(model, at);
  // f_p dp, then the equilibrium's motion dx = -J^-1 f_p dp.
  Direction d;
  d.p = dp.cast<Complex>();
  const Eigen::VectorXd fp = Derivative(model, at, d).real();
  const Eigen::VectorXd dx = J.partialPivLu().solve(-fp);
  const Eigen::MatrixXd dJ = JacobianDerivative(model, at, dx, dp);
  return (l.transpose() * dJ.cast<Complex>() * r)(0, 0) / (l.transpose() * r)(0, 0);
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

double HopfNormalForm::Epsilon(double mu) const {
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
  const std::string kind = supercritical() ? "supercritical (stable orbits, 'safe')"
                                           : "subcritical (unstable orbits, 'dangerous')";
  return fmt::format("{}; orbits exist for {} {} {}", kind, parameter_name, side() > 0 ? ">" : "<",
                     mu_c);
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
  // Noncritical: all but the pair +-i omega.
  std::vector<Complex> others;
  for (int j = 0; j < n; ++j) {
    if (j == k) continue;
    if (std::abs(s.eigenvalues[j] - std::conj(s.eigenvalues[k])) < 1e-8 * std::max(1.0, h.omega))
      continue;
    others.push_back(s.eigenvalues[j]);
  }
  h.noncritical_eigenvalues = Eigen::Map<Eigen::VectorXcd>(others.data(), others.size());

  h.normalise_component = options.normalise_component;
  const Complex rk = s.right(options.normalise_component, k);
  if (std::abs(rk) < 1e-12 * s.right.col(k).norm()) {
    throw NumericalError(
        fmt::format("the critical eigenvector has no component in '{}': choose another "
                    "normalising state",
                    model.info().states[options.normalise_component].name));
  }
  h.r = s.right.col(k) / rk;
  h.l = s.left.row(k).transpose() * rk;  // keeps l r = 1

  Eigen::VectorXd dp = Eigen::VectorXd::Zero(at.p.size());
  dp[parameter] = 1.0;
  const Complex rate = EigenvalueRate(model, at, dp, h.r, h.l);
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
  h.c1 = 2.0 * lv(Q0(model, at, h.r, h.a)) + lv(Q0(model, at, rbar, h.b)) +
         0.75 * lv(C0(model, at, h.r, h.r, rbar));
  h.beta2 = 2.0 * h.c1.real();
  h.mu2 = -h.beta2 / (2.0 * h.transversality);
  h.tau2 = -(h.c1.imag() + h.mu2 * h.frequency_rate) / h.omega;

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
