// The range check of a law (control/range_check.hpp) on a system whose
// orbits and their stability are known in closed form: the circle
// x^2 + y^2 = mu (mu > 0) of x' = mu x - y - x r2, y' = x + mu y - y r2,
// with a third state z' = (a r2 - 1) z whose multiplier exp(2 pi (a mu - 1))
// passes 1 at mu = 1/a, a branch point of cycles (z -> -z symmetry).
#include "bifctl/control/range_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::ModelFromText;

constexpr const char* kModel = R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
[parameters]
mu = -0.1
a = 4.0
c = -1.0
[definitions]
r2 = "x^2 + y^2"
[equations]
x = "mu*x - y + c*x*r2"
y = "x + mu*y + c*y*r2"
z = "(a*r2 - 1)*z"
)toml";

struct Computed {
  CycleBranch orbits;
  std::vector<Branch> equilibria;
  double mu_c = 0.0;
};

// Equilibria and orbits over [lo, hi] (the equilibria from mu = -0.1).
Computed Compute(const std::string& text, double hi, int max_steps = 500, double lo = -0.1) {
  auto model = ModelFromText(text);
  Computed r;
  ContinuationOptions eo;
  eo.parameter_min = lo;
  eo.parameter_max = hi;
  r.equilibria.push_back(Continue(model, OperatingPoint::Defaults(*model), 0, eo));
  const HopfNormalForm h = ComputeHopfNormalForm(*model, OperatingPoint::Defaults(*model), 0);
  r.mu_c = h.mu_c;
  CycleOptions o;
  o.parameter_min = lo;
  o.parameter_max = hi;
  o.max_steps = max_steps;
  r.orbits = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  return r;
}

TEST(RangeCheck, EndsAtTheBranchPointOfCyclesWhereTheOrbitsLoseStability) {
  const Computed r = Compute(kModel, 0.5);
  ASSERT_NEAR(r.mu_c, 0.0, 1e-12);
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, {});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.end, RangeCheckEnd::kCycleBifurcation) << c.reason;
  EXPECT_NEAR(c.verified_to, 0.25, 1e-7);  // 1 / a
  EXPECT_NE(c.reason.find("branch point of cycles (BP)"), std::string::npos) << c.reason;
  EXPECT_NEAR(c.largest_amplitude, 0.5, 1e-6);  // the radius sqrt(mu) there
}

TEST(RangeCheck, PassesWhereTheOrbitsStayStableToTheEndOfTheRange) {
  const Computed r = Compute(kModel, 0.2);
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, {});
  EXPECT_TRUE(c.passed) << c.reason;
  EXPECT_EQ(c.end, RangeCheckEnd::kWholeRange);
  EXPECT_NEAR(c.verified_to, 0.2, 1e-12);
  EXPECT_NEAR(c.largest_amplitude, std::sqrt(0.2), 1e-6);  // amplitude of x = radius
}

TEST(RangeCheck, EndsWhereTheAmplitudeExceedsItsBound) {
  const Computed r = Compute(kModel, 0.5);
  RangeCheckOptions o;
  o.max_amplitude = 0.3;  // radius sqrt(mu) = 0.3 at mu = 0.09
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, o);
  EXPECT_EQ(c.end, RangeCheckEnd::kAmplitudeBound) << c.reason;
  EXPECT_LE(c.verified_to, 0.09);
  EXPECT_GT(c.verified_to, 0.09 - 0.05);  // within one step of it
  EXPECT_LE(c.largest_amplitude, 0.3);
  EXPECT_GE(c.largest_amplitude, 0.25);  // the last orbit within a step of the bound
  EXPECT_NEAR(c.largest_amplitude, std::sqrt(c.verified_to), 1e-6);
}

TEST(RangeCheck, SubcriticalOrbitsFailAtTheHopfPoint) {
  std::string text = kModel;
  text.replace(text.find("c = -1.0"), 8, "c = 1.0");
  // With c = +1 the orbits exist for mu < 0 and are unstable.
  const Computed r = Compute(text, 0.5, 500, -0.5);
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, {});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.end, RangeCheckEnd::kUnstableOrbit) << c.reason;
  EXPECT_NEAR(c.verified_to, 0.0, 1e-3);
}

TEST(RangeCheck, AnOrbitBranchThatStopsEarlyIsUnsettled) {
  const Computed r = Compute(kModel, 0.2, 3);
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, {});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.end, RangeCheckEnd::kUnsettled) << c.reason;
}

// x' = ..., w' = (mu - 0.1) w - w^2 beside it: the equilibria have a
// transcritical point at mu = 0.1, between the Hopf point and the orbits'
// own branch point (which moves to where w = 0 loses stability, 0.1 too,
// so the first reason given is the equilibria's).
TEST(RangeCheck, AnotherBifurcationOfTheEquilibriaEndsTheRange) {
  std::string text = kModel;
  text.replace(text.find("z = 0.0"), 7, "z = 0.0\nw = 0.0");
  text += "w = \"(mu - 0.1)*w - w^2\"\n";
  const Computed r = Compute(text, 0.5);
  const RangeCheck c = CheckOrbitsOverRange(r.orbits, r.equilibria, r.mu_c, {});
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.end, RangeCheckEnd::kEquilibriumBifurcation) << c.reason;
  EXPECT_NE(c.reason.find("the equilibria bifurcate again (BP)"), std::string::npos) << c.reason;
  EXPECT_NEAR(c.verified_to, 0.1, 1e-7) << c.reason;
}

}  // namespace
}  // namespace bifctl
