#include "bifctl/cycles/collocation_system.hpp"

#include <cmath>

namespace bifctl {

CycleState Combine(const CycleState& a, double scale, const CycleState& b) {
  CycleState out = a;
  out.orbit.nodes += scale * b.orbit.nodes;
  out.orbit.period += scale * b.orbit.period;
  out.parameter += scale * b.parameter;
  return out;
}

CycleState RemeshState(const CycleState& y, const Eigen::VectorXd& mesh) {
  CycleState out;
  out.orbit = Remesh(y.orbit, mesh);
  out.parameter = y.parameter;
  return out;
}

CollocationSystem::CollocationSystem(ModelPtr model, const OperatingPoint& base, int parameter,
                                     int ncol)
    : model_(std::move(model)),
      base_(base),
      parameter_(parameter),
      n_(static_cast<int>(base.x.size())),
      scheme_(CollocationScheme::Make(ncol)) {}

OperatingPoint CollocationSystem::At(const Eigen::VectorXd& x, double mu) const {
  OperatingPoint at = base_;
  at.x = x;
  at.p[parameter_] = mu;
  return at;
}

namespace {

// x = sum_i weights[i] * node_i over the m + 1 nodes of an interval
// (column-major n x (m + 1) starting at `nodes`).
inline void Combination(const double* nodes, const double* weights, int count, int n, double* x) {
  for (int q = 0; q < n; ++q) x[q] = 0.0;
  for (int i = 0; i < count; ++i) {
    const double w = weights[i];
    const double* node = nodes + i * n;
    for (int q = 0; q < n; ++q) x[q] += w * node[q];
  }
}

}  // namespace

bool CollocationSystem::Residual(const CycleState& y, Eigen::MatrixXd* collocation,
                                 Eigen::VectorXd* periodicity) const {
  const PeriodicOrbit& o = y.orbit;
  const int N = o.ntst(), m = scheme_.ncol, n = n_;
  collocation->resize(m * n, N);
  OperatingPoint at = At(Eigen::VectorXd::Zero(n), y.parameter);
  Eigen::VectorXd f(n), du(n);
  // Row-major copies of the basis (row k: the m + 1 weights).
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis =
      scheme_.basis;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> derivative =
      scheme_.basis_derivative;
  for (int j = 0; j < N; ++j) {
    const double hT = (o.mesh[j + 1] - o.mesh[j]) * o.period;
    const double* nodes = o.nodes.data() + static_cast<size_t>(j) * m * n;
    double* out = collocation->col(j).data();
    for (int k = 0; k < m; ++k) {
      Combination(nodes, basis.row(k).data(), m + 1, n, at.x.data());
      Combination(nodes, derivative.row(k).data(), m + 1, n, du.data());
      model_->Evaluate(at.x.data(), at.p.data(), at.u.data(), f.data());
      for (int q = 0; q < n; ++q) out[k * n + q] = du[q] - hT * f[q];
    }
  }
  *periodicity = o.nodes.col(N * m) - o.nodes.col(0);
  return collocation->allFinite();
}

bool CollocationSystem::FactorJacobian(const CycleState& y, CondensedSolver* solver) const {
  const PeriodicOrbit& o = y.orbit;
  const int N = o.ntst(), m = scheme_.ncol, n = n_;
  if (solver->ntst() != N || solver->ncol() != m || solver->dimension() != n ||
      solver->extra() != 2) {
    *solver = CondensedSolver(n, N, m, 2);
  }
  OperatingPoint at = At(Eigen::VectorXd::Zero(n), y.parameter);
  Eigen::VectorXd f(n);
  Eigen::MatrixXd J(n, n + 1);
  thread_local JacobianWorkspace workspace;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis =
      scheme_.basis;
  const double T = o.period;
  const int extra = solver->ExtraColumn();
  std::vector<int> offset(m + 1);
  for (int i = 0; i <= m; ++i) offset[i] = solver->BlockColumn(i);
  bool finite = true;
  for (int j = 0; j < N; ++j) {
    const double h = o.mesh[j + 1] - o.mesh[j];
    const double* nodes = o.nodes.data() + static_cast<size_t>(j) * m * n;
    auto block = solver->Block(j);
    const int cols = static_cast<int>(block.cols());
    for (int k = 0; k < m; ++k) {
      Combination(nodes, basis.row(k).data(), m + 1, n, at.x.data());
      workspace.Evaluate(*model_, at.x.data(), at.p.data(), at.u.data(), parameter_, f.data(),
                         J.data());
      finite = finite && f.allFinite() && J.allFinite();
      for (int q = 0; q < n; ++q) {
        double* row = block.data() + static_cast<size_t>(k * n + q) * cols;
        for (int i = 0; i <= m; ++i) {
          const double dl = scheme_.basis_derivative(k, i);
          const double hl = h * T * scheme_.basis(k, i);
          double* cell = row + offset[i];
          for (int p = 0; p < n; ++p) cell[p] = -hl * J(q, p);
          cell[q] += dl;
        }
        row[extra] = -h * f[q];
        row[extra + 1] = -(h * T) * J(q, n);
      }
    }
  }
  if (!finite) return false;
  return solver->Factor();
}

Eigen::MatrixXd CollocationSystem::PhaseRow(const PeriodicOrbit& reference) const {
  const int N = reference.ntst(), m = scheme_.ncol, n = n_;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, reference.node_count());
  // c_i += sum_k w_k l_i(zeta_k) u_ref'(zeta_k) h, with h u_ref' = nodes l'.
  Eigen::VectorXd derivative(n);
  for (int j = 0; j < N; ++j) {
    const double* nodes = reference.nodes.data() + static_cast<size_t>(j) * m * n;
    double* out = c.data() + static_cast<size_t>(j) * m * n;
    for (int k = 0; k < m; ++k) {
      derivative.setZero();
      for (int i = 0; i <= m; ++i) {
        const double d = scheme_.basis_derivative(k, i);
        for (int q = 0; q < n; ++q) derivative[q] += d * nodes[i * n + q];
      }
      for (int i = 0; i <= m; ++i) {
        const double w = scheme_.gauss_weights[k] * scheme_.basis(k, i);
        for (int q = 0; q < n; ++q) out[i * n + q] += w * derivative[q];
      }
    }
  }
  return c;
}

Eigen::MatrixXd CollocationSystem::InnerProductRow(const PeriodicOrbit& direction) const {
  const int N = direction.ntst(), m = scheme_.ncol, n = n_;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, direction.node_count());
  Eigen::VectorXd value(n);
  for (int j = 0; j < N; ++j) {
    const double h = direction.mesh[j + 1] - direction.mesh[j];
    const double* nodes = direction.nodes.data() + static_cast<size_t>(j) * m * n;
    double* out = c.data() + static_cast<size_t>(j) * m * n;
    for (int k = 0; k <= m; ++k) {
      value.setZero();
      for (int i = 0; i <= m; ++i) {
        const double l = scheme_.norm_basis(k, i);
        for (int q = 0; q < n; ++q) value[q] += l * nodes[i * n + q];
      }
      for (int i = 0; i <= m; ++i) {
        const double w = h * scheme_.norm_weights[k] * scheme_.norm_basis(k, i);
        for (int q = 0; q < n; ++q) out[i * n + q] += w * value[q];
      }
    }
  }
  return c;
}

double CollocationSystem::InnerProduct(const PeriodicOrbit& a, const PeriodicOrbit& b) const {
  const int N = a.ntst(), m = scheme_.ncol, n = n_;
  double sum = 0.0;
  for (int j = 0; j < N; ++j) {
    const double h = a.mesh[j + 1] - a.mesh[j];
    const double* na = a.nodes.data() + static_cast<size_t>(j) * m * n;
    const double* nb = b.nodes.data() + static_cast<size_t>(j) * m * n;
    for (int k = 0; k <= m; ++k) {
      double dot = 0.0;
      for (int q = 0; q < n; ++q) {
        double va = 0.0, vb = 0.0;
        for (int i = 0; i <= m; ++i) {
          const double l = scheme_.norm_basis(k, i);
          va += l * na[i * n + q];
          vb += l * nb[i * n + q];
        }
        dot += va * vb;
      }
      sum += h * scheme_.norm_weights[k] * dot;
    }
  }
  return sum;
}

double Apply(const Eigen::MatrixXd& coefficients, const Eigen::MatrixXd& nodes) {
  return coefficients.cwiseProduct(nodes).sum();
}

}  // namespace bifctl
