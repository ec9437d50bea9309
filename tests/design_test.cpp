#include "bifctl/control/design.hpp"

#include <gtest/gtest.h>

#include "bifctl/control/closed_loop.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

// Planar Hopf normal form with an input on x: l gamma = 1/2, and u = K x^3
// gives beta2 = -2 + (3/2) Re(l gamma) K = -2 + 0.75 K (math notes).
constexpr const char* kControllable = R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[inputs]
u = 0
[equations]
x = "mu*x - y - x*(x^2 + y^2) + u"
y = "x + mu*y - y*(x^2 + y^2)"
)toml";

// The input drives a stable third state w that enters x' through x*w: the
// critical mode is uncontrollable (l gamma = 0). By hand, u = K x^2 gives
// beta2 = -2 + (11/20) K, and condition (3.7) = 11/40.
constexpr const char* kUncontrollable = R"toml(
[states]
x = 0.0
y = 0.0
w = 0.0
[parameters]
mu = 0.0
[inputs]
u = 0
[equations]
x = "mu*x - y - x*(x^2 + y^2) + x*w"
y = "x + mu*y - y*(x^2 + y^2)"
w = "-w + u"
)toml";

DesignOptions Options(std::vector<std::string> inputs, std::vector<std::string> measured,
                      std::vector<TermKind> terms, double target) {
  DesignOptions o;
  o.inputs = std::move(inputs);
  o.measured = std::move(measured);
  o.terms = std::move(terms);
  o.goal.beta2 = target;
  return o;
}

TEST(Design, ControllablePlanarCaseCubicGainIsClosedForm) {
  auto model = ModelFromText(kControllable);
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "mu", 0.0), 0,
                                         Options({"u"}, {"x"}, {TermKind::kCubic}, -5.0));
  ASSERT_EQ(d.status, DesignStatus::kSolved) << d.message;
  ASSERT_EQ(d.series.inputs.size(), 1u);
  EXPECT_NEAR(d.series.inputs[0].l_gamma.real(), 0.5, 1e-14);
  EXPECT_NEAR(d.series.inputs[0].l_gamma.imag(), 0.0, 1e-14);
  ASSERT_EQ(d.law.monomials.size(), 1u);
  EXPECT_NEAR(d.beta2_of_gains.linear[0], 0.75, 1e-12);
  EXPECT_NEAR(d.law.gains[0], -4.0, 1e-12);  // -2 + 0.75 K = -5
  EXPECT_NEAR(d.closed_loop_beta2, -5.0, 1e-12);
}

TEST(Design, UncontrollableCaseQuadraticGainThroughCondition37) {
  auto model = ModelFromText(kUncontrollable);
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "mu", 0.0), 0,
                                         Options({"u"}, {"x"}, {TermKind::kQuadratic}, -3.1));
  ASSERT_EQ(d.status, DesignStatus::kSolved) << d.message;
  EXPECT_NEAR(std::abs(d.series.inputs[0].l_gamma), 0.0, 1e-15);
  EXPECT_NEAR(d.series.inputs[0].condition_3_7, 11.0 / 40.0, 1e-12);
  EXPECT_NEAR(d.beta2_of_gains.linear[0], 11.0 / 20.0, 1e-12);
  EXPECT_NEAR(d.beta2_of_gains.quadratic(0, 0), 0.0, 1e-12);  // linear when l gamma = 0
  EXPECT_NEAR(d.law.gains[0], -2.0, 1e-12);                   // -2 + 0.55 K = -3.1
  EXPECT_NEAR(d.closed_loop_beta2, -3.1, 1e-12);
}

TEST(Design, UncontrollableCaseWithCubicTermsOnlyIsUnreachable) {
  auto model = ModelFromText(kUncontrollable);
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "mu", 0.0), 0,
                                         Options({"u"}, {}, {TermKind::kCubic}, -3.0));
  EXPECT_EQ(d.status, DesignStatus::kUnreachable);
  EXPECT_NE(d.message.find("critical mode uncontrollable"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("every one of its polynomial coefficients is zero"), std::string::npos)
      << d.message;
}

// The math notes' HP115 figures on the yaw-moment input.
TEST(Design, Hp115CubicAndQuadraticYawLawsMatchTheMathNotes) {
  auto model = LoadModel("hp115");
  const OperatingPoint guess = DefaultsWith(*model, "alpha", 0.275);
  HopfDesign cubic =
      DesignHopfControl(model, guess, 0, Options({"dCn"}, {"beta"}, {TermKind::kCubic}, -10.0));
  EXPECT_NEAR(cubic.open_loop.beta2, -2.5548, 1e-4);
  EXPECT_NEAR(cubic.beta2_of_gains.linear[0], -0.6389, 1e-4);
  EXPECT_NEAR(cubic.closed_loop_beta2, -10.0, 1e-10);
  HopfDesign quadratic =
      DesignHopfControl(model, guess, 0, Options({"dCn"}, {"beta"}, {TermKind::kQuadratic}, -10.0));
  EXPECT_NEAR(quadratic.beta2_of_gains.linear[0], 0.0, 1e-10);  // Q0 = 0 here
  EXPECT_NEAR(quadratic.beta2_of_gains.quadratic(0, 0), -3.314, 1e-3);
  EXPECT_NEAR(quadratic.closed_loop_beta2, -10.0, 1e-9);
  EXPECT_GT(quadratic.law.gains[0], 0.0);  // of the pair +-K, the positive one
}

// Several inputs and all monomials: the smallest gains in the 2-norm, and
// the closed loop (analysed from scratch) has the target.
TEST(Design, Hp115BothInputsAllMonomialsReachFourTimesBeta2) {
  auto model = LoadModel("hp115");
  DesignOptions o = Options({"dCl", "dCn"}, {}, {TermKind::kQuadratic, TermKind::kCubic}, 0);
  o.goal.beta2 = 4 * -2.554827383;
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0, o);
  ASSERT_EQ(d.status, DesignStatus::kSolved) << d.message;
  EXPECT_EQ(d.law.monomials.size(), 2u * (10 + 20));
  EXPECT_NEAR(d.closed_loop_beta2, o.goal.beta2, 1e-9);
  EXPECT_NEAR(d.predicted_beta2, d.closed_loop_beta2, 1e-9);
  // Minimum norm: any other solution on the target is no smaller; compare
  // with the cubic-beta-only solution on dCn.
  const HopfDesign single =
      DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0,
                        Options({"dCn"}, {"beta"}, {TermKind::kCubic}, o.goal.beta2));
  EXPECT_LT(d.law.gains.norm(), std::abs(single.law.gains[0]));
}

TEST(Design, AmplitudeGoalGivesTheBeta2OfTheNormalForm) {
  auto model = LoadModel("hp115");
  DesignOptions o = Options({"dCn"}, {"beta"}, {TermKind::kCubic}, 0);
  o.goal.kind = DesignGoalKind::kAmplitude;
  o.goal.amplitude = 0.02;
  o.goal.distance = -0.025;
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0, o);
  ASSERT_EQ(d.status, DesignStatus::kSolved);
  // eps^2 = dmu / mu2 with mu2 = -beta2/(2 alpha').
  const double mu2 = -d.closed_loop_beta2 / (2 * d.open_loop.transversality);
  EXPECT_NEAR(std::sqrt(-0.025 / mu2), 0.02, 1e-10);
  o.goal.distance = +0.025;  // the side without stable orbits
  EXPECT_THROW(DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0, o), InputError);
}

TEST(Design, SubcriticalHp115MadeSupercritical) {
  auto model = LoadModel("hp115");
  OperatingPoint guess = DefaultsWith(*model, "alpha", 0.275);
  guess.p[model->info().ParameterIndex("n3")] = -10;
  const HopfDesign d =
      DesignHopfControl(model, guess, 0, Options({"dCn"}, {"beta"}, {TermKind::kCubic}, -2.0));
  EXPECT_GT(d.open_loop.beta2, 5.0);
  EXPECT_NEAR(d.closed_loop_beta2, -2.0, 1e-10);
}

TEST(Design, WashoutKeepsTheHopfPointAndReachesTheTarget) {
  auto model = LoadModel("hp115");
  DesignOptions o = Options({"dCn"}, {"beta"}, {TermKind::kCubic}, -6.0);
  o.washout = 0.5;
  const HopfDesign d = DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0, o);
  ASSERT_EQ(d.status, DesignStatus::kSolved);
  EXPECT_NEAR(d.open_loop.mu_c, 0.2753014971813611, 1e-10);
  EXPECT_NEAR(d.open_loop.beta2, -2.554827383, 1e-8);  // filters do not change it
  EXPECT_EQ(d.design_model->info().state_count(), 5);
  EXPECT_NEAR(d.closed_loop_beta2, -6.0, 1e-10);
  o.washout = -1.0;
  EXPECT_THROW(DesignHopfControl(model, DefaultsWith(*model, "alpha", 0.275), 0, o), InputError);
}

TEST(Design, ScheduleFollowsTheHopfPointInASecondParameter) {
  auto model = LoadModel("hp115");
  const ScheduledDesign s = DesignHopfSchedule(
      model, DefaultsWith(*model, "alpha", 0.275), 0, model->info().ParameterIndex("V"),
      {65.0, 71.25, 80.0}, Options({"dCn"}, {"beta"}, {TermKind::kCubic}, -8.0));
  ASSERT_EQ(s.designs.size(), 3u);
  EXPECT_NEAR(s.designs[1].open_loop.mu_c, 0.2753014971813611, 1e-10);
  for (const auto& d : s.designs) EXPECT_NEAR(d.closed_loop_beta2, -8.0, 1e-9);
  EXPECT_NE(s.designs[0].open_loop.mu_c, s.designs[2].open_loop.mu_c);
}

// x' = mu x - x^3 + u at the pitchfork: beta2 = -2 open loop; u = K x^3 adds
// 2 K (beta2 = 2 [2 l Q0(r,a0) + l C0(r,r,r)], C0 gains K).
TEST(Design, PitchforkCubicGain) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
[parameters]
mu = 0.0
[inputs]
u = 0
[equations]
x = "mu*x - x^3 + u"
)toml");
  const StationaryDesign d = DesignStationaryControl(model, DefaultsWith(*model, "mu", 0.0),
                                                     Options({"u"}, {}, {TermKind::kCubic}, -5.0));
  EXPECT_EQ(d.kind, BranchPointKind::kPitchfork);
  EXPECT_NEAR(d.open_loop_coefficient, -2.0, 1e-12);
  EXPECT_NEAR(d.coefficient_of_gains.linear[0], 2.0, 1e-12);
  EXPECT_NEAR(d.law.gains[0], -1.5, 1e-12);
  EXPECT_NEAR(d.closed_loop_coefficient, -5.0, 1e-12);
}

TEST(Design, InvalidOptions) {
  auto model = LoadModel("hp115");
  const OperatingPoint guess = DefaultsWith(*model, "alpha", 0.275);
  EXPECT_THROW(DesignHopfControl(model, guess, 0, Options({}, {}, {TermKind::kCubic}, -5)),
               InputError);
  EXPECT_THROW(DesignHopfControl(model, guess, 0, Options({"dCx"}, {}, {TermKind::kCubic}, -5)),
               InputError);
  EXPECT_THROW(
      DesignHopfControl(model, guess, 0, Options({"dCn"}, {"bta"}, {TermKind::kCubic}, -5)),
      InputError);
  EXPECT_THROW(DesignHopfControl(model, guess, 0, Options({"dCn"}, {}, {TermKind::kLinear}, -5)),
               InputError);
}

}  // namespace
}  // namespace bifctl
