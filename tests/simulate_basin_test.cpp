// Domains of attraction with known answers: x' = x - x^3, y' = -y has stable
// equilibria x = -1 and x = 1 with basins x < 0 and x > 0; the subcritical
// Hopf normal form r' = r (mu + r^2) - r^5 (written in x, y) for mu < 0 has a
// stable origin inside the unstable cycle r^2 = (1 - sqrt(1 + 4 mu)) / 2.
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/basin.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

using testing::ProblemFromText;

const char* kBistable = R"toml(
[states]
x = 0.0
y = 0.0
[equations]
x = "x - x^3"
y = "-y"
)toml";

SimulationOptions Quick() {
  SimulationOptions o;
  o.t_end = 100;
  o.integrator.relative_tolerance = 1e-8;
  o.integrator.absolute_tolerance = 1e-10;
  o.steady_state.window = 5;
  o.steady_state.equilibrium_tolerance = 1e-6;
  return o;
}

TEST(Basin, BistableGridSplitsAtTheStableManifold) {
  const ModelInfo info = testing::ModelFromText(kBistable)->info();
  BasinOptions b;
  b.axes = {ParseBasinAxis(info, "x=-1.05:0.95:21", true), ParseBasinAxis(info, "y=-1:1:5", true)};
  b.threads = 2;
  const BasinResult r = ComputeBasin(ProblemFromText(kBistable), Quick(), b);
  ASSERT_EQ(r.points.size(), 105u);
  // x = -1.05 + 0.1 i: 11 points below 0, 10 above (none at 0).
  ASSERT_EQ(r.classes.size(), 2u);
  EXPECT_EQ(r.classes[0].label, "E1");
  EXPECT_NEAR(r.classes[0].representative.equilibrium[0], -1.0, 1e-9);
  EXPECT_EQ(r.classes[0].count, 55);
  EXPECT_NEAR(r.classes[1].representative.equilibrium[0], 1.0, 1e-9);
  EXPECT_NEAR(r.classes[1].fraction, 50.0 / 105, 1e-15);
  for (const auto& p : r.points) EXPECT_EQ(p.label, p.a < 0 ? 0 : 1);
  // The boundary: x = 0 (between x = -0.05 and 0.05), for each y.
  ASSERT_EQ(r.boundary.size(), 5u);
  for (const auto& p : r.boundary) EXPECT_NEAR(p.a, 0.0, 1e-12);
  const std::string csv = BasinToCsv(r);
  EXPECT_EQ(csv.rfind("index,x,y,class,kind,t_final,period\n0,-1.05,-1,E1,equilibrium,", 0), 0u)
      << csv.substr(0, 120);
}

TEST(Basin, SameMapForAnyThreadCount) {
  const ModelInfo info = testing::ModelFromText(kBistable)->info();
  BasinOptions b;
  b.axes = {ParseBasinAxis(info, "x=-1:1", false), ParseBasinAxis(info, "y=-1:1", false)};
  b.random_samples = 60;
  b.seed = 7;
  b.threads = 1;
  const BasinResult one = ComputeBasin(ProblemFromText(kBistable), Quick(), b);
  b.threads = 2;
  const BasinResult two = ComputeBasin(ProblemFromText(kBistable), Quick(), b);
  EXPECT_EQ(BasinToCsv(one), BasinToCsv(two));
  EXPECT_EQ(BasinBoundaryToCsv(one), BasinBoundaryToCsv(two));
  for (const auto& p : one.points)
    EXPECT_EQ(one.classes[p.label].representative.equilibrium[0] > 0, p.a > 0);
  EXPECT_FALSE(one.boundary.empty());
  for (const auto& p : one.boundary) EXPECT_LT(std::abs(p.a), 0.4);
}

TEST(Basin, SubcriticalHopfStableRegionIsInsideTheUnstableCycle) {
  const char* subcritical = R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = -0.16
[equations]
x = "mu*x - y + x*(x^2 + y^2) - x*(x^2 + y^2)^2"
y = "x + mu*y + y*(x^2 + y^2) - y*(x^2 + y^2)^2"
)toml";
  // Unstable cycle r^2 = (1 - sqrt(1 - 0.64)) / 2 = 0.2, r = 0.447; stable
  // cycle r^2 = 0.8 outside it.
  const ModelInfo info = testing::ModelFromText(subcritical)->info();
  BasinOptions b;
  b.axes = {ParseBasinAxis(info, "x=0.05:0.85:9", true)};
  SimulationOptions o = Quick();
  o.t_end = 400;
  o.steady_state.window = 30;
  const BasinResult r = ComputeBasin(ProblemFromText(subcritical), o, b);
  ASSERT_EQ(r.classes.size(), 2u);
  EXPECT_EQ(r.classes[0].kind, SteadyStateKind::kEquilibrium);
  EXPECT_EQ(r.classes[1].kind, SteadyStateKind::kPeriodic);
  EXPECT_NEAR(r.classes[1].representative.amplitude[0], std::sqrt(0.8), 1e-4);
  EXPECT_NEAR(r.classes[1].representative.period, 2 * M_PI, 1e-4);
  for (const auto& p : r.points) EXPECT_EQ(p.label, p.a < std::sqrt(0.2) ? 0 : 1) << p.a;
  ASSERT_EQ(r.boundary.size(), 1u);
  EXPECT_NEAR(r.boundary[0].a, 0.4, 1e-12);  // between 0.35 and 0.45
}

TEST(Basin, AxisErrors) {
  const ModelInfo info = testing::ModelFromText(kBistable)->info();
  auto message = [&](const std::string& text, bool count) {
    try {
      ParseBasinAxis(info, text, count);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("x=-1:1:0", true).find("a grid with 0 points"), std::string::npos);
  EXPECT_NE(message("z=-1:1:3", true).find("unknown state 'z'"), std::string::npos);
  EXPECT_NE(message("x=-1:1", true).find("name=lower:upper:count"), std::string::npos);
  EXPECT_NE(message("x=1:-1:3", true).find("below the lower"), std::string::npos);
  EXPECT_NE(message("x=a:1:3", true).find("'a' is not a number"), std::string::npos);
  BasinOptions b;
  std::string why;
  EXPECT_FALSE(b.IsValid(&why));
}

}  // namespace
}  // namespace bifctl
