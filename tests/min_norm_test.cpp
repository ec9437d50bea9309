#include "bifctl/control/min_norm.hpp"

#include <gtest/gtest.h>

namespace bifctl {
namespace {

QuadraticPolynomial Poly(double c0, Eigen::VectorXd c, Eigen::MatrixXd h) {
  return {c0, std::move(c), std::move(h)};
}

TEST(MinNorm, LinearConstraintIsTheProjection) {
  // min |K| s.t. 1 + 3 K1 + 4 K2 = 26: K = 25 (3, 4)/25 = (3, 4).
  const auto q = Poly(1, Eigen::Vector2d(3, 4), Eigen::Matrix2d::Zero());
  const MinNormSolution s = SolveMinNorm(q, 26, Eigen::Vector2d::Ones());
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(s.gains[0], 3, 1e-12);
  EXPECT_NEAR(s.gains[1], 4, 1e-12);
}

TEST(MinNorm, WeightsShiftTheEffortToCheapGains) {
  // Weight 2 on K1: minimise 4 K1^2 + K2^2 on 3 K1 + 4 K2 = 25.
  const auto q = Poly(0, Eigen::Vector2d(3, 4), Eigen::Matrix2d::Zero());
  const MinNormSolution s = SolveMinNorm(q, 25, Eigen::Vector2d(2, 1));
  ASSERT_TRUE(s.reachable);
  // Lagrange: K = lambda W^-2 c = lambda (3/4, 4), 3 (3/4) lambda + 16 lambda = 25.
  const double lambda = 25 / (9.0 / 4 + 16);
  EXPECT_NEAR(s.gains[0], 0.75 * lambda, 1e-12);
  EXPECT_NEAR(s.gains[1], 4 * lambda, 1e-12);
}

TEST(MinNorm, PureQuadraticHardCase) {
  // q = -2.555 - 3.314 K^2 (HP115 with u = K beta^2): K = sqrt(7.665/3.314).
  Eigen::MatrixXd h(1, 1);
  h << -3.314;
  const auto q = Poly(-2.555, Eigen::VectorXd::Zero(1), h);
  const MinNormSolution s = SolveMinNorm(q, -10.22, Eigen::VectorXd::Ones(1));
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(s.gains[0], std::sqrt(7.665 / 3.314), 1e-12);
  // The other direction is impossible: -3.314 K^2 cannot raise q.
  const MinNormSolution up = SolveMinNorm(q, 0.0, Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(up.reachable);
  EXPECT_NE(up.why.find("can only move the coefficient down"), std::string::npos) << up.why;
}

TEST(MinNorm, IndefiniteQuadraticPicksTheCheapestDirection) {
  // q = K1^2 - 4 K2^2: lowering by 4 costs |K2| = 1, raising by 4 costs |K1| = 2.
  const auto q = Poly(0, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, -4).asDiagonal());
  MinNormSolution s = SolveMinNorm(q, -4, Eigen::Vector2d::Ones());
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(std::abs(s.gains[1]), 1.0, 1e-10);
  EXPECT_NEAR(s.gains[0], 0.0, 1e-10);
  s = SolveMinNorm(q, 4, Eigen::Vector2d::Ones());
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(std::abs(s.gains[0]), 2.0, 1e-10);
}

TEST(MinNorm, MixedLinearAndQuadraticMatchesBruteForce) {
  Eigen::Matrix2d h;
  h << -1.0, 0.3, 0.3, 0.5;
  const auto q = Poly(-1, Eigen::Vector2d(0.4, -0.2), h);
  const double target = -3;
  const MinNormSolution s = SolveMinNorm(q, target, Eigen::Vector2d::Ones());
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(q.Evaluate(s.gains), target, 1e-12);
  // No point on a fine circle of smaller radius reaches the target.
  const double radius = s.gains.norm();
  double best = 1e300;
  for (int i = 0; i < 100000; ++i) {
    const double t = 2 * M_PI * i / 100000;
    best = std::min(best, q.Evaluate(0.999 * radius * Eigen::Vector2d(std::cos(t), std::sin(t))));
  }
  EXPECT_GT(best, target);
}

TEST(MinNorm, NothingActsIsUnreachable) {
  const auto q = Poly(-1, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero());
  const MinNormSolution s = SolveMinNorm(q, -2, Eigen::Vector2d::Ones());
  EXPECT_FALSE(s.reachable);
}

}  // namespace
}  // namespace bifctl
