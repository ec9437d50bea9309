#include "bifctl/cycles/collocation_system.hpp"

#include <cmath>
#include <vector>

#include "bifctl/linalg/all_finite.hpp"
#include "bifctl/linalg/fixed_dimension.hpp"
#include "bifctl/linalg/small_buffer.hpp"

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
      scheme_(CollocationScheme::Make(ncol)),
      basis_rows_(scheme_.basis),
      derivative_rows_(scheme_.basis_derivative) {
  const int m = scheme_.ncol;
  gram_.resize(m + 1, m + 1);
  for (int i = 0; i <= m; ++i)
    for (int k = 0; k <= m; ++k) {
      double g = 0.0;
      for (int z = 0; z <= m; ++z)
        g += scheme_.norm_weights[z] * scheme_.norm_basis(z, i) * scheme_.norm_basis(z, k);
      gram_(i, k) = g;
    }
}

OperatingPoint CollocationSystem::At(const Eigen::VectorXd& x, double mu) const {
  OperatingPoint at = base_;
  at.x = x;
  at.p[parameter_] = mu;
  return at;
}

bool CollocationSystem::Residual(const CycleState& y, Eigen::MatrixXd* collocation,
                                 Eigen::VectorXd* periodicity) const {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    const PeriodicOrbit& o = y.orbit;
    const int N = o.ntst(), m = scheme_.ncol;
    collocation->resize(m * n, N);
    OperatingPoint at = At(Eigen::VectorXd::Zero(n), y.parameter);
    Eigen::VectorXd f(n), du(n);
    for (int j = 0; j < N; ++j) {
      const double hT = (o.mesh[j + 1] - o.mesh[j]) * o.period;
      const double* nodes = o.nodes.data() + static_cast<size_t>(j) * m * n;
      double* out = collocation->col(j).data();
      for (int k = 0; k < m; ++k) {
        // u(zeta_k) and h u'(zeta_k) in one pass over the nodes.
        const double* l = basis_rows_.row(k).data();
        const double* dl = derivative_rows_.row(k).data();
        double* x = at.x.data();
        for (int q = 0; q < n; ++q) x[q] = l[0] * nodes[q], du[q] = dl[0] * nodes[q];
        for (int i = 1; i <= m; ++i) {
          const double* node = nodes + i * n;
          for (int q = 0; q < n; ++q) x[q] += l[i] * node[q], du[q] += dl[i] * node[q];
        }
        model_->Evaluate(x, at.p.data(), at.u.data(), f.data());
        for (int q = 0; q < n; ++q) out[k * n + q] = du[q] - hT * f[q];
      }
    }
    *periodicity = o.nodes.col(N * m) - o.nodes.col(0);
    return AllFinite(*collocation);
  });
}

bool CollocationSystem::FactorJacobian(const CycleState& y, CondensedSolver* solver) const {
  return WithDimension(n_, [&]<int D>() {
    const int n = D > 0 ? D : n_;
    const PeriodicOrbit& o = y.orbit;
    const int N = o.ntst(), m = scheme_.ncol;
    if (solver->ntst() != N || solver->ncol() != m || solver->dimension() != n ||
        solver->extra() != 2) {
      *solver = CondensedSolver(n, N, m, 2);
    }
    OperatingPoint at = At(Eigen::VectorXd::Zero(n), y.parameter);
    thread_local JacobianWorkspace workspace;
    thread_local std::vector<double> work;
    // f, [f_x f_mu] (column-major, as evaluated) and its transpose.
    work.resize(static_cast<size_t>(n) + 2 * n * (n + 1) + 2 * (m + 1));
    double* f = work.data();
    double* J = f + n;
    double* Jt = J + n * (n + 1);  // row q: d f_q / d (x, mu)
    double* hl = Jt + n * (n + 1);
    const double T = o.period;
    const int extra = solver->ExtraColumn();
    int offset[CollocationScheme::kMaxColumns + 1];
    for (int i = 0; i <= m; ++i) offset[i] = solver->BlockColumn(i);
    // The sum of every f and Jacobian entry: not finite if one of them is
    // not (one check at the end instead of a branch per entry).
    double sum = 0.0;
    for (int j = 0; j < N; ++j) {
      const double h = o.mesh[j + 1] - o.mesh[j];
      const double* nodes = o.nodes.data() + static_cast<size_t>(j) * m * n;
      auto block = solver->Block(j);
      const int stride = static_cast<int>(block.outerStride());
      for (int k = 0; k < m; ++k) {
        const double* l = basis_rows_.row(k).data();
        const double* dl = derivative_rows_.row(k).data();
        double* x = at.x.data();
        for (int q = 0; q < n; ++q) x[q] = l[0] * nodes[q];
        for (int i = 1; i <= m; ++i)
          for (int q = 0; q < n; ++q) x[q] += l[i] * nodes[i * n + q];
        workspace.Evaluate(*model_, x, at.p.data(), at.u.data(), parameter_, f, J);
        for (int q = 0; q < n; ++q)
          for (int p = 0; p <= n; ++p) {
            Jt[q * (n + 1) + p] = J[p * n + q];
            sum += J[p * n + q];
          }
        for (int i = 0; i <= m; ++i) hl[i] = h * T * l[i];
        for (int q = 0; q < n; ++q) {
          sum += f[q];
          double* row = block.data() + static_cast<size_t>(k * n + q) * stride;
          const double* jq = Jt + q * (n + 1);
          for (int i = 0; i <= m; ++i) {
            double* cell = row + offset[i];
            const double scale = -hl[i];
            for (int p = 0; p < n; ++p) cell[p] = scale * jq[p];
            cell[q] += dl[i];
          }
          row[extra] = -h * f[q];
          row[extra + 1] = -(h * T) * jq[n];
        }
      }
    }
    if (!std::isfinite(sum)) return false;
    return solver->Factor();
  });
}

Eigen::MatrixXd CollocationSystem::PhaseRow(const PeriodicOrbit& reference) const {
  const int dimension = reference.dimension();
  return WithDimension(dimension, [&]<int D>() {
    const int n = D > 0 ? D : dimension;
    const int N = reference.ntst(), m = scheme_.ncol;
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, reference.node_count());
    // c_i += sum_k w_k l_i(zeta_k) u_ref'(zeta_k) h, with h u_ref' = nodes l'.
    SmallBuffer<kMaxFixedDimension> derivative(n);
    double* du = derivative.data();
    for (int j = 0; j < N; ++j) {
      const double* nodes = reference.nodes.data() + static_cast<size_t>(j) * m * n;
      double* out = c.data() + static_cast<size_t>(j) * m * n;
      for (int k = 0; k < m; ++k) {
        const double* dl = derivative_rows_.row(k).data();
        const double* l = basis_rows_.row(k).data();
        for (int q = 0; q < n; ++q) du[q] = dl[0] * nodes[q];
        for (int i = 1; i <= m; ++i)
          for (int q = 0; q < n; ++q) du[q] += dl[i] * nodes[i * n + q];
        const double w = scheme_.gauss_weights[k];
        for (int i = 0; i <= m; ++i) {
          const double wl = w * l[i];
          for (int q = 0; q < n; ++q) out[i * n + q] += wl * du[q];
        }
      }
    }
    return c;
  });
}

// With G the Gram matrix of the interval's basis under the quadrature,
// G_ii' = sum_k w_k l_i(z_k) l_i'(z_k), the inner product is
// sum_j h_j sum_ii' G_ii' <a_ji, b_ji'>: the row is c_ji = h_j sum_i' G_ii' d_ji'.
Eigen::MatrixXd CollocationSystem::InnerProductRow(const PeriodicOrbit& direction) const {
  const int dimension = direction.dimension();
  return WithDimension(dimension, [&]<int D>() {
    const int n = D > 0 ? D : dimension;
    const int N = direction.ntst(), m = scheme_.ncol;
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, direction.node_count());
    for (int j = 0; j < N; ++j) {
      const double h = direction.mesh[j + 1] - direction.mesh[j];
      const double* nodes = direction.nodes.data() + static_cast<size_t>(j) * m * n;
      double* out = c.data() + static_cast<size_t>(j) * m * n;
      for (int i = 0; i <= m; ++i) {
        const double* g = gram_.row(i).data();
        double* ci = out + i * n;
        for (int k = 0; k <= m; ++k) {
          const double w = h * g[k];
          for (int q = 0; q < n; ++q) ci[q] += w * nodes[k * n + q];
        }
      }
    }
    return c;
  });
}

double CollocationSystem::InnerProduct(const PeriodicOrbit& a, const PeriodicOrbit& b) const {
  const int dimension = a.dimension();
  return WithDimension(dimension, [&]<int D>() {
    const int n = D > 0 ? D : dimension;
    const int N = a.ntst(), m = scheme_.ncol;
    SmallBuffer<kMaxFixedDimension> buffer(n);
    double* gb = buffer.data();
    double sum = 0.0;
    for (int j = 0; j < N; ++j) {
      const double h = a.mesh[j + 1] - a.mesh[j];
      const double* na = a.nodes.data() + static_cast<size_t>(j) * m * n;
      const double* nb = b.nodes.data() + static_cast<size_t>(j) * m * n;
      double interval = 0.0;
      for (int i = 0; i <= m; ++i) {
        // (G b)_i, then its inner product with a_i.
        const double* g = gram_.row(i).data();
        for (int q = 0; q < n; ++q) gb[q] = g[0] * nb[q];
        for (int k = 1; k <= m; ++k)
          for (int q = 0; q < n; ++q) gb[q] += g[k] * nb[k * n + q];
        for (int q = 0; q < n; ++q) interval += na[i * n + q] * gb[q];
      }
      sum += h * interval;
    }
    return sum;
  });
}

double Apply(const Eigen::MatrixXd& coefficients, const Eigen::MatrixXd& nodes) {
  return coefficients.cwiseProduct(nodes).sum();
}

}  // namespace bifctl
