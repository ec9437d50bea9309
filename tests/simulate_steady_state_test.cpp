// Steady-state recognition on the Hopf normal form, whose limit cycle is
// known exactly (radius sqrt(mu), period 2 pi), and on its stable focus.
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/simulate/simulation.hpp"
#include "bifctl/simulate/steady_state.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

using testing::ProblemFromText;

SimulationOptions Settling(double t_end, double window) {
  SimulationOptions o;
  o.t_end = t_end;
  o.integrator.relative_tolerance = 1e-10;
  o.integrator.absolute_tolerance = 1e-12;
  o.record_samples = false;
  o.steady_state.window = window;
  return o;
}

TEST(SteadyState, HopfNormalFormCycleHasExactRadiusAndPeriod) {
  SimulationOptions o = Settling(600, 40);
  o.steady_state.orbit_tolerance = 1e-7;
  const SimulationResult r = Simulate(ProblemFromText(testing::kHopfNormalForm), o);
  const SteadyState& s = r.steady_state;
  ASSERT_EQ(s.kind, SteadyStateKind::kPeriodic) << s.message;
  EXPECT_NEAR(s.period, 2 * M_PI, 1e-7);
  EXPECT_NEAR(s.amplitude[0], 0.2, 1e-7);
  EXPECT_NEAR(s.amplitude[1], 0.2, 1e-7);
  EXPECT_NEAR(s.maximum[0], 0.2, 1e-7);
  EXPECT_NEAR(s.minimum[1], -0.2, 1e-7);
  EXPECT_GE(s.cycles, 3);
  EXPECT_NEAR(s.section_point.norm(), 0.2, 1e-7);
}

TEST(SteadyState, StopsAsSoonAsSettled) {
  SimulationOptions o = Settling(1e5, 40);
  o.stop_when_settled = true;
  const SimulationResult r = Simulate(ProblemFromText(testing::kHopfNormalForm), o);
  EXPECT_EQ(r.termination, SimulationTermination::kSettled);
  EXPECT_EQ(r.steady_state.kind, SteadyStateKind::kPeriodic);
  EXPECT_LT(r.t_final, 2000);
  EXPECT_NEAR(r.steady_state.period, 2 * M_PI, 1e-3);
}

TEST(SteadyState, StableFocusIsAnEquilibriumWithItsEigenvalues) {
  auto problem = ProblemFromText(testing::kHopfNormalForm);
  problem.start.p[0] = -0.5;  // eigenvalues -0.5 +- i
  const SimulationResult r = Simulate(problem, Settling(60, 15));
  const SteadyState& s = r.steady_state;
  ASSERT_EQ(s.kind, SteadyStateKind::kEquilibrium) << s.message;
  EXPECT_TRUE(s.newton_converged);
  EXPECT_EQ(s.stability, Stability::kStable);
  EXPECT_NEAR(s.equilibrium.norm(), 0.0, 1e-10);
  ASSERT_EQ(s.eigenvalues.size(), 2);
  EXPECT_NEAR(s.eigenvalues[0].real(), -0.5, 1e-12);
  EXPECT_NEAR(std::abs(s.eigenvalues[0].imag()), 1.0, 1e-12);
}

TEST(SteadyState, SlowTransientIsUndecided) {
  auto problem = ProblemFromText(testing::kHopfNormalForm);
  problem.start.x << 0.01, 0.0;  // r grows from 0.01 towards 0.2
  const SimulationResult r = Simulate(problem, Settling(40, 20));
  EXPECT_EQ(r.steady_state.kind, SteadyStateKind::kUndecided) << r.steady_state.message;
}

TEST(SteadyState, HermiteWindowInterpolatesCubicsExactly) {
  TrajectoryWindow w(1);
  // x = t^3 at t = 0, 1 with x' = 3 t^2.
  const double x0 = 0, f0 = 0, x1 = 1, f1 = 3;
  w.Append(0, &x0, &f0);
  w.Append(1, &x1, &f1);
  EXPECT_NEAR(w.Interpolate(0, 0, 0.5), 0.125, 1e-15);
  EXPECT_NEAR(w.Interpolate(0, 0, 0.3), 0.027, 1e-15);
  w.DropBefore(0.5);
  EXPECT_EQ(w.size(), 2);
}

TEST(SteadyState, OptionsValidation) {
  SteadyStateOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.orbit_tolerance = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("orbit tolerance"), std::string::npos);
}

}  // namespace
}  // namespace bifctl
