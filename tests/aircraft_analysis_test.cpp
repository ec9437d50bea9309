// The F-16 analyses documented in docs/aircraft.md ("Example analyses"), run
// here so that the numbers in the documentation cannot drift from the code.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"

namespace bifctl {
namespace {

const std::string kDataDir = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";

#define REQUIRE_F16_DATA()                            \
  if (!std::filesystem::exists(kDataDir + "/cx.csv")) \
  GTEST_SKIP() << "F-16 data not found at " << kDataDir

constexpr double kDeg = M_PI / 180.0;

struct ExpectedPoint {
  PointType type;
  double elevator;   // rad
  double alpha_deg;  // angle of attack there
};

// f16_flight (8 states, cubic tables), sea level, throttle fixed at the
// level trim for 502 ft/s; elevator continued over +-25 deg from that trim.
TEST(F16Analysis, ElevatorBranchFromLowAlphaToFortyFiveDegrees) {
  REQUIRE_F16_DATA();
  const auto aircraft = std::make_shared<F16Model>(
      F16Form::kFlight, LoadF16Tables(kDataDir, Interpolation::kCubicSpline));
  const auto trim = std::make_shared<TrimModel>(aircraft, TrimOptions{});
  OperatingPoint guess = OperatingPoint::Defaults(*trim);
  guess.p[trim->info().ParameterIndex("V")] = 502.0;
  const EquilibriumResult trimmed = SolveEquilibrium(*trim, guess);
  ASSERT_TRUE(trimmed.converged()) << trimmed.message;
  const OperatingPoint start = trim->AircraftPoint(trimmed.point);
  const ModelInfo& info = aircraft->info();
  const int elevator = info.ParameterIndex("elevator");
  EXPECT_NEAR(start.p[info.ParameterIndex("throttle")], 0.1418059366, 1e-9);
  EXPECT_NEAR(start.p[elevator], -0.0102847722, 1e-9);

  ContinuationOptions options;
  options.parameter_min = -25 * kDeg;
  options.parameter_max = 25 * kDeg;
  options.max_step = 2.0;  // arclength, dominated by V in ft/s
  options.initial_step = 0.1;
  options.max_steps = 5000;
  const Branch branch = Continue(aircraft, start, elevator, options);
  ASSERT_EQ(branch.termination, ContinuationTermination::kParameterBound) << branch.message;
  const int alpha = info.StateIndex("alpha"), beta = info.StateIndex("beta");
  double highest = 0.0;
  for (const BranchPoint& p : branch.points) highest = std::max(highest, p.x[alpha]);
  EXPECT_GT(highest, 45.0 * kDeg);

  // The folds and Hopf points of docs/aircraft.md, in branch order: all the
  // special points of the branch, the same whatever the step (the slow pair
  // at 16.9 deg forms just after the fold and crosses within the same step,
  // found by looking at the halves of the step).
  const ExpectedPoint expected[] = {
      {PointType::kFold, -0.007968337, 4.4353},  {PointType::kFold, -0.012027819, 8.5136},
      {PointType::kFold, 0.018794817, 16.7615},  {PointType::kHopf, 0.018767001, 16.9401},
      {PointType::kHopf, 0.014027504, 19.1977},  {PointType::kHopf, 0.000170466, 22.4109},
      {PointType::kFold, -0.002912131, 24.0682}, {PointType::kFold, 0.025031343, 30.6412},
      {PointType::kHopf, 0.024283943, 31.3254},  {PointType::kHopf, -0.033337076, 38.8159},
      {PointType::kHopf, -0.034076907, 39.1897}, {PointType::kFold, -0.034128622, 39.3137},
      {PointType::kHopf, 0.047709623, 43.4013},  {PointType::kBranchPoint, 0.206872351, 45.3876}};
  size_t next = 0;
  std::vector<int> found;
  for (int k : branch.special) {
    const BranchPoint& p = branch.points[k];
    if (next < std::size(expected) && p.type == expected[next].type &&
        std::abs(p.parameter - expected[next].elevator) < 1e-8) {
      EXPECT_NEAR(p.x[alpha] / kDeg, expected[next].alpha_deg, 1e-3);
      EXPECT_NEAR(p.x[beta], 0.0, 1e-12);  // all on the symmetric branch
      found.push_back(k);
      ++next;
    }
  }
  EXPECT_EQ(branch.special.size(), std::size(expected));
  ASSERT_EQ(next, std::size(expected))
      << "missing the point at elevator "
      << expected[std::min(next, std::size(expected) - 1)].elevator;

  // The same points with other steps (from the default first step, as the
  // CLI runs): right after the fold at 16.8 deg the slow pair forms and
  // moves fast, and a step must neither lose it nor take a real eigenvalue
  // nearby for it. (With steps of 5 the three points within 0.5 deg at
  // 38.8-39.3 deg are too close: one is missed.)
  for (const double max_step : {0.5, 2.0}) {
    ContinuationOptions other = options;
    other.max_step = max_step;
    other.initial_step = 0.01;
    const Branch again = Continue(aircraft, start, elevator, other);
    ASSERT_EQ(again.special.size(), std::size(expected)) << "max step " << max_step;
    for (size_t k = 0; k < std::size(expected); ++k) {
      const BranchPoint& p = again.points[again.special[k]];
      EXPECT_EQ(p.type, expected[k].type) << "max step " << max_step << ", point " << k;
      EXPECT_NEAR(p.parameter, expected[k].elevator, 1e-8) << "max step " << max_step;
    }
  }

  // Hopf normal forms, normalised on the sideslip (r_beta = 1, as the paper
  // does for wing rock): the two high-alpha points are lateral-directional
  // (Dutch roll) and subcritical; the lower ones are the phugoid.
  HopfOptions on_beta;
  on_beta.normalise_component = beta;
  const HopfNormalForm wing_rock =
      ComputeHopfNormalForm(*aircraft, branch.At(found[10]), elevator, on_beta);
  EXPECT_NEAR(wing_rock.mu_c, -0.034076907, 1e-8);
  EXPECT_NEAR(wing_rock.omega, 1.67923, 1e-4);
  EXPECT_NEAR(wing_rock.beta2, 66.365, 0.05);
  EXPECT_GT(std::abs(wing_rock.r[info.StateIndex("p")]), 1.0);  // roll-dominated motion
  const HopfNormalForm upper =
      ComputeHopfNormalForm(*aircraft, branch.At(found[12]), elevator, on_beta);
  EXPECT_NEAR(upper.omega, 1.77234, 1e-4);
  EXPECT_NEAR(upper.beta2, 7.947, 0.01);
  const HopfNormalForm phugoid = ComputeHopfNormalForm(*aircraft, branch.At(found[4]), elevator);
  EXPECT_NEAR(phugoid.omega, 0.181795, 1e-5);
  // Longitudinal: the sideslip component is only the engine's gyroscopic
  // coupling (h x omega turns pitch rate into a yawing moment).
  EXPECT_LT(std::abs(phugoid.r[beta]), 1e-5);

  // The branch point at 45.4 deg: the engine's angular momentum breaks the
  // mirror symmetry (h x omega turns yaw rate into pitching moment), so the
  // departure is transcritical, one side preferred; without it the same
  // point is a symmetric pitchfork (beta1 = 0).
  const int momentum = info.ParameterIndex("engine_momentum");
  const BranchPointNormalForm departure =
      ComputeBranchPointNormalForm(*aircraft, branch, found[13], beta);
  EXPECT_EQ(departure.kind, BranchPointKind::kTranscritical);
  EXPECT_NEAR(departure.beta1, -0.41574436, 1e-6);  // r_beta = 1
  OperatingPoint without_engine_momentum = start;
  without_engine_momentum.p[momentum] = 0.0;
  const Branch symmetric = Continue(aircraft, without_engine_momentum, elevator, options);
  int pitchforks = 0;
  for (int k : symmetric.special) {
    if (symmetric.points[k].type != PointType::kBranchPoint) continue;
    const BranchPointNormalForm b = ComputeBranchPointNormalForm(*aircraft, symmetric, k, beta);
    EXPECT_NEAR(b.mu_c, 0.206872351, 1e-6);
    EXPECT_EQ(b.kind, BranchPointKind::kPitchfork);
    EXPECT_LT(std::abs(b.beta1), 1e-12);
    ++pitchforks;
  }
  EXPECT_EQ(pitchforks, 1);
}

// f16_roll (alpha, beta, p, q, r at V = 350 ft/s, 10 000 ft), aileron
// continued from the steady pull-up at elevator -0.05 rad: the roll-coupling
// jump of docs/aircraft.md.
TEST(F16Analysis, RollCouplingJumpInAileron) {
  REQUIRE_F16_DATA();
  const auto aircraft = std::make_shared<F16Model>(
      F16Form::kRollCoupling, LoadF16Tables(kDataDir, Interpolation::kCubicSpline));
  const ModelInfo& info = aircraft->info();
  OperatingPoint start = OperatingPoint::Defaults(*aircraft);
  start.p[info.ParameterIndex("V")] = 350.0;
  start.p[info.ParameterIndex("altitude")] = 10000.0;
  start.p[info.ParameterIndex("elevator")] = -0.05;
  start.x[info.StateIndex("alpha")] = -0.1891775603;
  start.x[info.StateIndex("q")] = -0.1288974223;
  const int aileron = info.ParameterIndex("aileron");
  ContinuationOptions options;
  options.parameter_min = 0.0;
  options.parameter_max = 0.3491;
  options.max_step = 0.05;
  const Branch branch = Continue(aircraft, start, aileron, options);
  ASSERT_FALSE(branch.special.empty());
  const BranchPoint& hopf = branch.points[branch.special[0]];
  const BranchPoint& fold = branch.points[branch.special[1]];
  ASSERT_EQ(hopf.type, PointType::kHopf);
  ASSERT_EQ(fold.type, PointType::kFold);
  EXPECT_NEAR(hopf.parameter, 0.1916358696, 1e-8);
  EXPECT_NEAR(fold.parameter, 0.1937770809, 1e-8);
  EXPECT_NEAR(hopf.x[info.StateIndex("p")], -1.39, 0.005);
  const HopfNormalForm h = ComputeHopfNormalForm(*aircraft, branch.At(branch.special[0]), aileron);
  EXPECT_NEAR(h.omega, 0.58012371, 1e-6);
  EXPECT_NEAR(h.beta2, 128.81746, 1e-3);
}

}  // namespace
}  // namespace bifctl
