#include "bifctl/cycles/collocation.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "bifctl/model/errors.hpp"

namespace bifctl {

void GaussLegendre(int count, Eigen::VectorXd* points, Eigen::VectorXd* weights) {
  points->resize(count);
  weights->resize(count);
  for (int k = 0; k < count; ++k) {
    // Newton on the Legendre polynomial P_count from the Tricomi estimate.
    double x = std::cos(M_PI * (k + 0.75) / (count + 0.5));
    double derivative = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int j = 2; j <= count; ++j) {
        const double p2 = ((2 * j - 1) * x * p1 - (j - 1) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      if (count == 1) p0 = 1.0;
      derivative = count * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / derivative;
      x -= dx;
      if (std::abs(dx) < 1e-17) break;
    }
    // Ascending order on [0, 1].
    const int index = count - 1 - k;
    (*points)[index] = 0.5 * (x + 1.0);
    (*weights)[index] = 1.0 / ((1.0 - x * x) * derivative * derivative);
  }
}

void LagrangeWeights(int degree, double z, double* l) {
  // l_i(z) = c_i prod_{j != i} (z - z_j) with c_i = 1 / prod_{j != i} (z_i - z_j),
  // from prefix and suffix products of the factors (no divisions per call).
  constexpr int kMax = 16;
  thread_local std::array<std::array<double, kMax + 1>, kMax + 1> scale{};
  thread_local std::array<bool, kMax + 1> ready{};
  if (degree > kMax) {
    for (int i = 0; i <= degree; ++i) {
      double v = 1.0;
      const double zi = static_cast<double>(i) / degree;
      for (int j = 0; j <= degree; ++j) {
        if (j == i) continue;
        const double zj = static_cast<double>(j) / degree;
        v *= (z - zj) / (zi - zj);
      }
      l[i] = v;
    }
    return;
  }
  auto& c = scale[degree];
  if (!ready[degree]) {
    for (int i = 0; i <= degree; ++i) {
      double d = 1.0;
      for (int j = 0; j <= degree; ++j)
        if (j != i) d *= static_cast<double>(i - j) / degree;
      c[i] = 1.0 / d;
    }
    ready[degree] = true;
  }
  double factor[kMax + 1], prefix[kMax + 2];
  for (int j = 0; j <= degree; ++j) factor[j] = z - static_cast<double>(j) / degree;
  // At a node the weights are exactly that node's unit vector (the products
  // below would give 1 only to a few ulps).
  for (int j = 0; j <= degree; ++j) {
    if (factor[j] == 0.0) {
      for (int i = 0; i <= degree; ++i) l[i] = i == j ? 1.0 : 0.0;
      return;
    }
  }
  prefix[0] = 1.0;
  for (int j = 0; j <= degree; ++j) prefix[j + 1] = prefix[j] * factor[j];
  double suffix = 1.0;
  for (int i = degree; i >= 0; --i) {
    l[i] = c[i] * prefix[i] * suffix;
    suffix *= factor[i];
  }
}

Eigen::VectorXd LagrangeBasis(int degree, double z) {
  Eigen::VectorXd l(degree + 1);
  LagrangeWeights(degree, z, l.data());
  return l;
}

Eigen::VectorXd LagrangeBasisDerivative(int degree, double z) {
  Eigen::VectorXd d(degree + 1);
  for (int i = 0; i <= degree; ++i) {
    const double zi = static_cast<double>(i) / degree;
    double sum = 0.0;
    for (int k = 0; k <= degree; ++k) {
      if (k == i) continue;
      const double zk = static_cast<double>(k) / degree;
      double v = 1.0 / (zi - zk);
      for (int j = 0; j <= degree; ++j) {
        if (j == i || j == k) continue;
        const double zj = static_cast<double>(j) / degree;
        v *= (z - zj) / (zi - zj);
      }
      sum += v;
    }
    d[i] = sum;
  }
  return d;
}

CollocationScheme CollocationScheme::Make(int ncol) {
  if (ncol < kMinColumns || ncol > kMaxColumns) {
    throw InputError(
        fmt::format("NCOL = {}: the number of collocation points per interval must lie "
                    "between {} and {}",
                    ncol, kMinColumns, kMaxColumns));
  }
  CollocationScheme s;
  s.ncol = ncol;
  GaussLegendre(ncol, &s.gauss_points, &s.gauss_weights);
  s.basis.resize(ncol, ncol + 1);
  s.basis_derivative.resize(ncol, ncol + 1);
  for (int k = 0; k < ncol; ++k) {
    s.basis.row(k) = LagrangeBasis(ncol, s.gauss_points[k]).transpose();
    s.basis_derivative.row(k) = LagrangeBasisDerivative(ncol, s.gauss_points[k]).transpose();
  }
  Eigen::VectorXd norm_points;
  GaussLegendre(ncol + 1, &norm_points, &s.norm_weights);
  s.norm_basis.resize(ncol + 1, ncol + 1);
  for (int k = 0; k <= ncol; ++k)
    s.norm_basis.row(k) = LagrangeBasis(ncol, norm_points[k]).transpose();
  return s;
}

}  // namespace bifctl
