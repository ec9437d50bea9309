// Detection and location of bifurcations along equilibrium branches, on
// models whose bifurcation points are known in closed form.
#include "bifctl/continuation/branch_events.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "detection_models.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

ContinuationOptions Range(double from, double to) {
  ContinuationOptions o;
  o.parameter_min = std::min(from, to);
  o.parameter_max = std::max(from, to);
  o.direction = to > from ? 1 : -1;
  return o;
}

std::vector<const BranchPoint*> Special(const Branch& b, PointType type) {
  std::vector<const BranchPoint*> out;
  for (int i : b.special)
    if (b.points[i].type == type) out.push_back(&b.points[i]);
  return out;
}

std::vector<double> Parameters(const std::vector<const BranchPoint*>& points) {
  std::vector<double> out;
  for (const BranchPoint* p : points) out.push_back(p->parameter);
  std::sort(out.begin(), out.end());
  return out;
}

// The Brusselator with a = 1 has its Hopf point at b = 2: on the end of
// [1, 2], on the start of [2, 1] and [2, 3], inside [1.5, 2.5].
TEST(BranchEvents, HopfPointOnAnEndOfTheRangeIsFound) {
  auto model = LoadModel("brusselator");
  for (const auto& [from, to] : std::vector<std::pair<double, double>>{
           {1.0, 2.0}, {2.0, 1.0}, {2.0, 3.0}, {3.0, 2.0}, {1.5, 2.5}}) {
    OperatingPoint start = OperatingPoint::Defaults(*model);
    start.p << 1.0, from;
    start.x << 1.0, from;
    const Branch b = Continue(model, start, 1, Range(from, to));
    const auto hopf = Special(b, PointType::kHopf);
    ASSERT_EQ(hopf.size(), 1u) << from << " -> " << to;
    EXPECT_NEAR(hopf[0]->parameter, 2.0, 1e-9) << from << " -> " << to;
    EXPECT_TRUE(hopf[0]->located);
    // The normal form refines it onto the axis.
    const HopfNormalForm h = ComputeHopfNormalForm(*model, b.At(b.special[0]), 1);
    EXPECT_NEAR(h.mu_c, 2.0, 1e-12);
  }
}

// Re(lambda) = (mu - c)^2 - delta^2/4: two Hopf points delta apart, inside
// one step whatever the step.
TEST(BranchEvents, TwoHopfPointsOfOnePairWithinOneStepAreBothFound) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/hopf_pair.toml"));
  const double c = 0.3;
  for (double delta : {1e-4, 5e-5, 2e-5, 1e-5, 1e-6}) {
    for (const auto& [from, to] :
         std::vector<std::pair<double, double>>{{0.0, 0.6}, {0.31, 0.0}, {0.6, 0.0}, {0.2, 0.5}}) {
      for (double ds : {0.01, 0.05}) {
        OperatingPoint start = DefaultsWith(*model, "delta", delta);
        start.p[0] = from;
        ContinuationOptions o = Range(from, to);
        o.initial_step = ds;
        o.max_step = 0.05;
        const Branch b = Continue(model, start, 0, o);
        const auto hopf = Parameters(Special(b, PointType::kHopf));
        const std::string where = fmt::format("delta {} from {} to {} ds {}", delta, from, to, ds);
        ASSERT_EQ(hopf.size(), 2u) << where;
        EXPECT_NEAR(hopf[0], c - delta / 2, 1e-10) << where;
        EXPECT_NEAR(hopf[1], c + delta / 2, 1e-10) << where;
        EXPECT_TRUE(b.warnings.empty()) << where << ": " << b.warnings.front();
      }
    }
  }
}

TEST(BranchEvents, PairTouchingTheAxisWithinRoundingIsOneFlaggedPoint) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/hopf_pair.toml"));
  // delta = 1e-8: Re(lambda) dips to -2.5e-17, below rounding.
  const Branch b = Continue(model, DefaultsWith(*model, "delta", 1e-8), 0, Range(0.0, 0.6));
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 1u);
  EXPECT_TRUE(hopf[0]->tangency);
  EXPECT_NEAR(hopf[0]->parameter, 0.3, 1e-8);
  EXPECT_NE(hopf[0]->note.find("touches zero"), std::string::npos);
}

// An undamped oscillator: its pair sits on the imaginary axis for every
// parameter value and crosses nothing, at the ends of the range neither.
TEST(BranchEvents, PairOnTheAxisForEveryParameterIsNoHopfPoint) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
x = "y"
y = "-(1 + mu)*x - x^3"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 0.0), 0, Range(0.0, 1.0));
  EXPECT_EQ(b.CountOf(PointType::kHopf), 0);
  EXPECT_TRUE(b.warnings.empty());
}

TEST(BranchEvents, PairTurningBackShortOfTheAxisGivesNoHopfPoint) {
  // Re(lambda) = (mu - 0.3)^2 + 1e-12: never zero.
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[definitions]
g = "(mu - 0.3)^2 + 1e-12"
[equations]
x = "g*x - y - x*(x^2 + y^2)"
y = "x + g*y - y*(x^2 + y^2)"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 0.0), 0, Range(0.0, 0.6));
  EXPECT_EQ(b.CountOf(PointType::kHopf), 0);
  EXPECT_TRUE(b.warnings.empty());
}

// 15 and 40 oscillators with close frequencies crossing at random places,
// many within one step: each Hopf point found once, where it is. (The
// coupling is weak enough that the eigenvalues are well conditioned: with
// coupling c and eigenvalue gaps g they are sensitive to rounding like
// (c/g)^count.)
TEST(BranchEvents, ManyPairsCrossingInFewStepsAreEachFoundOnce) {
  for (const auto& [count, seed] :
       std::vector<std::pair<int, unsigned>>{{15, 1}, {15, 2}, {40, 3}}) {
    const testing::OscillatorChain chain =
        testing::MakeOscillatorChain(count, seed, 0.02, 0.3, 0.05);
    auto model = ModelFromText(chain.text);
    const Branch b = Continue(model, OperatingPoint::Defaults(*model), 0, Range(0.0, 0.35));
    const auto hopf = Parameters(Special(b, PointType::kHopf));
    ASSERT_EQ(hopf.size(), chain.hopf.size()) << count << " oscillators, seed " << seed;
    for (size_t k = 0; k < hopf.size(); ++k) EXPECT_NEAR(hopf[k], chain.hopf[k], 1e-9) << k;
  }
}

// Identical oscillators on a ring: the modes m and count - m cross at once.
TEST(BranchEvents, RepeatedPairIsOneHopfPointWithItsMultiplicity) {
  const double diffusion = 0.1;
  auto model = ModelFromText(testing::MakeOscillatorRing(6, diffusion));
  const Branch b = Continue(model, OperatingPoint::Defaults(*model), 0, Range(-0.05, 0.45));
  const auto hopf = Special(b, PointType::kHopf);
  // mu = 0 (m = 0), D (m = 1, 5), 3 D (m = 2, 4), 4 D (m = 3).
  ASSERT_EQ(hopf.size(), 4u);
  const double expected[] = {0.0, diffusion, 3 * diffusion, 4 * diffusion};
  const int multiplicity[] = {1, 2, 2, 1};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(hopf[k]->parameter, expected[k], 1e-9) << k;
    EXPECT_EQ(hopf[k]->multiplicity, multiplicity[k]) << k;
  }
  // A repeated pair has no normal form of a simple Hopf point.
  int index = 0;
  for (int i : b.special)
    if (b.points[i].type == PointType::kHopf && b.points[i].multiplicity == 2) index = i;
  EXPECT_THROW(ComputeHopfNormalForm(*model, b.At(index), 0), NumericalError);
}

// 20 Brusselator cells (40 states): every Hopf and branch point of the
// homogeneous branch, some close together, located where the closed form
// puts them.
TEST(BranchEvents, EveryBranchPointAndHopfPointOfADiffusiveChain) {
  const testing::BrusselatorChain chain = testing::MakeBrusselatorChain(20, 2.0, 2.0, 4.0, 4, 14);
  auto model = ModelFromText(chain.text);
  const Branch b = Continue(model, OperatingPoint::Defaults(*model),
                            model->info().ParameterIndex("b"), Range(4, 14));
  std::vector<std::pair<char, double>> found;
  for (int i : b.special) {
    const BranchPoint& p = b.points[i];
    EXPECT_TRUE(p.located) << p.note;
    found.push_back({p.type == PointType::kHopf          ? 'H'
                     : p.type == PointType::kBranchPoint ? 'B'
                                                         : '?',
                     p.parameter});
  }
  ASSERT_EQ(found.size(), chain.points.size());
  for (size_t k = 0; k < found.size(); ++k) {
    EXPECT_EQ(found[k].first, chain.points[k].first) << k;
    EXPECT_NEAR(found[k].second, chain.points[k].second, 1e-9) << k;
  }
}

// On the other branch of a pitchfork the parameter turns at the branch
// point; that is no fold.
TEST(BranchEvents, SwitchedPitchforkBranchHasNoFold) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = -0.5
[equations]
x = "mu*x - x^3"
y = "-2*y + x^2"
)toml");
  const ContinuationOptions o = Range(-0.5, 0.5);
  const Branch main = Continue(model, DefaultsWith(*model, "mu", -0.5), 0, o);
  ASSERT_EQ(main.CountOf(PointType::kBranchPoint), 1);
  const int bp = main.special[0];
  const Eigen::VectorXd t = BranchSwitchTangent(*model, main, bp);
  for (int sign : {+1, -1}) {
    OperatingPoint off = main.At(bp);
    off.x += sign * 0.1 * t.head(2);
    off.p[0] += sign * 0.1 * t[2];
    const Branch other = Continue(model, off, 0, o, Eigen::VectorXd(sign * t));
    EXPECT_EQ(other.CountOf(PointType::kFold), 0) << sign;
    EXPECT_EQ(other.CountOf(PointType::kBranchPoint), 0) << sign;
    // x^2 = mu on it, away from the branch point.
    EXPECT_NEAR(other.points.front().x[0] * other.points.front().x[0],
                other.points.front().parameter, 1e-10);
    EXPECT_GT(std::abs(other.points.front().x[0]), 0.05);
    EXPECT_NEAR(other.points.back().parameter, 0.5, 1e-12);
  }
}

// The model is NaN for |mu - 0.5| < 1e-9, where its Hopf point lies: the
// sign change is found, location fails, and the point is reported with its
// bracket instead of being dropped.
TEST(BranchEvents, DetectedEventThatCannotBeLocatedIsReportedNotDropped) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[definitions]
hole = "0*sqrt(abs(mu - 0.5) - 1e-9)"
[equations]
x = "(mu - 0.5)*x - y - x*(x^2 + y^2) + hole"
y = "x + (mu - 0.5)*y - y*(x^2 + y^2)"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 0.0), 0, Range(0.0, 1.0));
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 1u);
  EXPECT_FALSE(hopf[0]->located);
  EXPECT_LE(hopf[0]->bracket_low, 0.5);
  EXPECT_GE(hopf[0]->bracket_high, 0.5);
  EXPECT_LT(hopf[0]->psi_low, 0.0);
  EXPECT_GT(hopf[0]->psi_high, 0.0);
  EXPECT_NE(hopf[0]->note.find("detected but not located"), std::string::npos) << hopf[0]->note;
}

TEST(BranchEvents, SigmaRatesAndTrackingHelpers) {
  BranchSample s;
  s.t = Eigen::Vector2d(0.6, 0.8);
  s.eigenvalue_rate = Eigen::VectorXcd::Constant(1, std::complex<double>(2.0, 1.0));
  // d sigma / ds = 0.8 along (0, 1).
  const Eigen::VectorXcd r = SigmaRates(s, Eigen::Vector2d(0.0, 1.0));
  EXPECT_NEAR(std::abs(r[0] - std::complex<double>(2.5, 1.25)), 0.0, 1e-15);
  s.spectrum.eigenvalues.resize(4);
  s.spectrum.eigenvalues << std::complex<double>(0.1, 2.0), std::complex<double>(0.1, -2.0),
      std::complex<double>(0.0, 1.0), std::complex<double>(0.0, -1.0);
  EXPECT_EQ(TrackPair(s.spectrum, {0.05, 1.1}), 2);
  EXPECT_EQ(TrackPair(s.spectrum, {0.05, 1.9}), 0);
  EXPECT_NEAR(FrequencyTolerance(s.spectrum), 1e-8 * std::abs(std::complex<double>(0.1, 2.0)),
              1e-20);
}

}  // namespace
}  // namespace bifctl
