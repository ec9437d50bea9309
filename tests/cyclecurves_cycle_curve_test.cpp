// Curves of folds of cycles, period doublings and Neimark-Sacker points in
// two parameters, on systems where they are known in closed form:
// - the Bautin normal form, whose folds of cycles lie on mu = c^2 / (4 d);
// - a "twisted" orbit: the unit circle, with a transverse plane that turns
//   half a revolution per period, so that its multipliers are -exp(2 pi
//   lambda) for the eigenvalues lambda of a 2 x 2 matrix A(m1, m2): period
//   doubling where det A = 0, the 1:2 resonance where the trace vanishes
//   as well (a Jordan block, generic for e != 0; semisimple with k = e = 0,
//   where the defining system of the curve is singular);
// - a circle with a transverse focus of rate l and frequency omega:
//   multipliers exp(2 pi (l +- i omega)), Neimark-Sacker on l = 0 with
//   theta = 2 pi omega, the resonances 1:4 and 1:3 where omega = 1/4, 1/3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using std::numbers::pi;
using testing::DefaultsWith;

// In the frame turned by phi / 2 the transverse plane obeys q' = A q with
// A = [[l1, k], [e, l2]], l1 = m1 - m2^2, l2 = m2 - 1; w = R(phi / 2) q
// obeys w' = (J / 2 + R A R^T) w, with A = p I + q J + r K1 + t K2 (K1, K2
// the reflections diag(1, -1) and [[0, 1], [1, 0]]) and R K1 R^T = cos phi
// K1 + sin phi K2, R K2 R^T = -sin phi K1 + cos phi K2. det A = 0 on m1 =
// m2^2 + k e / (m2 - 1); with k e = -0.04 the trace vanishes there too at
// m2 = 0.8, m1 = 0.84.
constexpr const char* kTwistedOrbit = R"toml(
[states]
X = 1.0
Y = 0.0
Z = 0.0
[parameters]
m1 = 0.0
m2 = 0.5
k = 0.5
e = -0.08
[definitions]
rho = "sqrt(X^2 + Y^2)"
c = "X / rho"
s = "Y / rho"
w1 = "rho - 1"
w2 = "Z"
l1 = "m1 - m2^2"
l2 = "m2 - 1"
p = "(l1 + l2) / 2"
q = "(e - k) / 2 + 0.5"
r = "(l1 - l2) / 2"
t = "(k + e) / 2"
rho1 = "r*c - t*s"
rho2 = "r*s + t*c"
g1 = "p*w1 - q*w2 + rho1*w1 + rho2*w2"
g2 = "p*w2 + q*w1 - rho1*w2 + rho2*w1"
[equations]
X = "c*g1 - Y"
Y = "s*g1 + X"
Z = "g2"
)toml";

// m1 on the curve of period doublings of kTwistedOrbit.
double PeriodDoublingM1(double m2, double ke) { return m2 * m2 + ke / (m2 - 1); }

constexpr const char* kFocusOrbit = R"toml(
[states]
X = 1.0
Y = 0.0
Z1 = 0.0
Z2 = 0.0
[parameters]
m1 = 0.0
m2 = 0.2
[definitions]
rho = "sqrt(X^2 + Y^2)"
l = "m1 - m2^2"
omega = "0.2 + 0.1*m2"
[equations]
X = "X*(1 - rho) - Y"
Y = "Y*(1 - rho) + X"
Z1 = "l*Z1 - omega*Z2"
Z2 = "omega*Z1 + l*Z2"
)toml";

// kFocusOrbit with a third transverse direction, Z3' = (m2 - 1) + Z3^2: the
// orbit sits at Z3 = -sqrt(1 - m2) (stable in Z3) or +sqrt(1 - m2), and the
// two meet in a fold of cycles at m2 = 1 (multiplier exp(4 pi Z3) = 1). The
// NS curve m1 = m2^2 runs into it: a fold-Neimark-Sacker point (LPNS) at
// (1, 1), where it turns back on the other orbits.
constexpr const char* kFocusFoldOrbit = R"toml(
[states]
X = 1.0
Y = 0.0
Z1 = 0.0
Z2 = 0.0
Z3 = 0.0
[parameters]
m1 = 0.0
m2 = 0.7
[definitions]
rho = "sqrt(X^2 + Y^2)"
l = "m1 - m2^2"
omega = "0.2 + 0.1*m2"
[equations]
X = "X*(1 - rho) - Y"
Y = "Y*(1 - rho) + X"
Z1 = "l*Z1 - omega*Z2"
Z2 = "omega*Z1 + l*Z2"
Z3 = "(m2 - 1) + Z3^2"
)toml";

// The unit circle of period 2 pi, X = cos 2 pi s, Y = sin 2 pi s.
PeriodicOrbit UnitCircle(int dimension, int ntst, int ncol) {
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(ntst);
  o.ncol = ncol;
  o.period = 2 * pi;
  o.nodes = Eigen::MatrixXd::Zero(dimension, ntst * ncol + 1);
  for (int c = 0; c < o.node_count(); ++c) {
    const double s = o.NodeTime(c);
    o.nodes(0, c) = std::cos(2 * pi * s);
    o.nodes(1, c) = std::sin(2 * pi * s);
  }
  return o;
}

int FirstOfType(const CycleBranch& b, CyclePointType type) {
  for (int i : b.special)
    if (b.points[i].type == type) return i;
  return -1;
}

CycleOptions Sweep(double from, double to) {
  CycleOptions o;
  o.ntst = 40;
  o.parameter_min = from;
  o.parameter_max = to;
  o.max_step = 0.05;
  o.max_steps = 200;
  return o;
}

TEST(CycleCurve, BautinFoldsOfCyclesInClosedForm) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
  // c = 0.5 > 0 (subcritical), d = -1: the orbits turn at mu = -c^2 / 4.
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "c", 0.5), 0);
  const CycleOptions o = Sweep(-0.3, 0.05);
  const CycleBranch branch = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  const int fold = FirstOfType(branch, CyclePointType::kFold);
  ASSERT_GE(fold, 0);
  EXPECT_NEAR(branch.points[fold].parameter, -0.0625, 1e-7);

  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 1;
  options.second_min = 0.1, options.second_max = 1.2;
  options.max_step = 0.05;
  options.second_values = {0.3, 1.0};  // on both sides of the start, c = 0.5
  const CycleCurve curve = ContinueCycleCurve(model, branch, fold, 1, options);
  EXPECT_EQ(curve.kind, CycleBifurcationKind::kFold);
  ASSERT_GT(curve.points.size(), 15u);
  ASSERT_EQ(curve.ends.size(), 2u);
  for (const auto& [end, why] : curve.ends) EXPECT_EQ(end, CycleCurveTermination::kBound) << why;
  EXPECT_NEAR(curve.points.front().second, 0.1, 1e-9);
  EXPECT_NEAR(curve.points.back().second, 1.2, 1e-9);
  for (const CycleCurvePoint& p : curve.points) {
    const double c = p.second;
    EXPECT_NEAR(p.first, -c * c / 4, 1e-8) << "at c = " << c;
    EXPECT_NEAR(p.period, 2 * pi, 1e-8);
    EXPECT_NEAR(p.measures.Amplitude(0), std::sqrt(c / 2), 1e-6);
    // The multipliers: the trivial one and the fold's, both 1.
    ASSERT_EQ(p.multipliers.values.size(), 2);
    EXPECT_NEAR(std::abs(p.multipliers.Nontrivial()[0] - 1.0), 0.0, 1e-5);
  }
  // The user values, located on the curve, with their orbits.
  std::vector<double> located;
  for (const CycleCurvePoint& p : curve.points) {
    if (!p.user_value) continue;
    located.push_back(p.second);
    EXPECT_NEAR(p.first, -p.second * p.second / 4, 1e-9);
    ASSERT_TRUE(p.orbit.has_value());
    EXPECT_EQ(p.orbit->dimension(), 2);
  }
  ASSERT_EQ(located.size(), 2u);
  EXPECT_NEAR(located[0], 0.3, 1e-9);
  EXPECT_NEAR(located[1], 1.0, 1e-9);
  ASSERT_TRUE(curve.points.front().orbit.has_value());
}

TEST(CycleCurve, PeriodDoublingCurveAndTheOneToTwoResonance) {
  auto model = testing::ModelFromText(kTwistedOrbit);
  const CycleOptions o = Sweep(0.0, 0.5);
  OperatingPoint at = DefaultsWith(*model, "m2", 0.5);
  const CycleBranch branch =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, UnitCircle(3, 40, 4), o), o);
  const int pd = FirstOfType(branch, CyclePointType::kPeriodDoubling);
  ASSERT_GE(pd, 0);
  EXPECT_NEAR(branch.points[pd].parameter, PeriodDoublingM1(0.5, -0.04), 1e-7);

  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 3;
  options.second_min = 0.3, options.second_max = 0.95;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, branch, pd, 1, options);
  EXPECT_EQ(curve.kind, CycleBifurcationKind::kPeriodDoubling);
  ASSERT_GT(curve.points.size(), 15u);
  for (const CycleCurvePoint& p : curve.points) {
    EXPECT_NEAR(p.first, PeriodDoublingM1(p.second, -0.04), 1e-8) << "at m2 = " << p.second;
    EXPECT_NEAR(p.period, 2 * pi, 1e-8);
  }
  for (const auto& c : curve.codim2)
    std::printf("  %s at (%.10g, %.10g)%s %s\n", ToString(c.type).c_str(),
                curve.points[c.index].first, curve.points[c.index].second,
                c.located ? "" : " (not located)", c.note.c_str());
  ASSERT_EQ(curve.codim2.size(), 1u);
  const CycleCodimTwoPoint& r2 = curve.codim2[0];
  EXPECT_EQ(r2.type, CycleCodimTwoType::kResonance12);
  EXPECT_NEAR(curve.points[r2.index].second, 0.8, 1e-7);
  EXPECT_NEAR(curve.points[r2.index].first, 0.84, 1e-7);
  ASSERT_TRUE(curve.points[r2.index].orbit.has_value());
  // Both nontrivial multipliers at -1 there.
  for (const auto& mu : curve.points[r2.index].multipliers.Nontrivial())
    EXPECT_NEAR(std::abs(mu + 1.0), 0.0, 1e-5);
  EXPECT_TRUE(r2.located);
}

// With k = 0 the double multiplier -1 at the resonance is semisimple: two
// independent eigenfunctions, so the curve's defining system is singular
// there. The sign change is still reported, as bracketed and not located.
TEST(CycleCurve, ASemisimpleResonanceIsReportedNotLocated) {
  auto model = testing::ModelFromText(kTwistedOrbit);
  const CycleOptions o = Sweep(0.0, 0.5);
  OperatingPoint at = DefaultsWith(*model, "m2", 0.5);
  at.p[model->info().ParameterIndex("k")] = 0.0;
  at.p[model->info().ParameterIndex("e")] = 0.0;
  const CycleBranch branch =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, UnitCircle(3, 40, 4), o), o);
  const int pd = FirstOfType(branch, CyclePointType::kPeriodDoubling);
  ASSERT_GE(pd, 0);
  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 3;
  options.second_min = 0.3, options.second_max = 1.4;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, branch, pd, 1, options);
  ASSERT_EQ(curve.codim2.size(), 1u);
  EXPECT_EQ(curve.codim2[0].type, CycleCodimTwoType::kResonance12);
  EXPECT_FALSE(curve.codim2[0].located);
  EXPECT_NE(curve.codim2[0].note.find("bracketed"), std::string::npos);
  EXPECT_NEAR(curve.points[curve.codim2[0].index].second, 1.0, 0.05);
  for (const CycleCurvePoint& p : curve.points) EXPECT_NEAR(p.first, p.second * p.second, 1e-8);
}

TEST(CycleCurve, NeimarkSackerCurveWithItsResonances) {
  auto model = testing::ModelFromText(kFocusOrbit);
  const CycleOptions o = Sweep(0.0, 0.2);
  OperatingPoint at = DefaultsWith(*model, "m2", 0.2);
  const CycleBranch branch =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, UnitCircle(4, 40, 4), o), o);
  const int ns = FirstOfType(branch, CyclePointType::kNeimarkSacker);
  ASSERT_GE(ns, 0);
  EXPECT_NEAR(branch.points[ns].parameter, 0.04, 1e-7);

  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 3;
  options.second_min = 0.1, options.second_max = 1.5;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, branch, ns, 1, options);
  EXPECT_EQ(curve.kind, CycleBifurcationKind::kNeimarkSacker);
  for (const CycleCurvePoint& p : curve.points) {
    EXPECT_NEAR(p.first, p.second * p.second, 1e-8) << "at m2 = " << p.second;
    EXPECT_NEAR(p.theta, 2 * pi * (0.2 + 0.1 * p.second), 1e-8);
  }
  // theta = pi / 2 at m2 = 0.5, 2 pi / 3 at m2 = 4 / 3.
  ASSERT_EQ(curve.codim2.size(), 2u);
  EXPECT_EQ(curve.codim2[0].type, CycleCodimTwoType::kResonance14);
  EXPECT_NEAR(curve.points[curve.codim2[0].index].second, 0.5, 1e-6);
  EXPECT_EQ(curve.codim2[1].type, CycleCodimTwoType::kResonance13);
  EXPECT_NEAR(curve.points[curve.codim2[1].index].second, 4.0 / 3.0, 1e-6);
}

// Started at m2 = 0.7, the NS curve meets R4 (theta = pi / 2, m2 = 0.5) on
// its backward half, the fold of the orbits at m2 = 1 (LPNS) on its forward
// half, and R4 again on the other orbits after the turn.
TEST(CycleCurve, NeimarkSackerCurveThroughAFoldOfItsOrbits) {
  auto model = testing::ModelFromText(kFocusFoldOrbit);
  const CycleOptions o = Sweep(0.3, 0.6);
  OperatingPoint at = DefaultsWith(*model, "m1", 0.3);
  PeriodicOrbit circle = UnitCircle(5, 40, 4);
  circle.nodes.row(4).setConstant(-std::sqrt(0.3));
  const CycleBranch branch = ContinueCycles(model, at, 0, StartFromOrbit(at, 0, circle, o), o);
  const int ns = FirstOfType(branch, CyclePointType::kNeimarkSacker);
  ASSERT_GE(ns, 0);
  EXPECT_NEAR(branch.points[ns].parameter, 0.49, 1e-7);

  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 3;
  options.second_min = 0.3, options.second_max = 1.5;
  options.max_step = 0.05;
  const CycleCurve curve = ContinueCycleCurve(model, branch, ns, 1, options);
  for (const CycleCurvePoint& p : curve.points) {
    EXPECT_NEAR(p.first, p.second * p.second, 1e-8) << "at m2 = " << p.second;
    EXPECT_NEAR(p.theta, 2 * pi * (0.2 + 0.1 * p.second), 1e-8);
  }
  for (const auto& c : curve.codim2)
    std::printf("  %s at (%.10g, %.10g)%s %s\n", ToString(c.type).c_str(),
                curve.points[c.index].first, curve.points[c.index].second,
                c.located ? "" : " (not located)", c.note.c_str());
  for (const auto& e : curve.ends) std::printf("  end: %s\n", e.second.c_str());
  ASSERT_EQ(curve.codim2.size(), 3u);
  const int start = [&] {
    for (size_t i = 0; i < curve.points.size(); ++i)
      if (curve.points[i].arclength == 0.0) return static_cast<int>(i);
    return -1;
  }();
  ASSERT_GT(start, 0);
  EXPECT_EQ(curve.codim2[0].type, CycleCodimTwoType::kResonance14);
  EXPECT_LT(curve.codim2[0].index, start);  // on the backward half
  EXPECT_NEAR(curve.points[curve.codim2[0].index].second, 0.5, 1e-6);
  EXPECT_EQ(curve.codim2[1].type, CycleCodimTwoType::kFoldNeimarkSacker);
  EXPECT_NEAR(curve.points[curve.codim2[1].index].second, 1.0, 1e-6);
  EXPECT_NEAR(curve.points[curve.codim2[1].index].first, 1.0, 1e-6);
  EXPECT_EQ(curve.codim2[2].type, CycleCodimTwoType::kResonance14);
  EXPECT_NEAR(curve.points[curve.codim2[2].index].second, 0.5, 1e-6);
  for (const CycleCodimTwoPoint& c : curve.codim2) EXPECT_TRUE(c.located) << c.note;
}

TEST(CycleCurve, StartsOnlyFromCycleBifurcations) {
  auto model = testing::ModelFromText(kTwistedOrbit);
  const CycleOptions o = Sweep(0.0, 0.5);
  OperatingPoint at = DefaultsWith(*model, "m2", 0.5);
  const CycleBranch branch =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, UnitCircle(3, 40, 4), o), o);
  CycleCurveOptions options;
  EXPECT_THROW(ContinueCycleCurve(model, branch, 1, 1, options), InputError);
  const int pd = FirstOfType(branch, CyclePointType::kPeriodDoubling);
  ASSERT_GE(pd, 0);
  EXPECT_THROW(ContinueCycleCurve(model, branch, pd, 0, options), InputError);  // same parameter
  options.max_step = -1;
  EXPECT_THROW(ContinueCycleCurve(model, branch, pd, 1, options), InputError);
}

}  // namespace
}  // namespace bifctl
