// The normal form of a period doubling by periodic normalisation, on an orbit
// where it is known in closed form, and its sign against the period-doubled
// branch of the Roessler orbits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_normal_forms.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using std::numbers::pi;
using testing::DefaultsWith;

// The unit circle of period 2 pi, whose transverse plane turns half a
// revolution per period: in the turned frame q = R(-phi / 2) w (w1 = rho - 1,
// w2 = Z) the dynamics is q1' = l1 q1 + gamma q1^3, q2' = -q2, decoupled. So
// x = x0(phi) + w1 (cos phi, sin phi, 0) + w2 e_z is exactly the centre
// manifold's parametrisation with xi proportional to q1: d tau / dt = 1
// (a = 0) and, with int_0^T |v|^2 dt = 1 (v = R(phi / 2) e1 / sqrt(2 pi)),
// d xi / dt = (gamma / (2 pi)) xi^3, c = gamma / (2 pi). R(phi / 2)
// (gamma q1^3, 0) is written with the full angle: C^4, C^3 S, ... (C, S the
// cosine and sine of phi / 2) as polynomials in cos phi, sin phi, cos 2 phi
// and sin 2 phi.
constexpr const char* kTwistedCubic = R"toml(
[states]
X = 1.0
Y = 0.0
Z = 0.0
[parameters]
m1 = 0.0
gamma = -0.7
[definitions]
rho = "sqrt(X^2 + Y^2)"
c = "X / rho"
s = "Y / rho"
c2 = "c^2 - s^2"
s2 = "2*s*c"
w1 = "rho - 1"
w2 = "Z"
l1 = "m1"
l2 = "-1"
p = "(l1 + l2) / 2"
r = "(l1 - l2) / 2"
C4 = "(3 + 4*c + c2) / 8"
C3S = "(2*s + s2) / 8"
C2S2 = "(1 - c2) / 8"
CS3 = "(2*s - s2) / 8"
S4 = "(3 - 4*c + c2) / 8"
g1 = "p*w1 - w2/2 + r*(c*w1 + s*w2) + gamma*(C4*w1^3 + 3*C3S*w1^2*w2 + 3*C2S2*w1*w2^2 + CS3*w2^3)"
g2 = "p*w2 + w1/2 + r*(s*w1 - c*w2) + gamma*(C3S*w1^3 + 3*C2S2*w1^2*w2 + 3*CS3*w1*w2^2 + S4*w2^3)"
[equations]
X = "c*g1 - Y"
Y = "s*g1 + X"
Z = "g2"
)toml";

PeriodicOrbit UnitCircle(int ntst, int ncol) {
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(ntst);
  o.ncol = ncol;
  o.period = 2 * pi;
  o.nodes = Eigen::MatrixXd::Zero(3, ntst * ncol + 1);
  for (int c = 0; c < o.node_count(); ++c) {
    o.nodes(0, c) = std::cos(2 * pi * o.NodeTime(c));
    o.nodes(1, c) = std::sin(2 * pi * o.NodeTime(c));
  }
  return o;
}

TEST(PeriodDoublingNormalForm, TwistedOrbitInClosedForm) {
  auto model = testing::ModelFromText(kTwistedCubic);
  for (double gamma : {-0.7, 0.4}) {
    OperatingPoint at = DefaultsWith(*model, "gamma", gamma);
    const PeriodDoublingNormalForm nf =
        ComputePeriodDoublingNormalForm(*model, at, UnitCircle(40, 4));
    EXPECT_NEAR(nf.c, gamma / (2 * pi), 1e-9) << "gamma = " << gamma;
    EXPECT_NEAR(nf.a, 0.0, 1e-9);
    EXPECT_NEAR(nf.a_check, nf.a, 1e-9);
    EXPECT_FALSE(nf.degenerate());
    EXPECT_EQ(nf.Verdict().rfind(gamma < 0 ? "supercritical" : "subcritical", 0), 0u);
  }
  // gamma = 0: a generalised period doubling, flagged as such.
  const PeriodDoublingNormalForm zero = ComputePeriodDoublingNormalForm(
      *model, DefaultsWith(*model, "gamma", 0.0), UnitCircle(40, 4));
  EXPECT_TRUE(zero.degenerate());
  EXPECT_EQ(zero.Verdict().rfind("degenerate", 0), 0u);
  // Not at a period doubling (l1 = 0.3: the multiplier -exp(0.6 pi)).
  EXPECT_THROW(
      ComputePeriodDoublingNormalForm(*model, DefaultsWith(*model, "m1", 0.3), UnitCircle(40, 4)),
      NumericalError);
}

// On a located period doubling of a branch the normal form comes with the
// point: here as the period-doubled branch confirms, independently, the
// Roessler orbits' period doubling at a = 0.3349 is supercritical: the
// doubled orbits exist beyond it (a > a_PD, where the primary orbits are
// unstable) and are stable there.
TEST(PeriodDoublingNormalForm, RosslerPeriodDoublingIsSupercritical) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/rossler.toml"));
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "a", 0.13), 0);
  CycleOptions o;
  o.ntst = 50;
  o.parameter_min = 0.1;
  o.parameter_max = 0.36;
  o.max_step = 0.1;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  int pd = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kPeriodDoubling) pd = i;
  ASSERT_GE(pd, 0);
  ASSERT_TRUE(b.points[pd].period_doubling.has_value());
  const PeriodDoublingNormalForm& nf = *b.points[pd].period_doubling;
  EXPECT_LT(nf.c, 0.0);
  EXPECT_FALSE(nf.degenerate());
  EXPECT_NEAR(nf.a_check, nf.a, 1e-6 * (1 + std::abs(nf.a)));
  CycleOptions doubled_options = o;
  doubled_options.ntst = 100;
  doubled_options.max_steps = 5;
  const CycleBranch doubled = ContinueCycles(
      model, b.base, 0, StartFromPeriodDoubling(*model, b, pd, doubled_options), doubled_options);
  ASSERT_GE(doubled.points.size(), 3u);
  const CyclePoint& next = doubled.points[2];
  EXPECT_GT(next.parameter, b.points[pd].parameter);
  EXPECT_EQ(next.multipliers.stability, Stability::kStable);
}

// Along the curve of period doublings of the twisted orbit in (m1, gamma),
// m1 = 0, c = gamma / (2 pi) changes sign at gamma = 0: a generalised period
// doubling (GPD), located there.
TEST(PeriodDoublingNormalForm, GeneralisedPeriodDoublingOnTheCurve) {
  auto model = testing::ModelFromText(kTwistedCubic);
  OperatingPoint at = DefaultsWith(*model, "gamma", -0.3);
  at.p[0] = -0.2;
  CycleOptions o;
  o.ntst = 40;
  o.parameter_min = -0.2;
  o.parameter_max = 0.2;
  o.max_step = 0.05;
  const CycleBranch b =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, UnitCircle(40, 4), o), o);
  int pd = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kPeriodDoubling) pd = i;
  ASSERT_GE(pd, 0);
  ASSERT_TRUE(b.points[pd].period_doubling.has_value());
  EXPECT_NEAR(b.points[pd].period_doubling->c, -0.3 / (2 * pi), 1e-9);
  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 1;
  options.second_min = -0.5, options.second_max = 0.4;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, b, pd, 1, options);
  ASSERT_EQ(curve.CountOf(CycleCodimTwoType::kGeneralisedPeriodDoubling), 1);
  for (const CycleCurvePoint& p : curve.points) {
    EXPECT_NEAR(p.first, 0.0, 1e-9);
    ASSERT_TRUE(p.period_doubling.has_value());
    EXPECT_NEAR(p.period_doubling->c, p.second / (2 * pi), 1e-9);
  }
  const CycleCodimTwoPoint& gpd = curve.codim2.front();
  EXPECT_TRUE(gpd.located);
  EXPECT_NEAR(curve.points[gpd.index].second, 0.0, 1e-8);
}

// A circle with a transverse focus Z = Z1 + i Z2, Z' = (l + i omega) Z +
// g Z |Z|^2 (decoupled; the radial direction contracts): the Z plane is the
// centre manifold, exactly, with v = (0, 0, 1, -i) / sqrt(2 T), so Z =
// sqrt(2 / T) xi and d xi / dt = i omega xi + (2 g / T) xi |xi|^2: d = g / pi
// (T = 2 pi), a = 0, theta = 2 pi omega. gr = m2 - 0.6 makes Re d vanish
// at m2 = 0.6: a Chenciner point of the NS curve m1 = m2^2.
constexpr const char* kFocusCubic = R"toml(
[states]
X = 1.0
Y = 0.0
Z1 = 0.0
Z2 = 0.0
[parameters]
m1 = 0.04
m2 = 0.2
gi = 0.25
[definitions]
rho = "sqrt(X^2 + Y^2)"
l = "m1 - m2^2"
omega = "0.2 + 0.1*m2"
gr = "m2 - 0.6"
r2 = "Z1^2 + Z2^2"
[equations]
X = "X*(1 - rho) - Y"
Y = "Y*(1 - rho) + X"
Z1 = "l*Z1 - omega*Z2 + (gr*Z1 - gi*Z2)*r2"
Z2 = "omega*Z1 + l*Z2 + (gi*Z1 + gr*Z2)*r2"
)toml";

PeriodicOrbit CircleOf(int dimension) {
  PeriodicOrbit o = UnitCircle(40, 4);
  o.nodes.conservativeResize(dimension, Eigen::NoChange);
  o.nodes.bottomRows(dimension - 3).setZero();
  o.nodes.row(2).setZero();
  return o;
}

TEST(NeimarkSackerNormalForm, FocusOrbitInClosedForm) {
  auto model = testing::ModelFromText(kFocusCubic);
  for (double m2 : {0.2, 0.9}) {
    OperatingPoint at = DefaultsWith(*model, "m2", m2);
    at.p[0] = m2 * m2;  // on the NS curve
    const NeimarkSackerNormalForm nf = ComputeNeimarkSackerNormalForm(*model, at, CircleOf(4));
    const std::complex<double> g(m2 - 0.6, 0.25);
    EXPECT_NEAR(nf.d.real(), g.real() / pi, 1e-9) << "m2 = " << m2;
    EXPECT_NEAR(nf.d.imag(), g.imag() / pi, 1e-9) << "m2 = " << m2;
    EXPECT_NEAR(nf.a, 0.0, 1e-9);
    EXPECT_NEAR(nf.a_check, 0.0, 1e-9);
    EXPECT_NEAR(nf.theta, 2 * pi * (0.2 + 0.1 * m2), 1e-9);
    EXPECT_EQ(nf.Verdict().rfind(m2 < 0.6 ? "supercritical" : "subcritical", 0), 0u);
  }
  OperatingPoint off = DefaultsWith(*model, "m2", 0.2);
  off.p[0] = 0.3;  // l = 0.26: no multiplier on the unit circle
  EXPECT_THROW(ComputeNeimarkSackerNormalForm(*model, off, CircleOf(4)), NumericalError);
}

TEST(NeimarkSackerNormalForm, ChencinerPointOnTheCurve) {
  auto model = testing::ModelFromText(kFocusCubic);
  OperatingPoint at = DefaultsWith(*model, "m1", 0.0);
  CycleOptions o;
  o.ntst = 40;
  o.parameter_min = 0.0;
  o.parameter_max = 0.1;
  o.max_step = 0.02;
  const CycleBranch b = ContinueCycles(model, at, 0, StartFromOrbit(at, 0, CircleOf(4), o), o);
  int ns = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kNeimarkSacker) ns = i;
  ASSERT_GE(ns, 0);
  ASSERT_TRUE(b.points[ns].neimark_sacker.has_value());
  EXPECT_NEAR(b.points[ns].neimark_sacker->d.real(), -0.4 / pi, 1e-8);
  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 2;
  options.second_min = 0.1, options.second_max = 1.0;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, b, ns, 1, options);
  ASSERT_EQ(curve.CountOf(CycleCodimTwoType::kChenciner), 1);
  EXPECT_EQ(curve.CountOf(CycleCodimTwoType::kResonance14), 1);
  for (const CycleCodimTwoPoint& c : curve.codim2) {
    if (c.type != CycleCodimTwoType::kChenciner) continue;
    EXPECT_TRUE(c.located);
    EXPECT_NEAR(curve.points[c.index].second, 0.6, 1e-8);
  }
  for (const CycleCurvePoint& p : curve.points) {
    ASSERT_TRUE(p.neimark_sacker.has_value());
    EXPECT_NEAR(p.neimark_sacker->d.real(), (p.second - 0.6) / pi, 1e-8);
  }
}

}  // namespace
}  // namespace bifctl
