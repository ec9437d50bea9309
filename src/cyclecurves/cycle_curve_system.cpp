#include "bifctl/cyclecurves/cycle_curve_system.hpp"

#include <cmath>
#include <vector>

#include "bifctl/linalg/all_finite.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(CycleBifurcationKind k) {
  switch (k) {
    case CycleBifurcationKind::kFold:
      return "LPC";
    case CycleBifurcationKind::kPeriodDoubling:
      return "PD";
    case CycleBifurcationKind::kNeimarkSacker:
      return "NS";
  }
  return "?";
}

std::optional<CycleBifurcationKind> CycleBifurcationKindFromString(const std::string& s) {
  for (auto k : {CycleBifurcationKind::kFold, CycleBifurcationKind::kPeriodDoubling,
                 CycleBifurcationKind::kNeimarkSacker})
    if (ToString(k) == s) return k;
  return std::nullopt;
}

CycleCurveState Combine(const CycleCurveState& a, double scale, const CycleCurveState& b) {
  CycleCurveState out = a;
  out.orbit.nodes += scale * b.orbit.nodes;
  out.orbit.period += scale * b.orbit.period;
  out.first += scale * b.first;
  out.second += scale * b.second;
  out.theta += scale * b.theta;
  return out;
}

CycleCurveState RemeshState(const CycleCurveState& y, const Eigen::VectorXd& mesh) {
  CycleCurveState out = y;
  out.orbit = Remesh(y.orbit, mesh);
  return out;
}

PeriodicOrbit OrbitPart(const CycleCurveState& y, int state_count) {
  PeriodicOrbit u;
  u.mesh = y.orbit.mesh;
  u.ncol = y.orbit.ncol;
  u.period = y.orbit.period;
  u.nodes = y.orbit.nodes.topRows(state_count);
  return u;
}

namespace {

// Rows [from, from + count) of a stacked orbit, as an orbit of their own.
PeriodicOrbit Rows(const PeriodicOrbit& stacked, int from, int count) {
  PeriodicOrbit part;
  part.mesh = stacked.mesh;
  part.ncol = stacked.ncol;
  part.period = stacked.period;
  part.nodes = stacked.nodes.middleRows(from, count);
  return part;
}

}  // namespace

CycleCurveSystem::CycleCurveSystem(ModelPtr model, const OperatingPoint& base,
                                   ParameterPair parameters, CycleBifurcationKind kind, int ncol)
    : model_(model),
      base_(base),
      parameters_(parameters),
      kind_(kind),
      n_(static_cast<int>(base.x.size())),
      stacked_(kind == CycleBifurcationKind::kNeimarkSacker ? 3 * n_ : 2 * n_),
      orbit_system_(model, base, parameters.first, ncol) {
  const int np = static_cast<int>(base.p.size());
  if (parameters.first < 0 || parameters.first >= np || parameters.second < 0 ||
      parameters.second >= np || parameters.first == parameters.second) {
    throw InputError("a curve of cycle bifurcations needs two different parameters");
  }
}

OperatingPoint CycleCurveSystem::At(const Eigen::VectorXd& x, const CycleCurveState& y) const {
  OperatingPoint at = base_;
  at.x = x;
  at.p[parameters_.first] = y.first;
  at.p[parameters_.second] = y.second;
  return at;
}

Eigen::VectorXd CycleCurveSystem::Scalars(const CycleCurveState& y) const {
  Eigen::VectorXd s(scalar_count());
  s[0] = y.orbit.period;
  s[1] = y.first;
  s[2] = y.second;
  if (scalar_count() == 4) s[3] = y.theta;
  return s;
}

void CycleCurveSystem::SetScalars(const Eigen::VectorXd& s, CycleCurveState* y) const {
  y->orbit.period = s[0];
  y->first = s[1];
  y->second = s[2];
  y->theta = scalar_count() == 4 ? s[3] : 0.0;
}

double CycleCurveSystem::Dot(const CycleCurveState& a, const CycleCurveState& b) const {
  // The period does not count (AUTO-07p's THL(11) = 0 for orbits), so that
  // steps are not limited where the period grows fast.
  return orbit_system_.InnerProduct(a.orbit, b.orbit) + a.first * b.first + a.second * b.second +
         a.theta * b.theta;
}

namespace {

// f and its derivatives at one collocation point, for one eigenfunction
// value w: f, f_x (column-major), f_mu1, f_mu2, f_x w, D2f[e_p, w] (column
// p) and D2f[e_mu, w], all exact (second-order jets).
struct PointDerivatives {
  std::vector<double> f, fx, fmu1, fmu2, fxw, hessian_w, mu1_w, mu2_w;
  void Resize(int n) {
    f.assign(n, 0.0);
    fx.assign(static_cast<size_t>(n) * n, 0.0);
    fmu1.assign(n, 0.0);
    fmu2.assign(n, 0.0);
    fxw.assign(n, 0.0);
    hessian_w.assign(static_cast<size_t>(n) * n, 0.0);
    mu1_w.assign(n, 0.0);
    mu2_w.assign(n, 0.0);
  }
};

void Evaluate(const Model& model, const double* x, const double* w, const OperatingPoint& at,
              ParameterPair pair, PointDerivatives* d) {
  const int n = static_cast<int>(at.x.size());
  const int np = static_cast<int>(at.p.size()), nu = static_cast<int>(at.u.size());
  thread_local std::vector<Jet2> xj, pj, uj, out;
  xj.assign(n, Jet2());
  pj.assign(np, Jet2());
  uj.assign(nu, Jet2());
  out.assign(n, Jet2());
  for (int i = 0; i < n; ++i) {
    xj[i] = Jet2(x[i]);
    xj[i][2] = w[i];
  }
  for (int i = 0; i < np; ++i) pj[i] = Jet2(at.p[i]);
  for (int i = 0; i < nu; ++i) uj[i] = Jet2(at.u[i]);
  d->Resize(n);
  for (int j = 0; j < n; ++j) {
    xj[j][1] = 1.0;
    model.Evaluate(xj.data(), pj.data(), uj.data(), out.data());
    xj[j][1] = 0.0;
    for (int q = 0; q < n; ++q) {
      d->fx[static_cast<size_t>(j) * n + q] = out[q][1];
      d->hessian_w[static_cast<size_t>(j) * n + q] = out[q][3];
    }
  }
  for (int q = 0; q < n; ++q) {
    d->f[q] = out[q][0];
    d->fxw[q] = out[q][2];
  }
  const int index[2] = {pair.first, pair.second};
  std::vector<double>* first_order[2] = {&d->fmu1, &d->fmu2};
  std::vector<double>* second_order[2] = {&d->mu1_w, &d->mu2_w};
  for (int a = 0; a < 2; ++a) {
    pj[index[a]][1] = 1.0;
    model.Evaluate(xj.data(), pj.data(), uj.data(), out.data());
    pj[index[a]][1] = 0.0;
    for (int q = 0; q < n; ++q) {
      (*first_order[a])[q] = out[q][1];
      (*second_order[a])[q] = out[q][3];
    }
  }
}

}  // namespace

bool CycleCurveSystem::Residual(const CycleCurveState& y, const CycleCurveState& reference,
                                Eigen::MatrixXd* collocation, Eigen::VectorXd* boundary,
                                Eigen::VectorXd* integrals) const {
  const PeriodicOrbit& o = y.orbit;
  const int N = o.ntst(), m = o.ncol, n = n_, S = stacked_;
  const CollocationScheme& scheme = orbit_system_.scheme();
  collocation->resize(m * S, N);
  OperatingPoint at = At(Eigen::VectorXd::Zero(n), y);
  const int eigenfunctions = S / n - 1;
  Eigen::VectorXd value(S), slope(S), f(n), fxw(n);
  Eigen::MatrixXd fx(n, n);
  thread_local JacobianWorkspace workspace;
  for (int j = 0; j < N; ++j) {
    const double h = o.mesh[j + 1] - o.mesh[j], T = o.period;
    for (int k = 0; k < m; ++k) {
      value.setZero();
      slope.setZero();
      for (int i = 0; i <= m; ++i) {
        value += scheme.basis(k, i) * o.nodes.col(j * m + i);
        slope += scheme.basis_derivative(k, i) * o.nodes.col(j * m + i);
      }
      at.x = value.head(n);
      workspace.Evaluate(*model_, at.x.data(), at.p.data(), at.u.data(), -1, f.data(), fx.data());
      double* out = collocation->col(j).data() + static_cast<size_t>(k) * S;
      for (int q = 0; q < n; ++q) out[q] = slope[q] - h * T * f[q];
      for (int e = 1; e <= eigenfunctions; ++e) {
        fxw = fx * value.segment(e * n, n);
        for (int q = 0; q < n; ++q) {
          double rhs = T * fxw[q];
          if (kind_ == CycleBifurcationKind::kFold) rhs += y.theta * f[q];
          out[e * n + q] = slope[e * n + q] - h * rhs;
        }
      }
    }
  }
  *boundary = o.nodes.col(N * m) + BoundaryStart(y) * o.nodes.col(0);
  std::vector<Eigen::MatrixXd> rows;
  Eigen::MatrixXd scalars;
  IntegralRows(y, reference, &rows, &scalars);
  integrals->resize(scalar_count() - 1);
  const PeriodicOrbit u_ref = Rows(reference.orbit, 0, n);
  const Eigen::MatrixXd phase = orbit_system_.PhaseRow(u_ref);
  (*integrals)[0] = Apply(phase, o.nodes.topRows(n));
  switch (kind_) {
    case CycleBifurcationKind::kFold: {
      const PeriodicOrbit v = Rows(o, n, n);
      (*integrals)[1] = Apply(phase, v.nodes);
      (*integrals)[2] = orbit_system_.InnerProduct(v, v) + y.theta * y.theta - 1.0;
      break;
    }
    case CycleBifurcationKind::kPeriodDoubling: {
      const PeriodicOrbit v = Rows(o, n, n);
      (*integrals)[1] = orbit_system_.InnerProduct(v, v) - 1.0;
      break;
    }
    case CycleBifurcationKind::kNeimarkSacker: {
      const PeriodicOrbit re = Rows(o, n, n), im = Rows(o, 2 * n, n);
      const PeriodicOrbit re_ref = Rows(reference.orbit, n, n);
      const PeriodicOrbit im_ref = Rows(reference.orbit, 2 * n, n);
      (*integrals)[1] =
          orbit_system_.InnerProduct(re, re) + orbit_system_.InnerProduct(im, im) - 1.0;
      (*integrals)[2] =
          orbit_system_.InnerProduct(re_ref, im) - orbit_system_.InnerProduct(im_ref, re);
      break;
    }
  }
  return AllFinite(*collocation) && AllFinite(*boundary) && AllFinite(*integrals);
}

Eigen::MatrixXd CycleCurveSystem::BoundaryStart(const CycleCurveState& y) const {
  // start x_0 + x_1 = 0 with start = -B, x(1) = B x(0).
  const int n = n_, S = stacked_;
  Eigen::MatrixXd start = -Eigen::MatrixXd::Identity(S, S);
  switch (kind_) {
    case CycleBifurcationKind::kFold:
      break;
    case CycleBifurcationKind::kPeriodDoubling:
      start.bottomRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
      break;
    case CycleBifurcationKind::kNeimarkSacker: {
      // (re + i im)(1) = (cos + i sin)(re + i im)(0).
      const double c = std::cos(y.theta), s = std::sin(y.theta);
      const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
      start.block(n, n, n, n) = -c * I;
      start.block(n, 2 * n, n, n) = s * I;
      start.block(2 * n, n, n, n) = -s * I;
      start.block(2 * n, 2 * n, n, n) = -c * I;
      break;
    }
  }
  return start;
}

Eigen::MatrixXd CycleCurveSystem::BoundaryExtra(const CycleCurveState& y) const {
  const int n = n_, S = stacked_;
  Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(S, scalar_count());
  if (kind_ == CycleBifurcationKind::kNeimarkSacker) {
    const double c = std::cos(y.theta), s = std::sin(y.theta);
    const Eigen::VectorXd re0 = y.orbit.nodes.col(0).segment(n, n);
    const Eigen::VectorXd im0 = y.orbit.nodes.col(0).segment(2 * n, n);
    extra.col(3).segment(n, n) = s * re0 + c * im0;
    extra.col(3).segment(2 * n, n) = -c * re0 + s * im0;
  }
  return extra;
}

void CycleCurveSystem::IntegralRows(const CycleCurveState& y, const CycleCurveState& reference,
                                    std::vector<Eigen::MatrixXd>* rows,
                                    Eigen::MatrixXd* scalars) const {
  const int n = n_, S = stacked_, nodes = y.orbit.node_count(), e = scalar_count();
  rows->assign(e - 1, Eigen::MatrixXd::Zero(S, nodes));
  *scalars = Eigen::MatrixXd::Zero(e - 1, e);
  const Eigen::MatrixXd phase = orbit_system_.PhaseRow(Rows(reference.orbit, 0, n));
  (*rows)[0].topRows(n) = phase;
  switch (kind_) {
    case CycleBifurcationKind::kFold:
      (*rows)[1].middleRows(n, n) = phase;
      (*rows)[2].middleRows(n, n) = 2.0 * orbit_system_.InnerProductRow(Rows(y.orbit, n, n));
      (*scalars)(2, 3) = 2.0 * y.theta;
      break;
    case CycleBifurcationKind::kPeriodDoubling:
      (*rows)[1].middleRows(n, n) = 2.0 * orbit_system_.InnerProductRow(Rows(y.orbit, n, n));
      break;
    case CycleBifurcationKind::kNeimarkSacker:
      (*rows)[1].middleRows(n, n) = 2.0 * orbit_system_.InnerProductRow(Rows(y.orbit, n, n));
      (*rows)[1].middleRows(2 * n, n) =
          2.0 * orbit_system_.InnerProductRow(Rows(y.orbit, 2 * n, n));
      (*rows)[2].middleRows(2 * n, n) = orbit_system_.InnerProductRow(Rows(reference.orbit, n, n));
      (*rows)[2].middleRows(n, n) = -orbit_system_.InnerProductRow(Rows(reference.orbit, 2 * n, n));
      break;
  }
}

void CycleCurveSystem::FillBlocks(const CycleCurveState& y, CondensedSolver* solver,
                                  double* sum) const {
  const PeriodicOrbit& o = y.orbit;
  const int N = o.ntst(), m = o.ncol, n = n_, S = stacked_;
  const CollocationScheme& scheme = orbit_system_.scheme();
  const int eigenfunctions = S / n - 1;
  const bool fold = kind_ == CycleBifurcationKind::kFold;
  const double T = o.period, theta = fold ? y.theta : 0.0;
  OperatingPoint at = At(Eigen::VectorXd::Zero(n), y);
  std::vector<PointDerivatives> d(eigenfunctions);
  Eigen::VectorXd value(S);
  const int extra = solver->ExtraColumn();
  int offset[CollocationScheme::kMaxColumns + 1];
  for (int i = 0; i <= m; ++i) offset[i] = solver->BlockColumn(i);
  double total = 0.0;
  for (int j = 0; j < N; ++j) {
    const double h = o.mesh[j + 1] - o.mesh[j];
    auto block = solver->Block(j);
    block.setZero();
    for (int k = 0; k < m; ++k) {
      value.setZero();
      for (int i = 0; i <= m; ++i) value += scheme.basis(k, i) * o.nodes.col(j * m + i);
      for (int e = 0; e < eigenfunctions; ++e)
        Evaluate(*model_, value.data(), value.data() + (e + 1) * n, at, parameters_, &d[e]);
      const PointDerivatives& d0 = d[0];
      auto fx = [&](int q, int p) { return d0.fx[static_cast<size_t>(p) * n + q]; };
      // The orbit's rows.
      for (int q = 0; q < n; ++q) {
        const int r = k * S + q;
        for (int i = 0; i <= m; ++i) {
          const double l = scheme.basis(k, i), dl = scheme.basis_derivative(k, i);
          for (int p = 0; p < n; ++p) block(r, offset[i] + p) = -h * T * l * fx(q, p);
          block(r, offset[i] + q) += dl;
        }
        block(r, extra + 0) = -h * d0.f[q];
        block(r, extra + 1) = -h * T * d0.fmu1[q];
        block(r, extra + 2) = -h * T * d0.fmu2[q];
        total += d0.f[q] + d0.fmu1[q] + d0.fmu2[q];
      }
      // The eigenfunctions' rows: w' = T f_x w (+ theta f for LPC).
      for (int e = 0; e < eigenfunctions; ++e) {
        const PointDerivatives& de = d[e];
        const int row0 = k * S + (e + 1) * n, col0 = (e + 1) * n;
        for (int q = 0; q < n; ++q) {
          const int r = row0 + q;
          for (int i = 0; i <= m; ++i) {
            const double l = scheme.basis(k, i), dl = scheme.basis_derivative(k, i);
            for (int p = 0; p < n; ++p) {
              const double hw = de.hessian_w[static_cast<size_t>(p) * n + q];
              block(r, offset[i] + p) = -h * l * (T * hw + theta * fx(q, p));
              block(r, offset[i] + col0 + p) = -h * T * l * fx(q, p);
              total += hw;
            }
            block(r, offset[i] + col0 + q) += dl;
          }
          block(r, extra + 0) = -h * de.fxw[q];
          block(r, extra + 1) = -h * (T * de.mu1_w[q] + theta * d0.fmu1[q]);
          block(r, extra + 2) = -h * (T * de.mu2_w[q] + theta * d0.fmu2[q]);
          if (fold) block(r, extra + 3) = -h * d0.f[q];
          total += de.fxw[q] + de.mu1_w[q] + de.mu2_w[q];
        }
      }
      for (double v : d0.fx) total += v;
    }
  }
  *sum = total;
}

bool CycleCurveSystem::Factor(const CycleCurveState& y, const CycleCurveState& reference,
                              const CycleCurveState& direction, CondensedSolver* solver) const {
  const PeriodicOrbit& o = y.orbit;
  const int N = o.ntst(), m = o.ncol, e = scalar_count();
  if (solver->ntst() != N || solver->ncol() != m || solver->dimension() != stacked_ ||
      solver->extra() != e) {
    *solver = CondensedSolver(stacked_, N, m, e);
  }
  double sum = 0.0;
  FillBlocks(y, solver, &sum);
  if (!std::isfinite(sum) || !solver->Factor()) return false;
  solver->SetBoundary(BoundaryStart(y), BoundaryExtra(y));
  std::vector<Eigen::MatrixXd> rows;
  Eigen::MatrixXd scalars;
  IntegralRows(y, reference, &rows, &scalars);
  Eigen::MatrixXd border_extra(e, e);
  border_extra.topRows(e - 1) = scalars;
  // The arclength row: d/dy Dot(direction, y).
  rows.push_back(orbit_system_.InnerProductRow(direction.orbit));
  Eigen::VectorXd last = Eigen::VectorXd::Zero(e);
  last[1] = direction.first;
  last[2] = direction.second;
  if (e == 4) last[3] = direction.theta;
  border_extra.row(e - 1) = last.transpose();
  return solver->SetBorders(rows, border_extra);
}

}  // namespace bifctl
