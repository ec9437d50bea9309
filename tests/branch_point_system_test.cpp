#include "bifctl/continuation/branch_point_system.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::ModelFromText;

// x' = (mu - 1)(x - 2) - (x - 2)^2, y' = -y + (x - 2)^2: a transcritical
// branch point at x = 2, y = 0, mu = 1, away from the origin.
constexpr const char* kTranscritical = R"toml(
[states]
x = 2.0
y = 0.0
[parameters]
mu = 1.0
[equations]
x = "(mu - 1)*(x - 2) - (x - 2)^2"
y = "-y + (x - 2)^2"
)toml";

TEST(BranchPointSystem, ConvergesToATranscriticalPointToRounding) {
  auto model = ModelFromText(kTranscritical);
  const OperatingPoint base = OperatingPoint::Defaults(*model);
  // A point of the trivial branch x = 2 off the branch point, as the
  // continuation would give it.
  Eigen::VectorXd guess(3);
  guess << 2.0, 0.0, 1.0 + 3e-4;
  const auto s = SolveBranchPointSystem(*model, base, 0, guess);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->y[0], 2.0, 1e-14);
  EXPECT_NEAR(s->y[1], 0.0, 1e-14);
  EXPECT_NEAR(s->y[2], 1.0, 1e-14);
  // The left null vector of [f_x f_mu] = [[0, 0, 0], [0, -1, 0]]: e_x.
  EXPECT_NEAR(std::abs(s->psi[0]), 1.0, 1e-14);
  EXPECT_NEAR(s->psi[1], 0.0, 1e-14);
  EXPECT_LE(s->iterations, 8);
}

TEST(BranchPointSystem, ConvergesToAPitchfork) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - x^3"
y = "-2*y + x^2"
)toml");
  Eigen::VectorXd guess(3);
  guess << 0.0, 0.0, -2e-3;
  const auto s = SolveBranchPointSystem(*model, OperatingPoint::Defaults(*model), 0, guess);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->y.norm(), 0.0, 1e-14);
}

TEST(BranchPointSystem, ContractedHessianIsTheClosedForm) {
  auto model = ModelFromText(kTranscritical);
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x << 2.5, 0.3;
  at.p << 1.2;
  Eigen::VectorXd psi(2);
  psi << 0.6, -0.8;
  // D2 f1 = [[-2, 0, 1], [0, 0, 0], [1, 0, 0]] (x, y, mu); D2 f2 = 2 at (x, x).
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(3, 3);
  expected(0, 0) = 0.6 * -2 + -0.8 * 2;
  expected(0, 2) = expected(2, 0) = 0.6;
  const Eigen::MatrixXd H = ContractedHessian(*model, at, 0, psi);
  EXPECT_NEAR((H - expected).norm(), 0.0, 1e-14) << H;
}

TEST(BranchPointSystem, RegularPointIsNoBranchPoint) {
  // f = mu - x^2 has a fold, not a branch point: [f_x f_mu] = [-2x, 1] has
  // full rank everywhere; Newton has no solution to find.
  auto model = ModelFromText(R"toml(
[states]
x = 1.0
[parameters]
mu = 1.0
[equations]
x = "mu - x^2"
)toml");
  Eigen::VectorXd guess(2);
  guess << 0.01, 0.0001;
  EXPECT_FALSE(SolveBranchPointSystem(*model, OperatingPoint::Defaults(*model), 0, guess));
}

}  // namespace
}  // namespace bifctl
