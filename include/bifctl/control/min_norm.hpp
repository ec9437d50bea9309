// The smallest gains that reach a target value of an (at most) quadratic
// polynomial: min ||W K||_2 subject to q(K) = c0 + c.K + K^T H K = target.
// In z = W K this is the smallest sphere on which q reaches the target;
// q's extremes on a ball are trust-region problems, solved exactly from the
// eigendecomposition (including the "hard case"), and the radius by
// bisection.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace bifctl {

struct QuadraticPolynomial {
  double constant = 0.0;
  Eigen::VectorXd linear;
  Eigen::MatrixXd quadratic;  // symmetric
  double Evaluate(const Eigen::VectorXd& k) const {
    return constant + linear.dot(k) + k.dot(quadratic * k);
  }
};

struct MinNormSolution {
  bool reachable = false;
  Eigen::VectorXd gains;
  std::string why;  // when not reachable
};

// weights > 0, one per gain.
MinNormSolution SolveMinNorm(const QuadraticPolynomial& q, double target,
                             const Eigen::VectorXd& weights);

}  // namespace bifctl
