#include "bifctl/cycles/mesh_adaptation.hpp"

#include <algorithm>
#include <cmath>

namespace bifctl {

Eigen::VectorXd EquidistributionFunction(const PeriodicOrbit& orbit) {
  const int N = orbit.ntst(), m = orbit.ncol, n = orbit.dimension();
  // Weights of the NCOL-th derivative of the Lagrange interpolant on the
  // nodes i / m of z in [0, 1]: m! / prod_{k != i} (z_i - z_k).
  Eigen::VectorXd weights(m + 1);
  double factorial = 1.0;
  for (int k = 2; k <= m; ++k) factorial *= k;
  for (int i = 0; i <= m; ++i) {
    double product = 1.0;
    for (int k = 0; k <= m; ++k)
      if (k != i) product *= static_cast<double>(i - k) / m;
    weights[i] = factorial / product;
  }
  Eigen::VectorXd h(N);
  for (int j = 0; j < N; ++j) h[j] = orbit.mesh[j + 1] - orbit.mesh[j];
  Eigen::MatrixXd high(n, N);  // D_j: the NCOL-th derivative on interval j
  for (int j = 0; j < N; ++j)
    high.col(j) = orbit.nodes.middleCols(j * m, m + 1) * weights / std::pow(h[j], m);
  Eigen::VectorXd eqf(N + 1);
  const double scale = std::max(1.0, orbit.nodes.cwiseAbs().maxCoeff());
  if (high.cwiseAbs().maxCoeff() <= 1e-14 * scale) {
    for (int j = 0; j <= N; ++j) eqf[j] = j;
    return eqf;
  }
  // (NCOL+1)-st derivative between intervals j and j+1 (periodic).
  Eigen::MatrixXd next(n, N);
  for (int j = 0; j < N; ++j) {
    const int jp = (j + 1) % N;
    next.col(j) = (high.col(jp) - high.col(j)) / (0.5 * (h[j] + h[jp]));
  }
  const double power = 1.0 / (m + 1.0);
  eqf[0] = 0.0;
  for (int j = 0; j < N; ++j) {
    const int jm = (j + N - 1) % N;
    double e = 0.0;
    for (int i = 0; i < n; ++i)
      e += std::pow(std::abs(next(i, jm)), power) + std::pow(std::abs(next(i, j)), power);
    eqf[j + 1] = eqf[j] + h[j] * e;
  }
  return eqf;
}

Eigen::VectorXd EquidistributedMesh(const PeriodicOrbit& orbit, int ntst) {
  const Eigen::VectorXd eqf = EquidistributionFunction(orbit);
  const int N = orbit.ntst();
  Eigen::VectorXd mesh(ntst + 1);
  mesh[0] = 0.0;
  mesh[ntst] = 1.0;
  const double total = eqf[N];
  int j = 0;
  for (int k = 1; k < ntst; ++k) {
    const double target = total * k / ntst;
    while (j + 1 < N && eqf[j + 1] < target) ++j;
    const double width = eqf[j + 1] - eqf[j];
    const double fraction = width > 0 ? (target - eqf[j]) / width : 0.5;
    mesh[k] = orbit.mesh[j] + std::clamp(fraction, 0.0, 1.0) * (orbit.mesh[j + 1] - orbit.mesh[j]);
  }
  // Guard against coincident points from a degenerate estimate.
  for (int k = 1; k <= ntst; ++k) {
    if (!(mesh[k] > mesh[k - 1])) return PeriodicOrbit::UniformMesh(ntst);
  }
  return mesh;
}

}  // namespace bifctl
