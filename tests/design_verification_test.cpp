// The design checked by simulation, independently of the normal forms it
// was designed with: HP115 at alpha = 0.25 (below the Hopf point, in wing
// rock), open loop against the designed closed loop.
#include <gtest/gtest.h>

#include <iostream>

#include "bifctl/control/closed_loop.hpp"
#include "bifctl/control/design.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/simulate/periodic_orbit.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

SimulationOptions Settling() {
  SimulationOptions o;
  o.t_end = 20000;
  o.integrator.relative_tolerance = 1e-10;
  o.integrator.absolute_tolerance = 1e-12;
  o.steady_state.window = 30;
  o.steady_state.orbit_tolerance = 1e-7;
  return o;
}

TEST(DesignVerification, Hp115WingRockAmplitudeAtAlpha025IsAtLeastHalved) {
  auto model = LoadModel("hp115");
  DesignOptions o;
  o.inputs = {"dCn"};
  o.measured = {"beta"};
  o.terms = {TermKind::kCubic};
  const HopfNormalForm open_hopf =
      ComputeHopfNormalForm(*model, testing::DefaultsWith(*model, "alpha", 0.275), 0);
  o.goal.beta2 = 5 * open_hopf.beta2;  // at least 4 times more negative
  const HopfDesign d =
      DesignHopfControl(model, testing::DefaultsWith(*model, "alpha", 0.275), 0, o);
  ASSERT_EQ(d.status, DesignStatus::kSolved);
  auto closed = std::make_shared<ClosedLoopModel>(model, d.law);
  const HopfNormalForm closed_hopf = ComputeHopfNormalForm(*closed, open_hopf.point, 0);
  EXPECT_NEAR(closed_hopf.beta2, 5 * open_hopf.beta2, 1e-9);

  const SimulatedOrbit open_orbit =
      SimulatePeriodicOrbit(model, StartNearHopfCycle(*model, open_hopf, 0.25), Settling());
  const SimulatedOrbit closed_orbit = SimulatePeriodicOrbit(
      ModelPtr(closed), StartNearHopfCycle(*closed, closed_hopf, 0.25), Settling());
  const int beta = 0;
  std::cout << "beta amplitude at alpha = 0.25: open loop " << open_orbit.amplitude[beta]
            << " rad, closed loop " << closed_orbit.amplitude[beta] << " rad\n";
  EXPECT_LE(closed_orbit.amplitude[beta], 0.5 * open_orbit.amplitude[beta])
      << "open " << open_orbit.amplitude[beta] << ", closed " << closed_orbit.amplitude[beta];
  // Both orbits near their normal-form predictions (leading order).
  EXPECT_NEAR(open_orbit.amplitude[beta] / open_hopf.PredictedAmplitude(0.25, beta), 1.0, 0.1);
  EXPECT_NEAR(closed_orbit.amplitude[beta] / closed_hopf.PredictedAmplitude(0.25, beta), 1.0, 0.1);
  // The roll-angle oscillation, the pilot's wing rock, shrinks as much.
  EXPECT_LE(closed_orbit.amplitude[3], 0.5 * open_orbit.amplitude[3]);
}

}  // namespace
}  // namespace bifctl
