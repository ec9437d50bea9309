#include "bifctl/cycles/cycle_normal_forms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bifctl/cycles/collocation.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/floquet.hpp"
#include "bifctl/linalg/all_finite.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string NeimarkSackerNormalForm::Verdict() const {
  if (degenerate()) return "degenerate (Re d = 0 within rounding)";
  return d.real() < 0 ? "supercritical (stable invariant torus)"
                      : "subcritical (unstable invariant torus)";
}

std::string FoldOfCyclesNormalForm::Verdict() const {
  if (degenerate()) return "degenerate (b = 0 within rounding: a cusp of cycles)";
  return b < 0 ? "the longer-period orbit attracts (b < 0)"
               : "the shorter-period orbit attracts (b > 0)";
}

std::string PeriodDoublingNormalForm::Verdict() const {
  if (degenerate()) return "degenerate (c = 0 within rounding)";
  return c < 0 ? "supercritical (stable period-2 orbit)" : "subcritical (unstable period-2 orbit)";
}

namespace {

// The orbit, f and f_x at every collocation point (interval j, Gauss point
// k at index j m + k), and the quadrature weights h_j w_k.
struct GaussData {
  int n = 0, ntst = 0, ncol = 0;
  CollocationScheme scheme;
  std::vector<Eigen::VectorXd> x, f;
  std::vector<Eigen::MatrixXd> fx;
  std::vector<double> weight;
  std::vector<double> time;  // scaled time s of each collocation point
  int size() const { return ntst * ncol; }
};

GaussData Sample(const Model& model, const OperatingPoint& at, const PeriodicOrbit& orbit) {
  GaussData g;
  g.n = orbit.dimension();
  g.ntst = orbit.ntst();
  g.ncol = orbit.ncol;
  g.scheme = CollocationScheme::Make(orbit.ncol);
  JacobianWorkspace workspace;
  OperatingPoint point = at;
  for (int j = 0; j < g.ntst; ++j) {
    const double h = orbit.mesh[j + 1] - orbit.mesh[j];
    for (int k = 0; k < g.ncol; ++k) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(g.n);
      for (int i = 0; i <= g.ncol; ++i) x += g.scheme.basis(k, i) * orbit.nodes.col(j * g.ncol + i);
      point.x = x;
      Eigen::VectorXd f(g.n);
      Eigen::MatrixXd fx(g.n, g.n);
      workspace.Evaluate(model, x.data(), point.p.data(), point.u.data(), -1, f.data(), fx.data());
      g.x.push_back(x);
      g.f.push_back(f);
      g.fx.push_back(fx);
      g.weight.push_back(h * g.scheme.gauss_weights[k]);
      g.time.push_back(orbit.mesh[j] + h * g.scheme.gauss_points[k]);
    }
  }
  return g;
}

// Values of a function given by node values at the collocation points.
std::vector<Eigen::VectorXd> AtGaussPoints(const GaussData& g, const Eigen::MatrixXd& nodes) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(g.size());
  for (int j = 0; j < g.ntst; ++j)
    for (int k = 0; k < g.ncol; ++k) {
      Eigen::VectorXd v = Eigen::VectorXd::Zero(g.n);
      for (int i = 0; i <= g.ncol; ++i) v += g.scheme.basis(k, i) * nodes.col(j * g.ncol + i);
      out.push_back(v);
    }
  return out;
}

// int_0^1 a.b ds by the Gauss rule.
double Integral(const GaussData& g, const std::vector<Eigen::VectorXd>& a,
                const std::vector<Eigen::VectorXd>& b) {
  double sum = 0.0;
  for (int p = 0; p < g.size(); ++p) sum += g.weight[p] * a[p].dot(b[p]);
  return sum;
}

// The collocation blocks of w' = T M_p w at the collocation points p (M =
// f_x; -f_x^T for the adjoint; a 2n x 2n real form of a complex equation),
// with one extra column T h `extra` (or zeros), factored.
void FactorLinear(const GaussData& g, double period, const std::vector<Eigen::MatrixXd>& M,
                  const std::vector<Eigen::VectorXd>* extra, CondensedSolver* solver) {
  const int n = static_cast<int>(M.front().rows()), m = g.ncol;
  *solver = CondensedSolver(n, g.ntst, m, 1);
  int offset[CollocationScheme::kMaxColumns + 1];
  for (int i = 0; i <= m; ++i) offset[i] = solver->BlockColumn(i);
  const int extra_column = solver->ExtraColumn();
  for (int j = 0; j < g.ntst; ++j) {
    auto block = solver->Block(j);
    block.setZero();
    for (int k = 0; k < m; ++k) {
      const int p = j * m + k;
      const double h = g.weight[p] / g.scheme.gauss_weights[k];
      for (int q = 0; q < n; ++q) {
        const int r = k * n + q;
        for (int i = 0; i <= m; ++i) {
          const double l = g.scheme.basis(k, i), dl = g.scheme.basis_derivative(k, i);
          for (int c = 0; c < n; ++c) block(r, offset[i] + c) = -h * period * l * M[p](q, c);
          block(r, offset[i] + q) += dl;
        }
        block(r, extra_column) = extra ? h * period * (*extra)[p][q] : 0.0;
      }
    }
  }
  if (!solver->Factor()) throw NumericalError("the variational equation of the orbit is singular");
}

std::vector<Eigen::MatrixXd> Jacobians(const GaussData& g, bool adjoint) {
  std::vector<Eigen::MatrixXd> M;
  M.reserve(g.size());
  for (const Eigen::MatrixXd& a : g.fx) M.push_back(adjoint ? Eigen::MatrixXd(-a.transpose()) : a);
  return M;
}

// The periodic solution h of h' - T A h + sigma T column = T r with
// int row.h = 0 (node values; `sigma` set, by solvability).
Eigen::MatrixXd BorderedPeriodicSolve(const GaussData& g, double period,
                                      const std::vector<Eigen::VectorXd>& column,
                                      const std::vector<Eigen::VectorXd>& phi,
                                      const std::vector<Eigen::VectorXd>& r, double* sigma) {
  const int n = g.n, N = g.ntst, m = g.ncol;
  CondensedSolver bordered;
  FactorLinear(g, period, Jacobians(g, false), &column, &bordered);
  Eigen::MatrixXd row = Eigen::MatrixXd::Zero(n, N * m + 1);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < m; ++k) {
      const int p = j * m + k;
      for (int i = 0; i <= m; ++i)
        row.col(j * m + i) += g.weight[p] * g.scheme.basis(k, i) * phi[p];
    }
  if (!bordered.SetBorders({row}, Eigen::MatrixXd::Zero(1, 1)))
    throw NumericalError("the bordered system for a second-order term is singular");
  Eigen::MatrixXd rhs(m * n, N);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < m; ++k) {
      const int p = j * m + k;
      const double h = g.weight[p] / g.scheme.gauss_weights[k];
      rhs.col(j).segment(k * n, n) = h * period * r[p];
    }
  Eigen::MatrixXd nodes;
  Eigen::VectorXd extra;
  if (!bordered.Solve(rhs, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(1), &nodes, &extra))
    throw NumericalError("a second-order term of the normal form is not finite");
  *sigma = extra[0];
  return nodes;
}

// The real eigenvector of the pencil (-E, F) for its real multiplier
// nearest `target`, continued over the period (node values).
Eigen::MatrixXd Eigenfunction(const CondensedSolver& solver, double target, const char* what) {
  const Eigen::MatrixXd& E = solver.monodromy_left();
  const Eigen::MatrixXd& F = solver.monodromy_right();
  const FloquetMultipliers m = ComputeFloquetMultipliers(E, F);
  int best = -1;
  for (int i = 0; i < m.values.size(); ++i)
    if (best < 0 || std::abs(m.values[i] - target) < std::abs(m.values[best] - target)) best = i;
  if (best < 0 || std::abs(m.values[best] - target) > 1e-3)
    throw NumericalError(fmt::format("no Floquet multiplier near {} ({})", target, what));
  const double mu = m.values[best].real();
  const Eigen::VectorXd x0 = FloquetVector(E, F, mu);
  return solver.HomogeneousSolution(x0, mu * x0);
}

// D2f[a, b] at x.
Eigen::VectorXd SecondDerivative(const Model& model, const OperatingPoint& at,
                                 const Eigen::VectorXd& x, const Eigen::VectorXd& a,
                                 const Eigen::VectorXd& b) {
  const int n = static_cast<int>(x.size());
  const int np = static_cast<int>(at.p.size()), nu = static_cast<int>(at.u.size());
  std::vector<Jet2> xj(n), pj(np), uj(nu), out(n);
  for (int i = 0; i < n; ++i) {
    xj[i] = Jet2(x[i]);
    xj[i][1] = a[i];
    xj[i][2] = b[i];
  }
  for (int i = 0; i < np; ++i) pj[i] = Jet2(at.p[i]);
  for (int i = 0; i < nu; ++i) uj[i] = Jet2(at.u[i]);
  model.Evaluate(xj.data(), pj.data(), uj.data(), out.data());
  Eigen::VectorXd d(n);
  for (int q = 0; q < n; ++q) d[q] = out[q][3];
  return d;
}

}  // namespace

FoldOfCyclesNormalForm ComputeFoldOfCyclesNormalForm(const Model& model, const OperatingPoint& at,
                                                     const PeriodicOrbit& orbit) {
  const GaussData g = Sample(model, at, orbit);
  const double T = orbit.period;

  // phi*: the periodic adjoint eigenfunction. A semisimple multiplier 1
  // (a second periodic solution of the variational equation) has no
  // Jordan chain and no normal form of this kind.
  CondensedSolver adjoint;
  FactorLinear(g, T, Jacobians(g, true), nullptr, &adjoint);
  const Eigen::MatrixXd pencil = adjoint.monodromy_left() + adjoint.monodromy_right();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(pencil, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  // Against the size of E and F, not of the pencil: in two dimensions a
  // semisimple multiplier 1 makes the whole pencil zero.
  const double size = std::max(adjoint.monodromy_left().norm(), adjoint.monodromy_right().norm());
  if (sv.size() >= 2 && !(sv[sv.size() - 2] > 1e-7 * size))
    throw NumericalError(
        "the multiplier 1 is semisimple (two periodic solutions of the variational equation): "
        "no Jordan chain, not a generic fold of cycles");
  // The eigenfunction of the trivial multiplier, exactly 1 (not the fold's
  // multiplier near it, whose eigenvector is sensitive next to a Jordan
  // block).
  const Eigen::VectorXd x0 = svd.matrixV().col(pencil.cols() - 1);
  std::vector<Eigen::VectorXd> phi = AtGaussPoints(g, adjoint.HomogeneousSolution(x0, x0));
  const double phi_norm = std::sqrt(T * Integral(g, phi, phi));
  const double f_norm = std::sqrt(T * Integral(g, g.f, g.f));

  // v' - T A v + sigma T phi* = T f, periodic, int f.v = 0; sigma = 0 at
  // an exact fold (int phi*.f = 0), by solvability.
  double sigma = 0.0;
  const std::vector<Eigen::VectorXd> v =
      AtGaussPoints(g, BorderedPeriodicSolve(g, T, phi, g.f, g.f, &sigma));
  FoldOfCyclesNormalForm nf;
  nf.fold_residual = std::abs(T * Integral(g, phi, g.f)) / (phi_norm * f_norm);
  const double phi_scale = T * Integral(g, phi, v);
  if (!(std::abs(phi_scale) > 1e-12 * phi_norm * std::sqrt(T * Integral(g, v, v))))
    throw NumericalError("the adjoint eigenfunction is orthogonal to the Jordan chain");

  double b = 0.0, scale = 0.0;
  for (int p = 0; p < g.size(); ++p) {
    OperatingPoint point = at;
    point.x = g.x[p];
    const Eigen::VectorXd bvv = SecondDerivative(model, point, g.x[p], v[p], v[p]);
    const Eigen::VectorXd av = g.fx[p] * v[p];
    b += g.weight[p] * phi[p].dot(0.5 * bvv + av);
    scale += g.weight[p] * phi[p].cwiseAbs().dot(0.5 * bvv.cwiseAbs() + av.cwiseAbs());
  }
  nf.b = T * b / phi_scale;
  nf.scale = T * scale / std::abs(phi_scale);
  if (!std::isfinite(nf.b) || !std::isfinite(nf.scale) || !std::isfinite(nf.fold_residual))
    throw NumericalError("the fold-of-cycles coefficient is not finite");
  return nf;
}

PeriodDoublingNormalForm ComputePeriodDoublingNormalForm(const Model& model,
                                                         const OperatingPoint& at,
                                                         const PeriodicOrbit& orbit) {
  const GaussData g = Sample(model, at, orbit);
  const double T = orbit.period;

  // v: the eigenfunction of the multiplier -1, int_0^T v.v dt = 1.
  CondensedSolver forward;
  FactorLinear(g, T, Jacobians(g, false), nullptr, &forward);
  Eigen::MatrixXd v_nodes = Eigenfunction(forward, -1.0, "not a period doubling");
  std::vector<Eigen::VectorXd> v = AtGaussPoints(g, v_nodes);
  const double v_norm = std::sqrt(T * Integral(g, v, v));
  v_nodes /= v_norm;
  for (auto& e : v) e /= v_norm;

  // The adjoint eigenfunctions phi* (multiplier 1) and v* (-1).
  CondensedSolver adjoint;
  FactorLinear(g, T, Jacobians(g, true), nullptr, &adjoint);
  std::vector<Eigen::VectorXd> phi =
      AtGaussPoints(g, Eigenfunction(adjoint, 1.0, "the adjoint of the trivial multiplier"));
  std::vector<Eigen::VectorXd> v_star =
      AtGaussPoints(g, Eigenfunction(adjoint, -1.0, "the adjoint of the multiplier -1"));
  const double phi_scale = T * Integral(g, phi, g.f);
  const double v_star_scale = T * Integral(g, v_star, v);
  if (!(std::abs(phi_scale) > 0) || !(std::abs(v_star_scale) > 0))
    throw NumericalError("an adjoint eigenfunction is orthogonal to its eigenfunction");
  for (auto& e : phi) e /= phi_scale;
  for (auto& e : v_star) e /= v_star_scale;

  // B(v, v) and a = (1/2) int phi*.B(v, v) dt.
  std::vector<Eigen::VectorXd> bvv(g.size());
  for (int p = 0; p < g.size(); ++p) {
    OperatingPoint point = at;
    point.x = g.x[p];
    bvv[p] = SecondDerivative(model, point, g.x[p], v[p], v[p]);
  }
  PeriodDoublingNormalForm nf;
  nf.a_check = 0.5 * T * Integral(g, phi, bvv);

  // h2' - T A h2 + sigma T f = T B(v, v), periodic, int phi*.h2 = 0;
  // sigma = 2 a by solvability.
  double sigma = 0.0;
  const std::vector<Eigen::VectorXd> h2 =
      AtGaussPoints(g, BorderedPeriodicSolve(g, T, g.f, phi, bvv, &sigma));
  nf.a = 0.5 * sigma;

  // c = (1/6) int v*.(C(v, v, v) + 3 B(v, h2) - 6 a A v) dt.
  double c = 0.0, scale = 0.0;
  for (int p = 0; p < g.size(); ++p) {
    OperatingPoint point = at;
    point.x = g.x[p];
    const Eigen::VectorXcd vc = v[p].cast<std::complex<double>>();
    const Eigen::VectorXd cvvv =
        Derivative(model, point, Direction::State(vc), Direction::State(vc), Direction::State(vc))
            .real();
    const Eigen::VectorXd bvh = SecondDerivative(model, point, g.x[p], v[p], h2[p]);
    const Eigen::VectorXd av = g.fx[p] * v[p];
    const Eigen::VectorXd sum = cvvv + 3.0 * bvh - 6.0 * nf.a * av;
    c += g.weight[p] * v_star[p].dot(sum);
    scale += g.weight[p] * v_star[p].cwiseAbs().dot(cvvv.cwiseAbs() + 3.0 * bvh.cwiseAbs() +
                                                    6.0 * std::abs(nf.a) * av.cwiseAbs());
  }
  nf.c = T * c / 6.0;
  nf.scale = T * scale / 6.0;
  if (!std::isfinite(nf.c) || !std::isfinite(nf.a) || !std::isfinite(nf.a_check))
    throw NumericalError("the period-doubling coefficients are not finite");
  return nf;
}

namespace {

using Complex = std::complex<double>;

// The complex eigenfunction of the pencil (-E, F) for its multiplier with
// Im > 0 nearest `target` (nearest the unit circle when target is 0),
// continued over the period, at the collocation points; *multiplier set.
std::vector<Eigen::VectorXcd> ComplexEigenfunction(const GaussData& g,
                                                   const CondensedSolver& solver, Complex target,
                                                   Complex* multiplier, const char* what) {
  const Eigen::MatrixXd& E = solver.monodromy_left();
  const Eigen::MatrixXd& F = solver.monodromy_right();
  const FloquetMultipliers m = ComputeFloquetMultipliers(E, F);
  int best = -1;
  auto distance = [&](Complex mu) {
    return target == Complex(0.0) ? std::abs(std::abs(mu) - 1.0) : std::abs(mu - target);
  };
  for (int i = 0; i < m.values.size(); ++i) {
    if (!(m.values[i].imag() > 1e-9)) continue;
    if (best < 0 || distance(m.values[i]) < distance(m.values[best])) best = i;
  }
  if (best < 0 || distance(m.values[best]) > 1e-3)
    throw NumericalError(
        fmt::format("no complex Floquet multiplier on the unit circle ({})", what));
  const Complex mu = m.values[best];
  const Eigen::MatrixXcd pencil = E.cast<Complex>() + mu * F.cast<Complex>();
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pencil, Eigen::ComputeFullV);
  const Eigen::VectorXcd x0 = svd.matrixV().col(pencil.cols() - 1);
  const Eigen::VectorXcd x1 = mu * x0;
  const Eigen::MatrixXd re = solver.HomogeneousSolution(x0.real(), x1.real());
  const Eigen::MatrixXd im = solver.HomogeneousSolution(x0.imag(), x1.imag());
  const std::vector<Eigen::VectorXd> re_at = AtGaussPoints(g, re), im_at = AtGaussPoints(g, im);
  std::vector<Eigen::VectorXcd> out(g.size());
  for (int p = 0; p < g.size(); ++p) {
    out[p] = re_at[p].cast<Complex>();
    out[p].imag() = im_at[p];
  }
  *multiplier = mu;
  return out;
}

Complex Integral(const GaussData& g, const std::vector<Eigen::VectorXcd>& a,
                 const std::vector<Eigen::VectorXcd>& b) {
  Complex sum = 0.0;
  for (int p = 0; p < g.size(); ++p) sum += g.weight[p] * a[p].dot(b[p]);  // conj(a).b
  return sum;
}

Eigen::VectorXcd Form(const Model& model, const OperatingPoint& at, const Eigen::VectorXcd& a,
                      const Eigen::VectorXcd& b) {
  return Derivative(model, at, Direction::State(a), Direction::State(b));
}

}  // namespace

NeimarkSackerNormalForm ComputeNeimarkSackerNormalForm(const Model& model, const OperatingPoint& at,
                                                       const PeriodicOrbit& orbit) {
  const GaussData g = Sample(model, at, orbit);
  const double T = orbit.period;
  const int n = g.n, N = g.ntst, m = g.ncol;

  // v = e^(-i theta s) w, int_0^T |v|^2 dt = 1.
  CondensedSolver forward;
  FactorLinear(g, T, Jacobians(g, false), nullptr, &forward);
  Complex mu;
  std::vector<Eigen::VectorXcd> v =
      ComplexEigenfunction(g, forward, Complex(0.0), &mu, "not a Neimark-Sacker point");
  const double theta = std::arg(mu);
  for (int p = 0; p < g.size(); ++p) v[p] *= std::polar(1.0, -theta * g.time[p]);
  const double v_norm = std::sqrt(T * Integral(g, v, v).real());
  for (auto& e : v) e /= v_norm;

  // The adjoints: phi* (multiplier 1, int phi*.f dt = 1) and v* = e^(-i
  // theta s) psi, psi of the multiplier e^(i theta) (int conj(v*).v dt = 1).
  CondensedSolver adjoint;
  FactorLinear(g, T, Jacobians(g, true), nullptr, &adjoint);
  std::vector<Eigen::VectorXd> phi =
      AtGaussPoints(g, Eigenfunction(adjoint, 1.0, "the adjoint of the trivial multiplier"));
  const double phi_scale = T * Integral(g, phi, g.f);
  Complex adjoint_mu;
  std::vector<Eigen::VectorXcd> v_star = ComplexEigenfunction(
      g, adjoint, std::polar(1.0, theta), &adjoint_mu, "the adjoint of the multiplier e^(i theta)");
  for (int p = 0; p < g.size(); ++p) v_star[p] *= std::polar(1.0, -theta * g.time[p]);
  const Complex v_star_scale = T * Integral(g, v_star, v);
  if (!(std::abs(phi_scale) > 0) || !(std::abs(v_star_scale) > 0))
    throw NumericalError("an adjoint eigenfunction is orthogonal to its eigenfunction");
  for (auto& e : phi) e /= phi_scale;
  for (auto& e : v_star) e /= std::conj(v_star_scale);

  NeimarkSackerNormalForm nf;
  nf.theta = theta;
  std::vector<OperatingPoint> points(g.size(), at);
  std::vector<Eigen::VectorXd> bvv_bar(g.size());
  std::vector<Eigen::VectorXcd> bvv(g.size());
  for (int p = 0; p < g.size(); ++p) {
    points[p].x = g.x[p];
    bvv_bar[p] = Form(model, points[p], v[p], v[p].conjugate()).real();
    bvv[p] = Form(model, points[p], v[p], v[p]);
  }
  nf.a_check = T * Integral(g, phi, bvv_bar);

  // h11: h' - T A h + a T f = T B(v, conj v), periodic, int phi*.h = 0.
  const std::vector<Eigen::VectorXd> h11 =
      AtGaussPoints(g, BorderedPeriodicSolve(g, T, g.f, phi, bvv_bar, &nf.a));

  // h20 = hr + i hi: (hr, hi)' = T ([[A, 2 theta / T], [-2 theta / T, A]]
  // (hr, hi) + (Re, Im) B(v, v)), periodic; one extra unknown, pinned to 0.
  std::vector<Eigen::MatrixXd> M(g.size());
  const double omega2 = 2.0 * theta / T;
  for (int p = 0; p < g.size(); ++p) {
    M[p] = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    M[p].topLeftCorner(n, n) = g.fx[p];
    M[p].bottomRightCorner(n, n) = g.fx[p];
    M[p].topRightCorner(n, n) = omega2 * Eigen::MatrixXd::Identity(n, n);
    M[p].bottomLeftCorner(n, n) = -omega2 * Eigen::MatrixXd::Identity(n, n);
  }
  CondensedSolver second;
  FactorLinear(g, T, M, nullptr, &second);
  if (!second.SetBorders({Eigen::MatrixXd::Zero(2 * n, N * m + 1)}, Eigen::MatrixXd::Ones(1, 1)))
    throw NumericalError(
        "the second-order term h20 does not exist (a strong resonance 1:2 or 1:3?)");
  Eigen::MatrixXd rhs(m * 2 * n, N);
  for (int j = 0; j < N; ++j)
    for (int k = 0; k < m; ++k) {
      const int p = j * m + k;
      const double h = g.weight[p] / g.scheme.gauss_weights[k];
      rhs.col(j).segment(k * 2 * n, n) = h * T * bvv[p].real();
      rhs.col(j).segment(k * 2 * n + n, n) = h * T * bvv[p].imag();
    }
  Eigen::MatrixXd h20_nodes;
  Eigen::VectorXd unused;
  if (!second.Solve(rhs, Eigen::VectorXd::Zero(2 * n), Eigen::VectorXd::Zero(1), &h20_nodes,
                    &unused))
    throw NumericalError("the second-order term h20 is not finite");
  GaussData g2 = g;
  g2.n = 2 * n;
  const std::vector<Eigen::VectorXd> h20_stacked = AtGaussPoints(g2, h20_nodes);

  Complex d = 0.0;
  double scale = 0.0;
  for (int p = 0; p < g.size(); ++p) {
    const Eigen::VectorXcd vb = v[p].conjugate();
    Eigen::VectorXcd h20 = h20_stacked[p].head(n).cast<Complex>();
    h20.imag() = h20_stacked[p].tail(n);
    const Eigen::VectorXcd cvvv = Derivative(model, points[p], Direction::State(v[p]),
                                             Direction::State(v[p]), Direction::State(vb));
    const Eigen::VectorXcd b20 = Form(model, points[p], vb, h20);
    const Eigen::VectorXcd b11 = Form(model, points[p], v[p], h11[p].cast<Complex>());
    const Eigen::VectorXcd v_dot = g.fx[p].cast<Complex>() * v[p] - Complex(0.0, theta / T) * v[p];
    const Eigen::VectorXcd sum = cvvv + b20 + 2.0 * b11 - 2.0 * nf.a * v_dot;
    d += g.weight[p] * v_star[p].dot(sum);
    scale += g.weight[p] *
             v_star[p].cwiseAbs().dot(cvvv.cwiseAbs() + b20.cwiseAbs() + 2.0 * b11.cwiseAbs() +
                                      2.0 * std::abs(nf.a) * v_dot.cwiseAbs());
  }
  nf.d = 0.5 * T * d;
  nf.scale = 0.5 * T * scale;
  if (!std::isfinite(nf.d.real()) || !std::isfinite(nf.d.imag()) || !std::isfinite(nf.a))
    throw NumericalError("the Neimark-Sacker coefficients are not finite");
  return nf;
}

}  // namespace bifctl
