// The normal forms of folds of cycles, period doublings and Neimark-Sacker
// points by periodic normalisation, on orbits where they are known in closed
// form (and, for the fold, in other coordinates), their degenerate points
// located on the curves, and the period doubling's sign against the
// period-doubled branch of the Roessler orbits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_normal_forms.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/builtin.hpp"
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

// Circles r = r0 of r' = g(r) = r p(u), theta' = h(r) = omega + k u, with
// u = r^2 - 1 and p(u) = b1 + b2 u - u^3 (a third, contracting state Z).
// Folds of cycles where p = p' = 0: u0 with b2 = 3 u0^2, b1 = -2 u0^3, a cusp
// of cycles at b1 = b2 = 0. In polar coordinates v = -(h / h') e_r solves
// v' = A v + f (r0 fixed, the angle drifts at h' dr), so r = r0 - xi h / h'
// and d tau / dt = h(r) / h(r0) = 1 - xi; r' = g''(r0) (r - r0)^2 / 2 gives
// d xi / dt = b xi^2 with b = -g''(r0) h / (2 h') = 6 r0^2 u0 (omega + k
// u0) / k (g'' = 4 r0^3 p''(u0) = -24 r0^3 u0 at the fold).
constexpr const char* kFoldCircle = R"toml(
[states]
X = 1.0
Y = 0.0
Z = 0.0
[parameters]
b1 = -0.016
b2 = 0.12
omega = 1.0
k = 0.5
[definitions]
u = "X^2 + Y^2 - 1"
p = "b1 + b2*u - u^3"
h = "omega + k*u"
[equations]
X = "X*p - Y*h"
Y = "Y*p + X*h"
Z = "-Z"
)toml";

// The same system in the coordinates P = X, Q = Y + kappa X^2, W = Z +
// lambda X Y: the normal form does not depend on them.
constexpr const char* kFoldCircleSheared = R"toml(
[states]
P = 1.0
Q = 0.0
W = 0.0
[parameters]
b1 = -0.016
b2 = 0.12
omega = 1.0
k = 0.5
kappa = 0.4
lambda = -0.7
[definitions]
X = "P"
Y = "Q - kappa*P^2"
Z = "W - lambda*X*Y"
u = "X^2 + Y^2 - 1"
p = "b1 + b2*u - u^3"
h = "omega + k*u"
dX = "X*p - Y*h"
dY = "Y*p + X*h"
dZ = "-Z"
[equations]
P = "dX"
Q = "dY + 2*kappa*X*dX"
W = "dZ + lambda*(dX*Y + X*dY)"
)toml";

double FoldCoefficient(double u0, double omega, double k) {
  return 6 * (1 + u0) * u0 * (omega + k * u0) / k;
}

// The circle of radius sqrt(1 + u0), in the sheared coordinates when shear.
PeriodicOrbit FoldCircle(double u0, bool shear) {
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(40);
  o.ncol = 4;
  o.period = 2 * pi / (1.0 + 0.5 * u0);
  o.nodes = Eigen::MatrixXd::Zero(3, 40 * 4 + 1);
  const double r0 = std::sqrt(1 + u0);
  for (int c = 0; c < o.node_count(); ++c) {
    const double x = r0 * std::cos(2 * pi * o.NodeTime(c));
    const double y = r0 * std::sin(2 * pi * o.NodeTime(c));
    o.nodes(0, c) = x;
    o.nodes(1, c) = shear ? y + 0.4 * x * x : y;
    o.nodes(2, c) = shear ? -0.7 * x * y : 0.0;
  }
  return o;
}

OperatingPoint AtFold(const Model& model, double u0) {
  OperatingPoint at = DefaultsWith(model, "b1", -2 * u0 * u0 * u0);
  at.p[1] = 3 * u0 * u0;
  return at;
}

TEST(FoldOfCyclesNormalForm, CircleInClosedFormAndInOtherCoordinates) {
  auto plain = testing::ModelFromText(kFoldCircle);
  auto sheared = testing::ModelFromText(kFoldCircleSheared);
  for (double u0 : {0.2, -0.3}) {
    const double expected = FoldCoefficient(u0, 1.0, 0.5);
    const FoldOfCyclesNormalForm nf =
        ComputeFoldOfCyclesNormalForm(*plain, AtFold(*plain, u0), FoldCircle(u0, false));
    EXPECT_NEAR(nf.b, expected, 1e-8 * std::abs(expected)) << "u0 = " << u0;
    EXPECT_LT(nf.fold_residual, 1e-9);
    EXPECT_FALSE(nf.degenerate());
    EXPECT_EQ(nf.Verdict().rfind(u0 > 0 ? "the shorter-period" : "the longer-period", 0), 0u);
    const FoldOfCyclesNormalForm other =
        ComputeFoldOfCyclesNormalForm(*sheared, AtFold(*sheared, u0), FoldCircle(u0, true));
    EXPECT_NEAR(other.b, expected, 1e-7 * std::abs(expected)) << "u0 = " << u0;
  }
  // Away from the fold (b2 = 0.2 at b1 = -0.016: p'(u) != 0 on the orbit
  // u = 0.2) the multiplier 1 is simple: the Jordan chain is lost, the
  // residual says how far the orbit is from a fold.
  OperatingPoint off = AtFold(*plain, 0.2);
  off.p[1] = 0.2;
  const FoldOfCyclesNormalForm away =
      ComputeFoldOfCyclesNormalForm(*plain, off, FoldCircle(0.2, false));
  EXPECT_GT(away.fold_residual, 1e-3);
}

// A period that does not depend on the amplitude (the Bautin normal form
// with its constant frequency): the multiplier 1 of its folds is semisimple,
// no Jordan chain, no coefficient: an error, and a warning on the branch.
TEST(FoldOfCyclesNormalForm, SemisimpleMultiplierIsRefused) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "c", 0.5), 0);
  CycleOptions o;
  o.ntst = 40;
  o.parameter_min = -0.3;
  o.parameter_max = 0.05;
  o.max_step = 0.05;
  const CycleBranch branch = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  int fold = -1;
  for (int i : branch.special)
    if (branch.points[i].type == CyclePointType::kFold) fold = i;
  ASSERT_GE(fold, 0);
  EXPECT_FALSE(branch.points[fold].fold_of_cycles.has_value());
  bool warned = false;
  for (const std::string& w : branch.warnings) warned |= w.find("semisimple") != std::string::npos;
  EXPECT_TRUE(warned);
  const OperatingPoint at = DefaultsWith(*model, "c", 0.5);
  OperatingPoint at_fold = at;
  at_fold.p[0] = branch.points[fold].parameter;
  EXPECT_THROW(ComputeFoldOfCyclesNormalForm(*model, at_fold, branch.points[fold].orbit),
               NumericalError);
}

// Along the branch of circles from the Hopf point at the origin (b1 = b2 -
// 1) both folds are located with their coefficient; the curve of folds in
// (b1, b2) through one of them passes the cusp of cycles at (0, 0), where b
// changes sign, located there.
TEST(FoldOfCyclesNormalForm, CuspOfCyclesOnTheCurve) {
  auto model = testing::ModelFromText(kFoldCircle);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "b1", -0.88), 0);
  CycleOptions o;
  o.ntst = 40;
  o.parameter_min = -0.9;
  o.parameter_max = 0.1;
  o.max_step = 0.05;
  o.max_steps = 400;
  const CycleBranch branch = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  std::vector<int> folds;
  for (int i : branch.special)
    if (branch.points[i].type == CyclePointType::kFold) folds.push_back(i);
  ASSERT_EQ(folds.size(), 2u);
  for (int i : folds) {
    const CyclePoint& p = branch.points[i];
    const double u0 = p.parameter > 0 ? -0.2 : 0.2;  // b1 = -2 u0^3 at the fold
    EXPECT_NEAR(p.parameter, -2 * u0 * u0 * u0, 1e-7);
    ASSERT_TRUE(p.fold_of_cycles.has_value());
    EXPECT_NEAR(p.fold_of_cycles->b, FoldCoefficient(u0, 1.0, 0.5), 1e-5);
  }
  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 1;
  options.second_min = -0.1, options.second_max = 0.3;
  options.max_step = 0.02;
  const CycleCurve curve = ContinueCycleCurve(model, branch, folds.back(), 1, options);
  ASSERT_GT(curve.points.size(), 10u);
  for (const CycleCurvePoint& p : curve.points) {
    const double u0 = p.first > 0 ? -std::sqrt(p.second / 3) : std::sqrt(p.second / 3);
    EXPECT_NEAR(p.first, -2 * u0 * u0 * u0, 1e-8) << "at b2 = " << p.second;
    ASSERT_TRUE(p.fold_of_cycles.has_value());
    EXPECT_NEAR(p.fold_of_cycles->b, FoldCoefficient(u0, 1.0, 0.5), 1e-6) << "at b2 = " << p.second;
  }
  ASSERT_EQ(curve.CountOf(CycleCodimTwoType::kCuspOfCycles), 1);
  for (const CycleCodimTwoPoint& c : curve.codim2) {
    if (c.type != CycleCodimTwoType::kCuspOfCycles) continue;
    EXPECT_TRUE(c.located);
    EXPECT_NEAR(curve.points[c.index].first, 0.0, 1e-9);
    EXPECT_NEAR(curve.points[c.index].second, 0.0, 1e-6);
    EXPECT_TRUE(curve.points[c.index].fold_of_cycles->degenerate() ||
                std::abs(curve.points[c.index].fold_of_cycles->b) < 1e-5);
  }
}

// Along a branch of orbits through a fold, the normal form predicts the
// multiplier of the critical direction against the period: on the orbit at
// xi it is exp(2 b xi T) and the period T0 / (1 - xi), so d mu / d T = 2 b
// at the fold. HP115's fold of wing-rock orbits at n3 = -1 (no symmetry
// that would make the term int phi*.A v vanish): b against the slope of
// the computed multipliers and periods of the points on both sides.
TEST(FoldOfCyclesNormalForm, Hp115AgainstTheMultipliersAlongTheBranch) {
  ModelPtr model = LoadModel("hp115");
  OperatingPoint at = DefaultsWith(*model, "n3", -1.0);
  at.p[model->info().ParameterIndex("alpha")] = 0.2753;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 0);
  // With steps of 0.004 the two agree to 6e-7, with 0.002 to 6e-8: the
  // parabola's error, O(step^2).
  for (double step : {0.002}) {
    CycleOptions o;
    o.ntst = 50;
    o.parameter_min = 0.25;
    o.parameter_max = 0.3;
    o.max_step = step;
    o.initial_step = step;
    o.max_steps = 2000;
    o.newton_tolerance = 1e-11;
    const CycleBranch branch = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
    int fold = -1;
    for (int i : branch.special)
      if (branch.points[i].type == CyclePointType::kFold) fold = i;
    ASSERT_GT(fold, 0);
    ASSERT_LT(fold + 1, static_cast<int>(branch.points.size()));
    ASSERT_TRUE(branch.points[fold].fold_of_cycles.has_value());
    auto critical = [](const CyclePoint& p) {
      const Eigen::VectorXcd mu = p.multipliers.Nontrivial();
      int best = 0;
      for (int k = 1; k < mu.size(); ++k)
        if (std::abs(mu[k] - 1.0) < std::abs(mu[best] - 1.0)) best = k;
      return mu[best].real();
    };
    // d mu / d T at the fold from the parabola through the fold and its
    // neighbours (the secant of the neighbours alone is the slope at their
    // midpoint, off the fold by a third of the step).
    const CyclePoint& before = branch.points[fold - 1];
    const CyclePoint& after = branch.points[fold + 1];
    const double t0 = before.period(), t1 = branch.points[fold].period(), t2 = after.period();
    const double m0 = critical(before), m1 = critical(branch.points[fold]), m2 = critical(after);
    const double slope = m0 * (t1 - t2) / ((t0 - t1) * (t0 - t2)) +
                         m1 * (2 * t1 - t0 - t2) / ((t1 - t0) * (t1 - t2)) +
                         m2 * (t1 - t0) / ((t2 - t0) * (t2 - t1));
    std::printf("step %g: b = %.10g, slope / 2 = %.10g (periods %.6g %.6g %.6g)\n", step,
                branch.points[fold].fold_of_cycles->b, slope / 2, before.period(),
                branch.points[fold].period(), after.period());
    EXPECT_NEAR(branch.points[fold].fold_of_cycles->b, slope / 2, 1e-6);
  }
}

}  // namespace
}  // namespace bifctl
