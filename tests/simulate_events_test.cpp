// Event syntax and event location on the harmonic oscillator x = cos t,
// y = -sin t, whose crossings are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/events.hpp"
#include "bifctl/simulate/simulation.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

using testing::ProblemFromText;

const char* kOscillator = R"toml(
[states]
x = 1.0
y = 0.0
[parameters]
level = 0.5
[inputs]
u = 0.0
[equations]
x = "y"
y = "-x + u"
)toml";

SimulationOptions Accurate(double t_end) {
  SimulationOptions o;
  o.t_end = t_end;
  o.integrator.relative_tolerance = 1e-12;
  o.integrator.absolute_tolerance = 1e-14;
  o.event_tolerance = 1e-12;
  o.record_samples = false;
  o.classify = false;
  return o;
}

TEST(Events, EveryZeroCrossingLocatedToTheTolerance) {
  const SimulationResult r = Simulate(ProblemFromText(kOscillator, {}, {"x = 0"}), Accurate(10));
  ASSERT_EQ(r.events.size(), 3u);  // pi/2, 3 pi/2, 5 pi/2
  for (size_t k = 0; k < r.events.size(); ++k) {
    EXPECT_NEAR(r.events[k].t, (2 * k + 1) * M_PI / 2, 1e-11);
    EXPECT_NEAR(r.events[k].x[0], 0.0, 1e-11);
    EXPECT_EQ(r.events[k].name, "x = 0");
  }
}

TEST(Events, DirectionAndGuardSelectCrossings) {
  // x rises through 0 at 3 pi / 2 (y = 1 > 0 there).
  for (const char* event : {"x = 0, up", "x = 0 if y > 0", "x=0 if y>=0,name=section"}) {
    const SimulationResult r = Simulate(ProblemFromText(kOscillator, {}, {event}), Accurate(10));
    ASSERT_EQ(r.events.size(), 1u) << event;
    EXPECT_NEAR(r.events[0].t, 3 * M_PI / 2, 1e-11) << event;
  }
  const SimulationResult down =
      Simulate(ProblemFromText(kOscillator, {}, {"x = 0, down"}), Accurate(10));
  ASSERT_EQ(down.events.size(), 2u);
  EXPECT_NEAR(down.events[1].t, 5 * M_PI / 2, 1e-11);
}

TEST(Events, LimitStopsTheRunAtTheCrossing) {
  // |x| = |cos t| falls below 0.5 (a parameter) at t = pi / 3.
  SimulationOptions o = Accurate(10);
  o.output_step = 0.25;
  o.record_samples = true;
  const SimulationResult r =
      Simulate(ProblemFromText(kOscillator, {}, {"abs(x) < level, stop, name=limit"}), o);
  EXPECT_EQ(r.termination, SimulationTermination::kStoppedByEvent);
  EXPECT_EQ(r.steady_state.kind, SteadyStateKind::kStopped);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_TRUE(r.events[0].stopped);
  EXPECT_EQ(r.events[0].name, "limit");
  EXPECT_NEAR(r.events[0].t, M_PI / 3, 1e-11);
  EXPECT_NEAR(r.t_final, M_PI / 3, 1e-11);
  EXPECT_NEAR(r.times.back(), M_PI / 3, 1e-11);  // the last sample is the stop
  EXPECT_LT(r.times[r.times.size() - 2], M_PI / 3);
}

TEST(Events, LimitThatHoldsAtTheStartFiresAtOnce) {
  const SimulationResult r =
      Simulate(ProblemFromText(kOscillator, {}, {"x > 0.9, stop"}), Accurate(10));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 0.0);
  EXPECT_EQ(r.t_final, 0.0);
}

TEST(Events, TimeAndInputsInEventExpressions) {
  const SimulationResult r = Simulate(
      ProblemFromText(kOscillator, {"u=step(t0=1, amplitude=0.25)"}, {"t + u = 2"}), Accurate(3));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 1.75, 1e-11);
}

TEST(Events, ParsedForms) {
  const ModelInfo info = DrivenModel::MakeInfo(testing::ModelFromText(kOscillator)->info());
  const EventSpec a = ParseEvent("abs(x) > 1.5, stop", info);
  EXPECT_TRUE(a.stop);
  EXPECT_TRUE(a.limit);
  EXPECT_EQ(a.direction, CrossingDirection::kRising);
  EXPECT_EQ(a.name, "abs(x) > 1.5");
  const EventSpec b = ParseEvent("min(x, y) = 0 if atan2(y, x) <= 1, down", info);
  EXPECT_EQ(b.direction, CrossingDirection::kFalling);
  ASSERT_TRUE(b.guard);
  EXPECT_EQ(b.guard_comparison, GuardComparison::kLessEqual);
  EXPECT_FALSE(b.limit);
}

struct BadEvent {
  const char* text;
  const char* message;
};

class EventErrors : public ::testing::TestWithParam<BadEvent> {};

TEST_P(EventErrors, NameTheProblemAndQuoteTheText) {
  const ModelInfo info = DrivenModel::MakeInfo(testing::ModelFromText(kOscillator)->info());
  try {
    ParseEvent(GetParam().text, info);
    FAIL() << "no error for " << GetParam().text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(GetParam().message), std::string::npos) << what;
    EXPECT_NE(what.find(GetParam().text), std::string::npos) << what;
    EXPECT_NE(what.find('^'), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Messages, EventErrors,
                         ::testing::Values(BadEvent{"x + ", "needs a comparison"},
                                           BadEvent{"x + = 0", "where an operand was expected"},
                                           BadEvent{"bta = 0", "unknown symbol 'bta'"},
                                           BadEvent{"x = 0 = y", "more than one comparison"},
                                           BadEvent{"x >= 0", "no '>=' form"},
                                           BadEvent{"x = 0, sideways", "unknown flag 'sideways'"},
                                           BadEvent{"x > 0, up", "already give the direction"},
                                           BadEvent{"x = 0 if y = 1", "a guard compares with"},
                                           BadEvent{"x = 0 if", "'if' needs a condition"},
                                           BadEvent{"sin(x = 0", "'(' is never closed"}));

}  // namespace
}  // namespace bifctl
