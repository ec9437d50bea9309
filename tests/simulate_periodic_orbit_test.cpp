// Periodic orbits found by simulation: exact on the Hopf normal form, and on
// HP115 below its Hopf point (the wing-rock cycle) against the normal-form
// prediction, with the errors shrinking at the expected orders: amplitude
// O(eps^2) relative (HP115 has no quadratic terms), period O(eps^4).
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/periodic_orbit.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

SimulationOptions Accurate() {
  SimulationOptions o;
  o.t_end = 20000;
  o.integrator.relative_tolerance = 1e-11;
  o.integrator.absolute_tolerance = 1e-13;
  o.steady_state.window = 30;
  o.steady_state.orbit_tolerance = 1e-8;
  return o;
}

TEST(SimulatedOrbit, HopfNormalFormOrbitAndOnePeriodOfSamples) {
  auto model = testing::ModelFromText(testing::kHopfNormalForm);
  const SimulatedOrbit orbit =
      SimulatePeriodicOrbit(model, OperatingPoint::Defaults(*model), Accurate(), 64);
  EXPECT_NEAR(orbit.period, 2 * M_PI, 1e-8);
  EXPECT_NEAR(orbit.amplitude[0], 0.2, 1e-8);
  ASSERT_EQ(orbit.times.size(), 65u);
  EXPECT_NEAR(orbit.times.back(), orbit.period, 1e-12);
  for (Eigen::Index k = 0; k < orbit.states.rows(); ++k)
    EXPECT_NEAR(orbit.states.row(k).norm(), 0.2, 1e-8);
  EXPECT_LT((orbit.states.row(orbit.states.rows() - 1).transpose() - orbit.point).norm(), 1e-8);
}

TEST(SimulatedOrbit, NotPeriodicIsANumericalError) {
  auto model = testing::ModelFromText(testing::kHopfNormalForm);
  OperatingPoint start = OperatingPoint::Defaults(*model);
  start.p[0] = -0.5;
  SimulationOptions o = Accurate();
  o.t_end = 100;
  EXPECT_THROW(SimulatePeriodicOrbit(model, start, o), NumericalError);
}

TEST(SimulatedOrbit, Hp115WingRockAgreesWithTheNormalFormToTheExpectedOrder) {
  const ModelPtr model = LoadModel("hp115");
  OperatingPoint guess = OperatingPoint::Defaults(*model);
  guess.p[0] = 0.275;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, guess, 0);
  ASSERT_TRUE(h.supercritical());
  ASSERT_EQ(h.side(), -1);  // the wing-rock cycle exists below the Hopf point
  double amplitude_error[2][4], period_error[2];
  const double eps[2] = {0.05, 0.1};
  for (int k = 0; k < 2; ++k) {
    const double mu = h.mu_c + h.mu2 * eps[k] * eps[k];
    const SimulatedOrbit orbit =
        SimulatePeriodicOrbit(model, StartNearHopfCycle(*model, h, mu), Accurate());
    period_error[k] = orbit.period / h.PredictedPeriod(mu) - 1;
    EXPECT_LT(std::abs(period_error[k]), 10 * std::pow(eps[k], 4)) << eps[k];
    for (int i = 0; i < 4; ++i) {
      amplitude_error[k][i] = orbit.amplitude[i] / h.PredictedAmplitude(mu, i) - 1;
      EXPECT_LT(std::abs(amplitude_error[k][i]), 20 * eps[k] * eps[k]) << eps[k] << " " << i;
    }
  }
  // Halving eps divides the amplitude errors by 4 and the period error by 16.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(amplitude_error[1][i] / amplitude_error[0][i], 4.0, 0.3);
  EXPECT_NEAR(period_error[1] / period_error[0], 16.0, 2.0);
}

TEST(SimulatedOrbit, StartOnTheWrongSideOfTheHopfPointIsRefused) {
  const ModelPtr model = LoadModel("hp115");
  OperatingPoint guess = OperatingPoint::Defaults(*model);
  guess.p[0] = 0.275;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, guess, 0);
  EXPECT_THROW(StartNearHopfCycle(*model, h, h.mu_c + 0.01), InputError);
}

}  // namespace
}  // namespace bifctl
