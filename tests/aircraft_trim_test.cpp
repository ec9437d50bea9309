// Trim as equilibria of the trim conditions (aircraft/trim.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

const std::string kDataDir = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";

ModelPtr Flight(Interpolation interpolation) {
  return std::make_shared<F16Model>(F16Form::kFlight, LoadF16Tables(kDataDir, interpolation));
}

#define REQUIRE_F16_DATA()                            \
  if (!std::filesystem::exists(kDataDir + "/cx.csv")) \
  GTEST_SKIP() << "F-16 data not found at " << kDataDir

TEST(Trim, LevelFlightIsAnEquilibriumOfTheAircraft) {
  REQUIRE_F16_DATA();
  const ModelPtr aircraft = Flight(Interpolation::kLinear);
  const auto trim = std::make_shared<TrimModel>(aircraft, TrimOptions{});
  OperatingPoint at = OperatingPoint::Defaults(*trim);
  at.p[trim->info().ParameterIndex("V")] = 502.0;
  const EquilibriumResult e = SolveEquilibrium(*trim, at);
  ASSERT_TRUE(e.converged()) << e.message;
  const OperatingPoint point = trim->AircraftPoint(e.point);
  EXPECT_LT(Rhs(*aircraft, point).cwiseAbs().maxCoeff(), 1e-9);
  const ModelInfo& i = trim->info();
  // Wings level, symmetric aircraft: theta = alpha (gamma = 0), beta = 0, no
  // lateral controls.
  EXPECT_NEAR(e.point.x[i.StateIndex("theta")], e.point.x[i.StateIndex("alpha")], 1e-12);
  EXPECT_NEAR(e.point.x[i.StateIndex("beta")], 0.0, 1e-9);
  EXPECT_NEAR(e.point.x[i.StateIndex("aileron")], 0.0, 1e-9);
  // Reference: Stevens, Lewis & Johnson, Aircraft Control and Simulation,
  // 3rd ed. (Wiley 2015), Table 3.6-3, first column "nominal": wings-level
  // trim at 502 ft/s, sea level, xcg = 0.35, gamma = 0, book (linear) tables:
  // alpha 0.03691 rad, throttle 0.1385, elevator -0.7588 deg. shared/data/f16
  // does not contain the trim tables; its README points to two transcriptions,
  // of which AlexS12/FlightMechanicsSimulator.jl test/f16/trimmer.jl
  // ("page 195 table 3.6-3") was read to confirm these numbers and the
  // conditions (altitude 0, xcg 0.35, gamma 0, no turn). Our 2.11484 deg is
  // 0.0369109 rad.
  EXPECT_NEAR(e.point.x[i.StateIndex("alpha")], 0.03691, 5e-5);
  EXPECT_NEAR(e.point.x[i.StateIndex("throttle")], 0.1385, 1e-4);
  EXPECT_NEAR(e.point.x[i.StateIndex("elevator")] * 180 / M_PI, -0.7588, 2e-4);
}

TEST(Trim, LevelFlightMatchesTheBookAtOtherCentreOfMassPositions) {
  REQUIRE_F16_DATA();
  // Table 3.6-3, second and third columns (same source as above): 502 ft/s,
  // sea level, xcg = 0.30 and 0.38.
  struct BookCase {
    double xcg, alpha, throttle, elevator_deg;
  };
  for (const BookCase& book :
       {BookCase{0.30, 0.03936, 0.1485, -1.931}, BookCase{0.38, 0.03544, 0.1325, -0.05590}}) {
    const auto trim = std::make_shared<TrimModel>(Flight(Interpolation::kLinear), TrimOptions{});
    const ModelInfo& i = trim->info();
    OperatingPoint at = OperatingPoint::Defaults(*trim);
    at.p[i.ParameterIndex("V")] = 502.0;
    at.p[i.ParameterIndex("xcg")] = book.xcg;
    const EquilibriumResult e = SolveEquilibrium(*trim, at);
    ASSERT_TRUE(e.converged()) << e.message;
    EXPECT_NEAR(e.point.x[i.StateIndex("alpha")], book.alpha, 5e-5) << book.xcg;
    EXPECT_NEAR(e.point.x[i.StateIndex("throttle")], book.throttle, 1e-4) << book.xcg;
    EXPECT_NEAR(e.point.x[i.StateIndex("elevator")] * 180 / M_PI, book.elevator_deg, 5e-4)
        << book.xcg;
  }
}

TEST(Trim, ClimbAndCoordinatedTurnSatisfyTheirKinematics) {
  REQUIRE_F16_DATA();
  const ModelPtr aircraft = Flight(Interpolation::kCubicSpline);
  TrimOptions turn;
  turn.condition = TrimCondition::kTurn;
  const auto trim = std::make_shared<TrimModel>(aircraft, turn);
  OperatingPoint at = OperatingPoint::Defaults(*trim);
  const ModelInfo& i = trim->info();
  at.p[i.ParameterIndex("V")] = 500.0;
  at.p[i.ParameterIndex("altitude")] = 10000.0;
  at.p[i.ParameterIndex("gamma")] = 0.05;
  at.p[i.ParameterIndex("turn_rate")] = 0.15;
  at.x[i.StateIndex("phi")] = 0.9;
  at.x[i.StateIndex("throttle")] = 0.5;
  at.x[i.StateIndex("alpha")] = 0.1;
  const EquilibriumResult e = SolveEquilibrium(*trim, at);
  ASSERT_TRUE(e.converged()) << e.message;
  const OperatingPoint point = trim->AircraftPoint(e.point);
  const Eigen::VectorXd f = Rhs(*aircraft, point);
  // Every state is steady, including the Euler angles (the turn rate is
  // about the vertical, so phi' = theta' = 0).
  EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-9);
  // Coordinated level-ish turn: tan(phi) close to V Omega / g (exact for
  // gamma = 0 and small alpha).
  const double phi = e.point.x[i.StateIndex("phi")];
  EXPECT_NEAR(std::tan(phi), 500.0 * 0.15 / 32.17, 0.1);
}

TEST(Trim, ContinuesInSpeedWithTheCoreContinuation) {
  REQUIRE_F16_DATA();
  const ModelPtr aircraft = Flight(Interpolation::kCubicSpline);
  const auto trim = std::make_shared<TrimModel>(aircraft, TrimOptions{});
  OperatingPoint at = OperatingPoint::Defaults(*trim);
  const int v = trim->info().ParameterIndex("V");
  ContinuationOptions o;
  o.parameter_min = 300.0;
  o.parameter_max = 502.0;
  o.direction = -1;
  o.max_step = 5.0;
  o.initial_step = 1.0;
  const Branch b = Continue(trim, at, v, o);
  ASSERT_EQ(b.termination, ContinuationTermination::kParameterBound) << b.message;
  // Slower flight needs a higher angle of attack.
  const int alpha = trim->info().StateIndex("alpha");
  EXPECT_GT(b.points.back().x[alpha], b.points.front().x[alpha] + 0.05);
  EXPECT_LT(Rhs(*aircraft, trim->AircraftPoint(b.At(static_cast<int>(b.points.size()) - 1)))
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
}

TEST(Trim, MismatchedUnknownsAreAnInputError) {
  REQUIRE_F16_DATA();
  TrimOptions bad;
  bad.fix = {"elevator"};
  EXPECT_THROW(TrimModel(Flight(Interpolation::kLinear), bad), InputError);
  TrimOptions unknown;
  unknown.fix = {"elevator"};
  unknown.free = {"nonsense"};
  EXPECT_THROW(TrimModel(Flight(Interpolation::kLinear), unknown), InputError);
  TrimOptions swapped;
  swapped.fix = {"elevator"};
  swapped.free = {"V"};
  EXPECT_NO_THROW(TrimModel(Flight(Interpolation::kLinear), swapped));
}

}  // namespace
}  // namespace bifctl
