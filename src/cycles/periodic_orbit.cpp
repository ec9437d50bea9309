#include "bifctl/cycles/periodic_orbit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "bifctl/cycles/collocation.hpp"
#include "bifctl/linalg/fixed_dimension.hpp"
#include "bifctl/linalg/small_buffer.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

double PeriodicOrbit::NodeTime(int column) const {
  const int j = std::min(column / ncol, ntst() - 1);
  const int i = column - j * ncol;
  return mesh[j] + (static_cast<double>(i) / ncol) * (mesh[j + 1] - mesh[j]);
}

int PeriodicOrbit::Locate(double s, double* z, int from) const {
  s -= std::floor(s);
  const double* begin = mesh.data();
  const double* end = begin + mesh.size();
  if (from < 0 || from >= ntst() || mesh[from] > s) from = 0;
  // Most often s is still in the interval `from` (a caller stepping through
  // increasing times), else the search starts there.
  int j = s < mesh[from + 1] ? from
                             : static_cast<int>(std::upper_bound(begin + from, end, s) - begin) - 1;
  j = std::clamp(j, 0, ntst() - 1);
  *z = (s - mesh[j]) / (mesh[j + 1] - mesh[j]);
  return j;
}

Eigen::VectorXd PeriodicOrbit::Evaluate(double s) const {
  double z = 0.0;
  const int j = Locate(s, &z);
  return nodes.middleCols(j * ncol, ncol + 1) * LagrangeBasis(ncol, z);
}

Eigen::VectorXd PeriodicOrbit::Derivative(double s) const {
  double z = 0.0;
  const int j = Locate(s, &z);
  return nodes.middleCols(j * ncol, ncol + 1) * LagrangeBasisDerivative(ncol, z) /
         (mesh[j + 1] - mesh[j]);
}

Eigen::VectorXd PeriodicOrbit::UniformMesh(int ntst) {
  return Eigen::VectorXd::LinSpaced(ntst + 1, 0.0, 1.0);
}

namespace {

// Monomial coefficients in z of the interval polynomial from its values at
// the equally spaced nodes: the inverse Vandermonde matrix.
Eigen::MatrixXd MonomialFromNodes(int m) {
  Eigen::MatrixXd V(m + 1, m + 1);
  for (int i = 0; i <= m; ++i)
    for (int p = 0; p <= m; ++p) V(i, p) = std::pow(static_cast<double>(i) / m, p);
  return V.inverse();
}

// p(z), p'(z), p''(z) by Horner's rule.
inline void Horner(const double* a, int m, double z, double* p, double* dp, double* d2p) {
  double v = a[m], d = 0.0, d2 = 0.0;
  for (int i = m - 1; i >= 0; --i) {
    d2 = d2 * z + 2.0 * d;
    d = d * z + v;
    v = v * z + a[i];
  }
  *p = v;
  *dp = d;
  *d2p = d2;
}

// The largest of sign * p on [0, 1] near z0: Newton on p' from z0, kept in
// [0, 1], compared with the value at z0.
double RefineExtreme(const double* a, int m, double z0, double sign) {
  double p, dp, d2p;
  Horner(a, m, z0, &p, &dp, &d2p);
  double best = sign * p;
  double z = z0;
  for (int it = 0; it < 30; ++it) {
    if (d2p == 0.0) break;
    const double step = dp / d2p;
    z = std::clamp(z - step, 0.0, 1.0);
    Horner(a, m, z, &p, &dp, &d2p);
    best = std::max(best, sign * p);
    if (std::abs(step) < 1e-15) break;
  }
  return best;
}

// The tables MeasureOrbit needs for one degree m, built once per thread:
// the values at 2m + 1 equally spaced samples of an interval and at its
// m + 1 Gauss points from the m + 1 node values (rows: the weights), the
// Gauss weights, and the monomial coefficients from the node values.
struct MeasureTables {
  Eigen::MatrixXd samples, gauss, monomial;
  Eigen::VectorXd gauss_weights;
  explicit MeasureTables(int m) : samples(2 * m + 1, m + 1), gauss(m + 1, m + 1) {
    for (int q = 0; q <= 2 * m; ++q) {
      Eigen::VectorXd l(m + 1);
      LagrangeWeights(m, static_cast<double>(q) / (2 * m), l.data());
      samples.row(q) = l.transpose();
    }
    Eigen::VectorXd points;
    GaussLegendre(m + 1, &points, &gauss_weights);
    for (int q = 0; q <= m; ++q) {
      Eigen::VectorXd l(m + 1);
      LagrangeWeights(m, points[q], l.data());
      gauss.row(q) = l.transpose();
    }
    monomial = MonomialFromNodes(m);
  }
};

}  // namespace

OrbitMeasures MeasureOrbit(const PeriodicOrbit& orbit) {
  const int n = orbit.dimension(), N = orbit.ntst(), m = orbit.ncol;
  OrbitMeasures out;
  out.minimum.resize(n);
  out.maximum.resize(n);
  thread_local std::array<std::unique_ptr<MeasureTables>, 16> cache;
  std::unique_ptr<MeasureTables> uncached;
  std::unique_ptr<MeasureTables>& slot = m < 16 ? cache[m] : uncached;
  if (!slot) slot = std::make_unique<MeasureTables>(m);
  const MeasureTables& tables = *slot;
  // Samples of every state at once (a node's n values are contiguous, so
  // the loop over states vectorizes): the largest and smallest sample of
  // each state, and where, in the order interval, sample.
  const int samples = 2 * m;
  std::vector<double> best_max(n, -std::numeric_limits<double>::infinity()),
      best_min(n, std::numeric_limits<double>::infinity());
  std::vector<int> max_j(n, 0), min_j(n, 0), max_q(n, 0), min_q(n, 0);
  double sum = 0.0;
  WithDimension(n, [&]<int D>() {
    const int nn = D > 0 ? D : n;
    SmallBuffer<kMaxFixedDimension> buffer(nn);
    double* value = buffer.data();
    // value = sum_i weights[i * step] node_i.
    auto combine = [&](const double* nodes, const double* weights, int step) {
      for (int k = 0; k < nn; ++k) value[k] = 0.0;
      for (int i = 0; i <= m; ++i) {
        const double weight = weights[i * step];
        for (int k = 0; k < nn; ++k) value[k] += weight * nodes[i * nn + k];
      }
    };
    for (int j = 0; j < N; ++j) {
      const double* nodes = orbit.nodes.data() + static_cast<size_t>(j) * m * nn;
      for (int q = 0; q <= samples; ++q) {
        combine(nodes, tables.samples.data() + q, samples + 1);  // row q
        for (int k = 0; k < nn; ++k) {
          if (value[k] > best_max[k]) {
            best_max[k] = value[k];
            max_j[k] = j;
            max_q[k] = q;
          }
          if (value[k] < best_min[k]) {
            best_min[k] = value[k];
            min_j[k] = j;
            min_q[k] = q;
          }
        }
      }
      // Exact quadrature of |u|^2 (degree 2 NCOL) with NCOL + 1 Gauss points.
      const double h = orbit.mesh[j + 1] - orbit.mesh[j];
      for (int q = 0; q <= m; ++q) {
        combine(nodes, tables.gauss.data() + q, m + 1);
        double square = 0.0;
        for (int k = 0; k < nn; ++k) square += value[k] * value[k];
        sum += h * tables.gauss_weights[q] * square;
      }
    }
  });
  out.l2_norm = std::sqrt(sum);
  // Refine from the best sample, in the neighbouring interval too when the
  // sample is a mesh point, on the interval's polynomial in monomial form.
  std::vector<double> a(m + 1);
  auto coefficients = [&](int j, int k) {
    const double* nodes = orbit.nodes.data() + static_cast<size_t>(j) * m * n;
    for (int p = 0; p <= m; ++p) {
      double c = 0.0;
      for (int i = 0; i <= m; ++i) c += tables.monomial(p, i) * nodes[i * n + k];
      a[p] = c;
    }
    return a.data();
  };
  auto refine = [&](int k, int j, int q, double best, double sign) {
    const double z = static_cast<double>(q) / samples;
    double refined = std::max(sign * best, RefineExtreme(coefficients(j, k), m, z, sign));
    if (q == 0) {
      const int prev = (j + N - 1) % N;
      refined = std::max(refined, RefineExtreme(coefficients(prev, k), m, 1.0, sign));
    } else if (q == samples) {
      const int next = (j + 1) % N;
      refined = std::max(refined, RefineExtreme(coefficients(next, k), m, 0.0, sign));
    }
    return sign * refined;
  };
  for (int k = 0; k < n; ++k) {
    out.maximum[k] = refine(k, max_j[k], max_q[k], best_max[k], +1.0);
    out.minimum[k] = refine(k, min_j[k], min_q[k], best_min[k], -1.0);
  }
  return out;
}

PeriodicOrbit Remesh(const PeriodicOrbit& orbit, const Eigen::VectorXd& mesh, int ncol) {
  PeriodicOrbit out;
  out.mesh = mesh;
  out.ncol = ncol > 0 ? ncol : orbit.ncol;
  out.period = orbit.period;
  const int N = static_cast<int>(mesh.size()) - 1;
  const int n = orbit.dimension(), m = orbit.ncol;
  out.nodes.resize(n, N * out.ncol + 1);
  WithDimension(n, [&]<int D>() {
    const int nn = D > 0 ? D : n;
    std::vector<double> weights(m + 1);
    // The new node times increase: each one's old interval is searched for
    // from the previous one's.
    int j = 0;
    for (int c = 0; c < out.nodes.cols() - 1; ++c) {
      double z = 0.0;
      j = orbit.Locate(out.NodeTime(c), &z, j);
      LagrangeWeights(m, z, weights.data());
      const double* nodes = orbit.nodes.data() + static_cast<size_t>(j) * m * nn;
      double* x = out.nodes.col(c).data();
      for (int q = 0; q < nn; ++q) x[q] = weights[0] * nodes[q];
      for (int i = 1; i <= m; ++i)
        for (int q = 0; q < nn; ++q) x[q] += weights[i] * nodes[i * nn + q];
    }
  });
  out.nodes.col(out.nodes.cols() - 1) = out.nodes.col(0);
  return out;
}

PeriodicOrbit DoubleOrbit(const PeriodicOrbit& orbit) {
  const int N = orbit.ntst(), m = orbit.ncol, columns = N * m;
  PeriodicOrbit out;
  out.ncol = m;
  out.period = 2.0 * orbit.period;
  out.mesh.resize(2 * N + 1);
  out.mesh.head(N + 1) = 0.5 * orbit.mesh;
  out.mesh.tail(N + 1) = 0.5 + 0.5 * orbit.mesh.array();
  out.nodes.resize(orbit.dimension(), 2 * columns + 1);
  out.nodes.leftCols(columns) = orbit.nodes.leftCols(columns);
  out.nodes.middleCols(columns, columns + 1) = orbit.nodes;
  out.nodes.col(2 * columns) = out.nodes.col(0);
  return out;
}

PeriodicOrbit OrbitFromTimeSeries(const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                                  int ntst, int ncol) {
  const int count = static_cast<int>(times.size());
  if (count < 8 || states.cols() != count) {
    throw InputError(
        fmt::format("an orbit needs at least 8 samples with one time each (got {} times "
                    "and {} states)",
                    count, states.cols()));
  }
  for (int k = 1; k < count; ++k) {
    if (!(times[k] > times[k - 1]))
      throw InputError(fmt::format("the times of the orbit must increase (sample {}: {} after {})",
                                   k, times[k], times[k - 1]));
  }
  const Eigen::VectorXd range = states.rowwise().maxCoeff() - states.rowwise().minCoeff();
  const double scale = std::max(range.maxCoeff(), 1e-300);
  // One period: the samples up to the first close return to the start, or
  // all of them when the last one closes the orbit.
  int last = count - 1;
  auto distance = [&](int k) { return (states.col(k) - states.col(0)).norm() / scale; };
  if (distance(last) > 0.02) {
    bool left = false;
    int found = -1;
    for (int k = 1; k + 1 < count; ++k) {
      const double d = distance(k);
      if (d > 0.2) left = true;
      if (left && d < 0.05 && d <= distance(k - 1) && d <= distance(k + 1)) {
        found = k;
        break;
      }
    }
    if (found < 0) {
      throw InputError(
          fmt::format("the time series does not close into a periodic orbit: the last "
                      "sample is {:.3g} (relative to the orbit's size) from the first and "
                      "no sample returns near the start; give samples over one period",
                      distance(last)));
    }
    last = found;
  }
  const double period = times[last] - times[0];
  // Periodic cubic Hermite (Catmull-Rom) interpolation.
  const int n = static_cast<int>(states.rows());
  auto sample = [&](int k) -> Eigen::VectorXd {
    k = ((k % last) + last) % last;
    return states.col(k);
  };
  auto time = [&](int k) {
    const int wraps = static_cast<int>(std::floor(static_cast<double>(k) / last));
    const int r = k - wraps * last;
    return times[r] - times[0] + wraps * period;
  };
  auto slope = [&](int k) -> Eigen::VectorXd {
    return (sample(k + 1) - sample(k - 1)) / (time(k + 1) - time(k - 1));
  };
  PeriodicOrbit orbit;
  orbit.mesh = PeriodicOrbit::UniformMesh(ntst);
  orbit.ncol = ncol;
  orbit.period = period;
  orbit.nodes.resize(n, ntst * ncol + 1);
  int k = 0;
  for (int c = 0; c < orbit.node_count(); ++c) {
    const double t = orbit.NodeTime(c) * period;
    while (k + 1 < last && time(k + 1) <= t) ++k;
    const double h = time(k + 1) - time(k);
    const double x = std::clamp((t - time(k)) / h, 0.0, 1.0);
    const double x2 = x * x, x3 = x2 * x;
    orbit.nodes.col(c) = (2 * x3 - 3 * x2 + 1) * sample(k) + (x3 - 2 * x2 + x) * h * slope(k) +
                         (-2 * x3 + 3 * x2) * sample(k + 1) + (x3 - x2) * h * slope(k + 1);
  }
  orbit.nodes.col(orbit.node_count() - 1) = orbit.nodes.col(0);
  return orbit;
}

}  // namespace bifctl
