#include "bifctl/control/min_norm.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace bifctl {

namespace {

// argmax of g.z + z^T H z over |z| <= radius, H = V diag(h) V^T.
Eigen::VectorXd BallMaximiser(const Eigen::VectorXd& g, const Eigen::VectorXd& h,
                              const Eigen::MatrixXd& V, double radius) {
  // Maximise <=> minimise g'.z + (1/2) z^T B z with g' = -g, B = -2H.
  const Eigen::VectorXd gp = -(V.transpose() * g);
  const Eigen::VectorXd b = -2.0 * h;  // eigenvalues of B
  const int n = static_cast<int>(b.size());
  const double b_min = b.minCoeff();
  auto z_of = [&](double nu) {
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = -gp[i] / (b[i] + nu);
    return z;
  };
  if (b_min > 0) {
    const Eigen::VectorXd interior = z_of(0.0);
    if (interior.norm() <= radius) return V * interior;
  }
  // |z(nu)| = radius for nu > max(0, -b_min); |z(nu)| decreases in nu.
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  double lo = std::max(0.0, -b_min);
  const double tiny = 1e-14 * scale;
  Eigen::VectorXd at_lo = z_of(lo + tiny);
  if (!(at_lo.norm() > radius) || !at_lo.allFinite()) {
    // Hard case (or interior-on-boundary): the gradient has no component
    // along the extreme eigenvectors; fill the radius along one of them.
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    int extreme = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(b[i] + lo) <= 1e-12 * scale) {
        extreme = i;
      } else {
        z[i] = -gp[i] / (b[i] + lo);
      }
    }
    const double rest = z.squaredNorm();
    if (rest < radius * radius) z[extreme] = std::sqrt(radius * radius - rest);
    return V * z;
  }
  double hi = lo + 1.0;
  while (z_of(hi).norm() > radius) hi = lo + 2 * (hi - lo);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (z_of(mid).norm() > radius ? lo : hi) = mid;
    if (hi - lo <= 1e-15 * std::max(1.0, hi)) break;
  }
  return V * z_of(hi);
}

}  // namespace

MinNormSolution SolveMinNorm(const QuadraticPolynomial& q, double target,
                             const Eigen::VectorXd& weights) {
  MinNormSolution s;
  const int n = static_cast<int>(q.linear.size());
  s.gains = Eigen::VectorXd::Zero(n);
  const double gap = target - q.constant;
  if (gap == 0.0) {
    s.reachable = true;
    return s;
  }
  // Scaled problem in z = W K; maximise sign * (q - c0) towards the target.
  const Eigen::VectorXd w_inv = weights.cwiseInverse();
  const double sign = gap > 0 ? 1.0 : -1.0;
  const Eigen::VectorXd g = sign * w_inv.cwiseProduct(q.linear);
  const Eigen::MatrixXd H = sign * (w_inv.asDiagonal() * q.quadratic * w_inv.asDiagonal());
  const double wanted = std::abs(gap);
  const double size = g.norm() + H.norm();
  if (size <= 1e-14 * std::max(1.0, std::abs(q.constant))) {
    s.why =
        "no allowed term changes the coefficient (every one of its "
        "polynomial coefficients is zero)";
    return s;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()));
  const Eigen::VectorXd h = eig.eigenvalues();
  const Eigen::MatrixXd& V = eig.eigenvectors();
  auto best = [&](double radius) {
    const Eigen::VectorXd z = BallMaximiser(g, h, V, radius);
    return std::make_pair(g.dot(z) + z.dot(H * z), z);
  };
  // Grow the radius until the target is within reach.
  double hi = std::max(1e-8, wanted / std::max(g.norm(), 1e-300));
  if (!std::isfinite(hi)) hi = 1.0;
  hi = std::min(hi, 1.0);
  while (best(hi).first < wanted) {
    hi *= 2;
    if (hi > 1e12) {
      s.why = fmt::format(
          "the allowed terms can only move the coefficient {} from {:.6g} "
          "(the quadratic terms' curvature has the wrong sign and the "
          "linear ones vanish)",
          sign > 0 ? "down" : "up", q.constant);
      return s;
    }
  }
  double lo = 0.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (best(mid).first < wanted ? lo : hi) = mid;
  }
  Eigen::VectorXd z = best(hi).second;
  // Polish on the sphere: scale so that the target is met to rounding.
  for (int it = 0; it < 50; ++it) {
    const double value = g.dot(z) + z.dot(H * z);
    const double slope = g.dot(z) + 2 * z.dot(H * z);  // d/dt at t = 1 of q(t z)
    if (slope == 0.0 || std::abs(value - wanted) <= 1e-15 * wanted) break;
    z *= 1.0 + (wanted - value) / slope;
  }
  // A sign convention for symmetric solutions (K and -K): first nonzero > 0
  // when the linear part vanishes.
  if (g.norm() == 0.0) {
    for (int i = 0; i < n; ++i)
      if (std::abs(z[i]) > 1e-12 * z.norm()) {
        if (z[i] < 0) z = -z;
        break;
      }
  }
  s.gains = w_inv.cwiseProduct(z);
  s.reachable = true;
  return s;
}

}  // namespace bifctl
