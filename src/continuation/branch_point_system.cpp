#include "bifctl/continuation/branch_point_system.hpp"

#include <algorithm>
#include <cmath>

namespace bifctl {

Eigen::MatrixXd ContractedHessian(const Model& model, const OperatingPoint& at, int parameter,
                                  const Eigen::VectorXd& psi) {
  const int n = static_cast<int>(at.x.size());
  const int m = static_cast<int>(at.p.size());
  Eigen::MatrixXd H(n + 1, n + 1);
  const Eigen::VectorXd no_state = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd along_mu = Eigen::VectorXd::Zero(m);
  along_mu[parameter] = 1.0;
  // Column j of d f_x / d mu is D2f[e_j, e_mu].
  const Eigen::MatrixXd dJ_dmu = JacobianDerivative(model, at, no_state, along_mu);
  const Eigen::VectorXd mixed = dJ_dmu.transpose() * psi;
  H.block(0, n, n, 1) = mixed;
  H.block(n, 0, 1, n) = mixed.transpose();
  const Direction d_mu = Direction::Parameter(m, parameter);
  H(n, n) = psi.dot(Derivative(model, at, d_mu, d_mu).real());
  const Eigen::VectorXd no_parameter = Eigen::VectorXd::Zero(m);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[k] = 1.0;
    H.block(0, k, n, 1) = JacobianDerivative(model, at, e, no_parameter).transpose() * psi;
  }
  return H;
}

std::optional<BranchPointSolution> SolveBranchPointSystem(const Model& model,
                                                          const OperatingPoint& base, int parameter,
                                                          const Eigen::VectorXd& guess,
                                                          double tolerance, int max_iterations) {
  const int n = static_cast<int>(base.x.size());
  auto at_y = [&](const Eigen::VectorXd& y) {
    OperatingPoint at = base;
    at.x = y.head(n);
    at.p[parameter] = y[n];
    return at;
  };
  Eigen::VectorXd y = guess;
  // psi: the left singular vector of F_y of the smallest singular value.
  Eigen::MatrixXd Fy = ExtendedJacobian(model, at_y(y), parameter);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Fy, Eigen::ComputeFullU);
  Eigen::VectorXd psi = svd.matrixU().col(n - 1);
  double beta = 0.0;
  const int size = 2 * n + 2;
  Eigen::MatrixXd J(size, size);
  Eigen::VectorXd G(size);
  for (int it = 0; it < max_iterations; ++it) {
    const OperatingPoint at = at_y(y);
    Fy = ExtendedJacobian(model, at, parameter);
    const Eigen::VectorXd f = Rhs(model, at);
    if (!f.allFinite() || !Fy.allFinite()) return std::nullopt;
    G.head(n) = f + beta * psi;
    G.segment(n, n + 1) = Fy.transpose() * psi;
    G[2 * n + 1] = psi.squaredNorm() - 1.0;
    J.setZero();
    J.block(0, 0, n, n + 1) = Fy;
    J.block(0, n + 1, n, 1) = psi;
    J.block(0, n + 2, n, n) = beta * Eigen::MatrixXd::Identity(n, n);
    J.block(n, 0, n + 1, n + 1) = ContractedHessian(model, at, parameter, psi);
    J.block(n, n + 2, n + 1, n) = Fy.transpose();
    J.block(2 * n + 1, n + 2, 1, n) = 2.0 * psi.transpose();
    const Eigen::VectorXd delta = J.partialPivLu().solve(-G);
    if (!delta.allFinite()) return std::nullopt;
    y += delta.head(n + 1);
    beta += delta[n + 1];
    psi += delta.tail(n);
    // All unknowns must settle: where there is no branch point, psi and
    // beta wander while y may stand still.
    const double step = delta.lpNorm<Eigen::Infinity>() /
                        std::max({1.0, y.lpNorm<Eigen::Infinity>(), std::abs(beta)});
    if (step < tolerance) {
      BranchPointSolution s;
      s.y = y;
      s.psi = psi.normalized();
      s.iterations = it + 1;
      return s;
    }
  }
  return std::nullopt;
}

}  // namespace bifctl
