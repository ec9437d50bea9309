// Two-parameter curves and their codimension-two points against closed
// forms: the Bogdanov-Takens and cusp normal forms, the Bautin normal form,
// decoupled oscillators with a double-Hopf and a zero-Hopf point, HP115.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/model/builtin.hpp"
#include "bifctl/twoparam/two_parameter.hpp"
#include "test_support.hpp"
#include "twoparam_test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

using testing::Box;
using testing::Coefficient;
using testing::OfType;

// x' = y, y' = b1 + b2 y + x^2 + s x y with s = -1: a = 1, b = s at the
// origin. Equilibria (x0, 0) with x0^2 = -b1: the fold curve is b1 = 0, the
// Hopf curve (b1, b2) = (-x0^2, x0) for x0 < 0.
constexpr const char* kBogdanovTakens = R"toml(
[states]
x = -0.5
y = 0.0
[parameters]
b1 = -0.25
b2 = -0.5
[equations]
x = "y"
y = "b1 + b2*y + x^2 - x*y"
)toml";

TEST(TwoParameter, BogdanovTakensPointOnTheHopfCurveWithItsCoefficients) {
  auto model = ModelFromText(kBogdanovTakens);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, OperatingPoint::Defaults(*model), 1);
  const TwoParameterCurve c = ContinueHopfCurve(model, h, {0, 1}, Box(-1, 0.5, -1, 1));
  const auto bt = OfType(c, CodimTwoType::kBogdanovTakens);
  ASSERT_EQ(bt.size(), 1u);
  const CurveSample& at = c.points[bt[0]->index];
  EXPECT_NEAR(at.first, 0.0, 1e-10);
  EXPECT_NEAR(at.second, 0.0, 1e-10);
  EXPECT_NEAR(Coefficient(*bt[0], "a"), 1.0, 1e-9);
  EXPECT_NEAR(Coefficient(*bt[0], "b"), -1.0, 1e-9);
  for (const CurveSample& p : c.points) {
    EXPECT_NEAR(p.first, -p.second * p.second, 1e-10);  // b1 = -x0^2, b2 = x0
    if (p.second < -1e-6) {
      ASSERT_TRUE(p.hopf.has_value()) << p.note;
      EXPECT_NEAR(p.hopf->omega, std::sqrt(-2 * p.second), 1e-10);
    }
  }
  EXPECT_TRUE(c.codim2.size() == 1u);
}

TEST(TwoParameter, BogdanovTakensPointOnTheFoldCurve) {
  auto model = ModelFromText(kBogdanovTakens);
  OperatingPoint fold = OperatingPoint::Defaults(*model);
  fold.x << 0.0, 0.0;
  fold.p << 0.0, -0.5;
  const TwoParameterCurve c = ContinueFoldCurve(model, fold, {0, 1}, Box(-1, 1, -1, 1));
  const auto bt = OfType(c, CodimTwoType::kBogdanovTakens);
  ASSERT_EQ(bt.size(), 1u);
  EXPECT_NEAR(c.points[bt[0]->index].second, 0.0, 1e-10);
  EXPECT_NEAR(Coefficient(*bt[0], "a"), 1.0, 1e-9);
  EXPECT_NEAR(Coefficient(*bt[0], "b"), -1.0, 1e-9);
  for (const CurveSample& p : c.points) EXPECT_NEAR(p.first, 0.0, 1e-12);
  EXPECT_EQ(OfType(c, CodimTwoType::kCusp).size(), 0u);
  EXPECT_NEAR(c.points.front().second, -1.0, 1e-12);
  EXPECT_NEAR(c.points.back().second, 1.0, 1e-12);
}

// x' = b1 + b2 x - x^3: folds on (b1, b2) = (-2 s^3, 3 s^2), a cusp at the
// origin with c = -1 (y' = -y + x^2 adds nothing to it).
TEST(TwoParameter, CuspPointWithItsCoefficient) {
  auto model = ModelFromText(R"toml(
[states]
x = 1.0
y = 1.0
[parameters]
b1 = -2.0
b2 = 3.0
[equations]
x = "b1 + b2*x - x^3"
y = "-y + x^2"
)toml");
  const TwoParameterCurve c =
      ContinueFoldCurve(model, OperatingPoint::Defaults(*model), {0, 1}, Box(-5, 5, -1, 4));
  const auto cusp = OfType(c, CodimTwoType::kCusp);
  ASSERT_EQ(cusp.size(), 1u);
  EXPECT_NEAR(c.points[cusp[0]->index].first, 0.0, 1e-10);
  EXPECT_NEAR(c.points[cusp[0]->index].second, 0.0, 1e-10);
  EXPECT_NEAR(Coefficient(*cusp[0], "c"), -1.0, 1e-10);
  for (const CurveSample& p : c.points) {
    const double s = p.point.x[0];
    EXPECT_NEAR(p.first, -2 * s * s * s, 1e-10);
    EXPECT_NEAR(p.second, 3 * s * s, 1e-10);
  }
}

// The Bautin normal form: the Hopf curve mu = 0 for every c, a generalised
// Hopf point at c = 0, supercritical (beta2 = 2 c < 0) below it.
TEST(TwoParameter, GeneralisedHopfPointOfTheBautinNormalForm) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
  OperatingPoint at = DefaultsWith(*model, "c", -0.5);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 0);
  const TwoParameterCurve c = ContinueHopfCurve(model, h, {0, 1}, Box(-1, 1, -1, 1, 0.1));
  const auto gh = OfType(c, CodimTwoType::kGeneralisedHopf);
  ASSERT_EQ(gh.size(), 1u);
  EXPECT_NEAR(c.points[gh[0]->index].second, 0.0, 1e-10);
  EXPECT_NEAR(c.points[gh[0]->index].first, 0.0, 1e-12);
  EXPECT_NEAR(Coefficient(*gh[0], "l2"), 4 * -1.0, 1e-9);  // d = -1
  for (const CurveSample& p : c.points) {
    ASSERT_TRUE(p.hopf.has_value());
    EXPECT_NEAR(p.hopf->beta2, 2 * p.second, 1e-10);
  }
}

// Two decoupled oscillators, Re lambda = mu1 and mu2: the Hopf curve of the
// first is mu1 = 0 and meets the second's at a double-Hopf point (0, 0); a
// third state z' = mu2 z - z^3 instead gives a zero-Hopf point there.
TEST(TwoParameter, DoubleHopfAndZeroHopfPointsOfDecoupledSystems) {
  auto double_hopf = ModelFromText(R"toml(
[states]
x1 = 0.0
y1 = 0.0
x2 = 0.0
y2 = 0.0
[parameters]
mu1 = 0.0
mu2 = -0.5
[equations]
x1 = "mu1*x1 - y1 - x1*(x1^2 + y1^2)"
y1 = "x1 + mu1*y1 - y1*(x1^2 + y1^2)"
x2 = "mu2*x2 - 2*y2 - x2*(x2^2 + y2^2)"
y2 = "2*x2 + mu2*y2 - y2*(x2^2 + y2^2)"
)toml");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*double_hopf, OperatingPoint::Defaults(*double_hopf), 0);
  const TwoParameterCurve c = ContinueHopfCurve(double_hopf, h, {0, 1}, Box(-1, 1, -1, 1, 0.1));
  const auto hh = OfType(c, CodimTwoType::kDoubleHopf);
  ASSERT_EQ(hh.size(), 1u);
  EXPECT_NEAR(c.points[hh[0]->index].second, 0.0, 1e-10);
  EXPECT_EQ(OfType(c, CodimTwoType::kZeroHopf).size(), 0u);
  auto zero_hopf = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
[parameters]
mu1 = 0.0
mu2 = -0.5
[equations]
x = "mu1*x - y - x*(x^2 + y^2)"
y = "x + mu1*y - y*(x^2 + y^2)"
z = "mu2*z - z^3"
)toml");
  const HopfNormalForm hz =
      ComputeHopfNormalForm(*zero_hopf, OperatingPoint::Defaults(*zero_hopf), 0);
  const TwoParameterCurve cz = ContinueHopfCurve(zero_hopf, hz, {0, 1}, Box(-1, 1, -1, 1, 0.1));
  const auto zh = OfType(cz, CodimTwoType::kZeroHopf);
  ASSERT_EQ(zh.size(), 1u);
  EXPECT_NEAR(cz.points[zh[0]->index].second, 0.0, 1e-10);
  EXPECT_EQ(OfType(cz, CodimTwoType::kDoubleHopf).size(), 0u);
}

// Lorenz-84 (x' = -y^2 - z^2 - a x + a F, y' = x y - b x z - y + G, z' =
// b x y + x z - z, a = 1/4, b = 4) in (F, G): its Hopf curve and its fold
// curve meet at a zero-Hopf point, where the trace -a + 2 (x - 1) of the
// Jacobian vanishes with its determinant, at x = 1 + a/2. There l1 has a
// pole (f_x is singular in h11 = -A^-1 B(q, conj q)) and changes sign
// through it: not a generalised Hopf point (there is none in this box).
// AUTO-07p reports one next to its ZH there (tests/auto07p_twoparam_test).
TEST(TwoParameter, NoGeneralisedHopfPointAtThePoleOfL1AtAZeroHopfPoint) {
  auto model = ModelFromText(R"toml(
[states]
x = 1.0151
y = -0.000458
z = 0.1231
[parameters]
F = 1.0757
G = 0.5
a = 0.25
b = 4.0
[equations]
x = "-y^2 - z^2 - a*x + a*F"
y = "x*y - b*x*z - y + G"
z = "b*x*y + x*z - z"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, OperatingPoint::Defaults(*model), 0);
  EXPECT_NEAR(h.point.p[0], 1.0757563704, 1e-9);
  const TwoParameterCurve c = ContinueHopfCurve(model, h, {0, 1}, Box(0, 3, 0, 2));
  EXPECT_EQ(OfType(c, CodimTwoType::kGeneralisedHopf).size(), 0u);
  const auto zh = OfType(c, CodimTwoType::kZeroHopf);
  ASSERT_EQ(zh.size(), 1u);
  EXPECT_NEAR(c.points[zh[0]->index].point.x[0], 1.125, 1e-10);
  // l1 changes sign across it, through a pole.
  const double before = c.points[zh[0]->index - 2].hopf->l1;
  const double after = c.points[zh[0]->index + 2].hopf->l1;
  EXPECT_LT(before * after, 0.0);
  EXPECT_GT(std::min(std::abs(before), std::abs(after)), 10.0);
}

// HP115 in (alpha, n3): the Hopf point does not move with n3 and beta2 is
// affine in it (docs/hp115.md), vanishing at n3 = -1.3486: the generalised
// Hopf point of the paper's finding, where the boundary turns dangerous.
TEST(TwoParameter, Hp115GeneralisedHopfPointInAlphaAndN3) {
  auto model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const int n3 = model->info().ParameterIndex("n3");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.275), alpha);
  const TwoParameterCurve c = ContinueHopfCurve(model, h, {alpha, n3}, Box(0, 1, -10, 5, 0.5));
  const auto gh = OfType(c, CodimTwoType::kGeneralisedHopf);
  ASSERT_EQ(gh.size(), 1u);
  // From beta2 at n3 = 0 and -10 (affine): the zero.
  auto beta2_at = [&](double value) {
    OperatingPoint at = h.point;
    at.p[n3] = value;
    return ComputeHopfNormalForm(*model, at, alpha).beta2;
  };
  const double b0 = beta2_at(0.0), b10 = beta2_at(-10.0);
  EXPECT_NEAR(c.points[gh[0]->index].second, b0 * 10.0 / (b10 - b0), 1e-8);
  EXPECT_NEAR(c.points[gh[0]->index].first, h.mu_c, 1e-10);
  EXPECT_NEAR(Coefficient(*gh[0], "l1"), 0.0, 1e-8);
  EXPECT_TRUE(std::isfinite(Coefficient(*gh[0], "l2")));
  for (const CurveSample& p : c.points) {
    ASSERT_TRUE(p.hopf.has_value());
    EXPECT_EQ(p.hopf->supercritical(), p.second > c.points[gh[0]->index].second)
        << p.second << " " << p.hopf->beta2;
  }
}

// HP115 in (alpha, V): every point of the Hopf curve is the Hopf point that
// the one-parameter refinement finds at its V, with the same omega and beta2;
// and the curve passes through the critical angles of attack that
// docs/design.md's scheduled design prints (V = 60 .. 80).
TEST(TwoParameter, Hp115HopfCurveInAlphaAndAirspeedAgreesWithOneParameterResults) {
  auto model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const int speed = model->info().ParameterIndex("V");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.275), alpha);
  const TwoParameterCurve c =
      ContinueHopfCurve(model, h, {alpha, speed}, Box(0.1, 0.6, 55, 85, 0.5));
  ASSERT_GT(c.points.size(), 20u);
  int checked = 0;
  for (size_t k = 0; k < c.points.size(); k += 5) {
    const CurveSample& p = c.points[k];
    ASSERT_TRUE(p.hopf.has_value());
    OperatingPoint guess = p.point;
    guess.p[alpha] += 0.002;  // refined from beside the point
    const HopfNormalForm one = ComputeHopfNormalForm(*model, guess, alpha);
    EXPECT_NEAR(one.mu_c, p.first, 1e-10) << p.second;
    EXPECT_NEAR(one.omega, p.hopf->omega, 1e-9) << p.second;
    EXPECT_NEAR(one.beta2, p.hopf->beta2, 1e-8 * (1 + std::abs(one.beta2))) << p.second;
    ++checked;
  }
  EXPECT_GT(checked, 4);
  // alpha_c at V = 60, 70, 80 (docs/design.md, --schedule V=60:80:5):
  // between the two curve points that bracket V, to the curve's resolution.
  const std::pair<double, double> scheduled[] = {
      {60, 0.4029579088}, {70, 0.2853786423}, {80, 0.2212674816}};
  for (const auto& [v, alpha_c] : scheduled) {
    bool bracketed = false;
    for (size_t k = 0; k + 1 < c.points.size(); ++k) {
      const CurveSample &a = c.points[k], &b = c.points[k + 1];
      if ((a.second - v) * (b.second - v) > 0) continue;
      bracketed = true;
      EXPECT_GE(alpha_c, std::min(a.first, b.first) - 1e-12) << v;
      EXPECT_LE(alpha_c, std::max(a.first, b.first) + 1e-12) << v;
    }
    EXPECT_TRUE(bracketed) << v;
  }
}

// The Bautin normal form at its generalised Hopf point: l2 = 4 d exactly
// (x = Re z, y = Im z, |q| = 1); and the same for z' = (mu + i) z + i e
// |z|^2 z + d |z|^4 z (G21 = 4 i e: purely imaginary, which enters h21 and
// h31) after the near-identity change of coordinates x = u + a u^2,
// y = v + b u v, which brings in quadratic, cubic, fourth- and fifth-order
// terms of every kind but leaves the normal form as it is.
TEST(TwoParameter, SecondLyapunovCoefficientOfTheBautinNormalForm) {
  for (double d : {-1.0, 0.5}) {
    auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
    OperatingPoint at = DefaultsWith(*model, "c", 0.0);
    at.p[model->info().ParameterIndex("d")] = d;
    const GeneralisedHopfNormalForm g = ComputeGeneralisedHopfNormalForm(*model, at);
    EXPECT_NEAR(g.omega, 1.0, 1e-14);
    EXPECT_NEAR(g.l1, 0.0, 1e-14);
    EXPECT_NEAR(g.l2, 4 * d, 1e-12) << d;
    auto transformed = ModelFromText(fmt::format(R"toml(
[states]
u = 0.0
v = 0.0
[parameters]
mu = 0.0
d = {}
e = 0.6
a = 0.7
b = -1.3
[definitions]
x = "u + a*u^2"
y = "v + b*u*v"
rho2 = "x^2 + y^2"
g = "mu + d*rho2^2"
w = "1 + e*rho2"
xdot = "g*x - w*y"
ydot = "w*x + g*y"
udot = "xdot/(1 + 2*a*u)"
[equations]
u = "udot"
v = "(ydot - b*v*udot)/(1 + b*u)"
)toml",
                                                 d));
    const GeneralisedHopfNormalForm t =
        ComputeGeneralisedHopfNormalForm(*transformed, OperatingPoint::Defaults(*transformed));
    EXPECT_NEAR(t.l1, 0.0, 1e-12) << d;
    EXPECT_NEAR(t.g21.imag(), 4 * 0.6, 1e-10) << d;
    EXPECT_NEAR(t.l2, 4 * d, 1e-10) << d;
  }
}

// Where l1 != 0, the GH normal form's l1 is the Hopf normal form's.
TEST(TwoParameter, FirstLyapunovCoefficientAgreesWithTheHopfNormalForm) {
  auto model = LoadModel("hp115");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.275),
                                                 model->info().ParameterIndex("alpha"));
  const GeneralisedHopfNormalForm g = ComputeGeneralisedHopfNormalForm(*model, h.point);
  EXPECT_NEAR(g.l1, h.l1, 1e-12 * std::abs(h.l1));
  EXPECT_NEAR(g.omega, h.omega, 1e-12);
}

}  // namespace
}  // namespace bifctl
