#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/twoparam/fold_curve.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::ModelFromText;

// The cusp normal form x' = b1 + b2 x - x^3: its folds lie on
// (x, b1, b2) = (s, -2 s^3, 3 s^2), through the cusp point at s = 0.
constexpr const char* kCusp = R"toml(
[states]
x = 1.0
y = 0.0
[parameters]
b1 = -2.0
b2 = 3.0
[equations]
x = "b1 + b2*x - x^3"
y = "-y + x^2"
)toml";

TEST(FoldCurve, CuspNormalFormFollowsTheClosedForm) {
  auto model = ModelFromText(kCusp);
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  FoldCurveProblem problem(model, at, {0, 1}, at);
  const Eigen::VectorXd start = problem.Pack(at);
  CurveOptions o;
  o.max_step = 0.05;
  o.bounds = {{0, -1.2, 1.2, "x"}};
  // Towards the cusp: x decreasing.
  Eigen::VectorXd direction = Eigen::VectorXd::Zero(start.size());
  direction[0] = -1.0;
  const Curve curve = ContinueCurve(&problem, start, direction, o);
  ASSERT_EQ(curve.termination, CurveTermination::kBound) << curve.message;
  EXPECT_NEAR(curve.points.back().z[0], -1.2, 1e-12);
  ASSERT_GT(curve.points.size(), 20u);
  for (const CurvePoint& p : curve.points) {
    const double s = p.z[0];
    EXPECT_NEAR(p.z[2], -2 * s * s * s, 1e-10) << s;  // b1
    EXPECT_NEAR(p.z[3], 3 * s * s, 1e-10) << s;       // b2
    EXPECT_NEAR(p.z[1], s * s, 1e-10) << s;           // y = x^2
  }
}

TEST(FoldCurve, GradientOfTheFoldConditionIsExact) {
  // Against the closed form: g vanishes where b2 = 3 x^2; its gradient at a
  // fold is parallel to d(b2 - 3 x^2) = (-6 x, 0, 0, 1) (x, y, b1, b2).
  auto model = ModelFromText(kCusp);
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x << 0.7, 0.49;
  at.p << -2 * 0.343, 3 * 0.49;
  FoldCurveProblem problem(model, at, {0, 1}, at);
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  ASSERT_TRUE(problem.Evaluate(problem.Pack(at), &F, &J));
  EXPECT_NEAR(F.norm(), 0.0, 1e-14);
  const Eigen::VectorXd g = J.row(2).transpose();
  EXPECT_NEAR(g[1], 0.0, 1e-14);
  EXPECT_NEAR(g[2], 0.0, 1e-14);
  EXPECT_NEAR(g[0] / g[3], -6 * 0.7, 1e-12);
}

}  // namespace
}  // namespace bifctl
