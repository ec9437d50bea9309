#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/twoparam/hopf_curve.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

// The Bogdanov-Takens normal form x' = y, y' = b1 + b2 y + x^2 - x y: on the
// equilibrium (x0, 0) the trace is b2 - x0 and the determinant -2 x0, so the
// curve where the trace vanishes is (b1, b2) = (-x0^2, x0), kappa = -2 x0: a
// Hopf curve (omega^2 = -2 x0) for x0 < 0, through the Bogdanov-Takens point
// at the origin, and a curve of neutral saddles for x0 > 0.
TEST(HopfCurve, BogdanovTakensNormalFormThroughTheBTPoint) {
  auto model = ModelFromText(R"toml(
[states]
x = -0.5
y = 0.0
[parameters]
b1 = -0.25
b2 = -0.5
[equations]
x = "y"
y = "b1 + b2*y + x^2 - x*y"
)toml");
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 1);
  EXPECT_NEAR(h.mu_c, -0.5, 1e-12);
  HopfCurveProblem problem(model, at, {0, 1}, h.point, h.r, h.l);
  const Eigen::VectorXd start = problem.Pack(h.point, h.omega * h.omega);
  EXPECT_NEAR(start[4], 1.0, 1e-12);  // kappa = -2 x0
  CurveOptions o;
  o.max_step = 0.05;
  o.bounds = {{0, -0.8, 0.6, "x"}};
  Eigen::VectorXd direction = Eigen::VectorXd::Zero(5);
  direction[0] = 1.0;  // towards x0 = 0
  const Curve curve = ContinueCurve(&problem, start, direction, o);
  ASSERT_EQ(curve.termination, CurveTermination::kBound) << curve.message;
  EXPECT_NEAR(curve.points.back().z[0], 0.6, 1e-12);
  for (const CurvePoint& p : curve.points) {
    const double x0 = p.z[0];
    EXPECT_NEAR(p.z[1], 0.0, 1e-12);
    EXPECT_NEAR(p.z[2], -x0 * x0, 1e-10) << x0;
    EXPECT_NEAR(p.z[3], x0, 1e-10) << x0;
    EXPECT_NEAR(HopfCurveProblem::Kappa(p.z), -2 * x0, 1e-10) << x0;
  }
}

// HP115: the Hopf point does not move with n3 (docs/hp115.md), so its curve
// in (alpha, n3) is the line alpha = alpha_c.
TEST(HopfCurve, Hp115HopfPointDoesNotMoveWithN3) {
  auto model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const int n3 = model->info().ParameterIndex("n3");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.275), alpha);
  HopfCurveProblem problem(model, h.point, {alpha, n3}, h.point, h.r, h.l);
  const Eigen::VectorXd start = problem.Pack(h.point, h.omega * h.omega);
  const int n = model->info().state_count();
  CurveOptions o;
  o.max_step = 0.5;
  o.bounds = {{n + 1, -10.0, 5.0, "n3"}};
  Eigen::VectorXd direction = Eigen::VectorXd::Zero(start.size());
  direction[n + 1] = -1.0;
  const Curve curve = ContinueCurve(&problem, start, direction, o);
  ASSERT_EQ(curve.termination, CurveTermination::kBound) << curve.message;
  EXPECT_NEAR(curve.points.back().z[n + 1], -10.0, 1e-12);
  for (const CurvePoint& p : curve.points) {
    EXPECT_NEAR(p.z[n], h.mu_c, 1e-11);
    EXPECT_NEAR(std::sqrt(HopfCurveProblem::Kappa(p.z)), h.omega, 1e-11);
  }
}

}  // namespace
}  // namespace bifctl
