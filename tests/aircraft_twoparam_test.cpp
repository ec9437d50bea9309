// The F-16's wing-rock onset in two parameters (docs/aircraft.md, "The
// wing-rock onset in two parameters"): the Dutch-roll Hopf point of the
// elevator branch continued in (elevator, xcg).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/twoparam/boundary_map.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {
namespace {

const std::string kDataDir = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";

TEST(F16TwoParameter, DutchRollHopfCurveInElevatorAndCentreOfGravity) {
  if (!std::filesystem::exists(kDataDir + "/cx.csv"))
    GTEST_SKIP() << "F-16 data not found at " << kDataDir;
  const auto aircraft = std::make_shared<F16Model>(
      F16Form::kFlight, LoadF16Tables(kDataDir, Interpolation::kCubicSpline));
  const ModelInfo& info = aircraft->info();
  const int elevator = info.ParameterIndex("elevator"), xcg = info.ParameterIndex("xcg");
  const int beta = info.StateIndex("beta");
  // The Dutch-roll Hopf point of docs/aircraft.md (HB6 of the elevator
  // branch from the level trim at 502 ft/s, fixed throttle: alpha 39.19 deg,
  // omega 1.679, beta2 = +66.36 with r_beta = 1).
  const auto trim = std::make_shared<TrimModel>(aircraft, TrimOptions{});
  OperatingPoint guess = OperatingPoint::Defaults(*trim);
  guess.p[trim->info().ParameterIndex("V")] = 502.0;
  const EquilibriumResult trimmed = SolveEquilibrium(*trim, guess);
  ASSERT_TRUE(trimmed.converged()) << trimmed.message;
  ContinuationOptions options;
  options.parameter_min = -0.4363;
  options.parameter_max = 0.4363;
  options.max_step = 2.0;
  options.initial_step = 0.1;
  options.max_steps = 5000;
  const Branch branch = Continue(aircraft, trim->AircraftPoint(trimmed.point), elevator, options);
  int index = -1;
  for (int k : branch.special)
    if (branch.points[k].type == PointType::kHopf &&
        std::abs(branch.points[k].parameter + 0.0340769) < 1e-6)
      index = k;
  ASSERT_GE(index, 0) << "the Dutch-roll Hopf point of the elevator branch";
  const OperatingPoint near = branch.At(index);
  HopfOptions on_beta;
  on_beta.normalise_component = beta;
  const HopfNormalForm h = ComputeHopfNormalForm(*aircraft, near, elevator, on_beta);
  ASSERT_NEAR(h.mu_c, -0.0340769066, 1e-8);
  ASSERT_NEAR(h.omega, 1.6792302, 1e-6);
  EXPECT_NEAR(h.beta2, 66.364781, 1e-4);

  TwoParameterOptions o;
  o.first_min = -0.4363;
  o.first_max = 0.4363;
  o.second_min = 0.2;
  o.second_max = 0.5;
  const TwoParameterCurve c = ContinueHopfCurve(aircraft, h, {elevator, xcg}, o);
  const CodimTwoPoint* hh = nullptr;
  for (const CodimTwoPoint& p : c.codim2)
    if (p.type == CodimTwoType::kDoubleHopf && !hh) hh = &p;
  ASSERT_NE(hh, nullptr);
  EXPECT_NEAR(c.points[hh->index].second, 0.3372438, 1e-6);
  EXPECT_NEAR(c.points[hh->index].first, -0.0978521, 1e-6);
  // Below the double-Hopf point in xcg the Dutch-roll Hopf point is the
  // stability boundary, and dangerous all along: beta2 from +12 to +27.5.
  const std::vector<BoundaryStretch> stretches = Stretches(c);
  ASSERT_FALSE(stretches.empty());
  EXPECT_EQ(stretches.front().kind, BoundaryKind::kDangerous);
  EXPECT_NEAR(stretches.front().second_min, 0.2510035, 1e-6);
  EXPECT_NEAR(stretches.front().second_max, 0.3372438, 1e-6);
  const CurveSample& low = c.points.front();
  ASSERT_TRUE(low.hopf.has_value());
  EXPECT_NEAR(low.first, -0.4363, 1e-12);
  EXPECT_NEAR(low.hopf->beta2, 12.0539, 1e-3);
  EXPECT_EQ(low.hopf->criticality(), HopfCriticality::kSubcritical);
  // A generalised Hopf point further on, with l2 = -83.6, and no GH point
  // at the zero-Hopf point where l1 changes sign through a pole.
  int gh = 0;
  for (const CodimTwoPoint& p : c.codim2) {
    if (p.type != CodimTwoType::kGeneralisedHopf) continue;
    ++gh;
    EXPECT_NEAR(c.points[p.index].second, 0.3648532, 1e-6);
  }
  EXPECT_EQ(gh, 1);
  EXPECT_FALSE(c.notes.empty());
}

}  // namespace
}  // namespace bifctl
