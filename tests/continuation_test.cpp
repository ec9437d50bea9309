#include "bifctl/continuation/continuation.hpp"

#include <gtest/gtest.h>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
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

TEST(Continuation, FoldLocatedWithCoefficients) {
  auto model = ModelFromText(R"toml(
[states]
x = 1.0
y = 0.0
[parameters]
mu = 1.0
[equations]
x = "mu - x^2"
y = "-y + x*y"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 1.0), 0, Range(1.0, -1.0));
  const auto folds = Special(b, PointType::kFold);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(folds[0]->parameter, 0.0, 1e-10);
  EXPECT_EQ(b.CountOf(PointType::kHopf), 0);
  // The branch turns back: after the fold x < 0 and the points are unstable.
  EXPECT_LT(b.points.back().x[0], 0.0);
  EXPECT_EQ(b.points.back().stability, Stability::kUnstable);
  const FoldNormalForm f = ComputeFoldNormalForm(*model, b.At(b.special[0]), 0);
  EXPECT_NEAR(f.l_q0_rr, -1.0, 1e-8);
  EXPECT_NEAR(f.l_f_mu, 1.0, 1e-12);
  EXPECT_EQ(b.termination, ContinuationTermination::kParameterBound);
  EXPECT_DOUBLE_EQ(b.points.back().parameter, 1.0);  // ends exactly on the bound
}

TEST(Continuation, PitchforkCoefficientsAndBranchSwitch) {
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
  const Branch b = Continue(model, DefaultsWith(*model, "mu", -0.5), 0, Range(-0.5, 0.5));
  const auto bps = Special(b, PointType::kBranchPoint);
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_NEAR(bps[0]->parameter, 0.0, 1e-10);
  const BranchPointNormalForm nf = ComputeBranchPointNormalForm(*model, b, b.special[0]);
  EXPECT_EQ(nf.kind, BranchPointKind::kPitchfork);
  EXPECT_NEAR(nf.beta1, 0.0, 1e-12);
  EXPECT_NEAR(nf.transversality, 1.0, 1e-10);
  // The math notes: x' = mu x - x^3 gives beta2 = -2 (here a0 = Q0 correction
  // from y: y = x^2/2 adds nothing to x', so beta2 stays -2), mu2 = 1.
  EXPECT_NEAR(nf.beta2, -2.0, 1e-10);
  EXPECT_NEAR(nf.mu2, 1.0, 1e-10);
  // The other branch: x^2 = mu.
  const Eigen::VectorXd t = BranchSwitchTangent(*model, b, b.special[0]);
  EXPECT_NEAR(std::abs(t[0]), 1.0, 1e-8);
  OperatingPoint start = b.At(b.special[0]);
  start.x += 0.05 * t.head(2);
  start.p[0] += 0.05 * t[2];
  ContinuationOptions o = Range(-0.5, 0.5);
  const Branch other = Continue(model, start, 0, o, Eigen::VectorXd(t));
  const BranchPoint& end = other.points.back();
  EXPECT_NEAR(end.parameter, 0.5, 1e-12);
  EXPECT_NEAR(end.x[0] * end.x[0], 0.5, 1e-9);
  EXPECT_EQ(end.stability, Stability::kStable);
}

TEST(Continuation, TranscriticalCoefficients) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
[parameters]
mu = -0.3
[equations]
x = "mu*x - x^2"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", -0.3), 0, Range(-0.3, 0.4));
  ASSERT_EQ(b.CountOf(PointType::kBranchPoint), 1);
  const BranchPointNormalForm nf = ComputeBranchPointNormalForm(*model, b, b.special[0]);
  EXPECT_EQ(nf.kind, BranchPointKind::kTranscritical);
  EXPECT_NEAR(nf.beta1, -1.0, 1e-12);  // the math notes' check
  EXPECT_NEAR(nf.mu1, 1.0, 1e-10);
  const Eigen::VectorXd t = BranchSwitchTangent(*model, b, b.special[0]);
  EXPECT_NEAR(t[0], t[1], 1e-8);  // the branch x = mu
}

// One complex pair crosses twice within a single step (Re lambda dips below
// zero on mu in (1, 1.002)); the Hermite check on the exact eigenvalue
// derivative finds both.
TEST(Continuation, TwoHopfPointsWithinOneStepAreBothFound) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.913
[definitions]
g = "(mu - 1)*(mu - 1.002)"
[equations]
x = "g*x - y - x*(x^2 + y^2)"
y = "x + g*y - y*(x^2 + y^2)"
)toml");
  ContinuationOptions o = Range(0.913, 1.2);
  o.initial_step = o.max_step = 0.05;
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 0.913), 0, o);
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 2u);
  EXPECT_NEAR(hopf[0]->parameter, 1.0, 1e-10);
  EXPECT_NEAR(hopf[1]->parameter, 1.002, 1e-10);
}

// Two different pairs cross the axis, in opposite directions, within one
// step: the unstable count does not change, yet both are found.
TEST(Continuation, OppositeCrossingsOfTwoPairsInOneStep) {
  auto model = ModelFromText(R"toml(
[states]
x1 = 0.0
y1 = 0.0
x2 = 0.0
y2 = 0.0
[parameters]
mu = 0.913
[equations]
x1 = "(mu - 1)*x1 - y1 - x1^3"
y1 = "x1 + (mu - 1)*y1 - y1^3"
x2 = "(1.001 - mu)*x2 - 3*y2 - x2^3"
y2 = "3*x2 + (1.001 - mu)*y2 - y2^3"
)toml");
  ContinuationOptions o = Range(0.913, 1.1);
  o.initial_step = o.max_step = 0.05;
  const Branch b = Continue(model, DefaultsWith(*model, "mu", 0.913), 0, o);
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 2u);
  EXPECT_NEAR(hopf[0]->parameter, 1.0, 1e-10);
  EXPECT_NEAR(hopf[1]->parameter, 1.001, 1e-10);
  EXPECT_NEAR(std::abs(hopf[0]->eigenvalues[0].imag()) + std::abs(hopf[1]->eigenvalues[0].imag()),
              4.0, 0.1);  // frequencies 1 and 3 (each at its own point)
}

// Two stable real eigenvalues mu -+ sqrt(k (mu0 - mu)) collide at mu0 =
// -0.001 and the pair mu +- i sqrt(k (mu - mu0)) crosses the axis at mu = 0,
// all within one step: at the ends of the step the pair is real at one end
// only, and the step's halves are looked at until it is complex at both.
TEST(Continuation, PairFormedAndCrossingWithinOneStepIsFound) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = -0.05
k = 0.01
mu0 = -0.001
[equations]
x = "mu*x + y - x^3"
y = "k*(mu0 - mu)*x + mu*y - y^3"
)toml");
  ContinuationOptions o = Range(-0.05, 0.05);
  o.initial_step = o.max_step = 0.1;
  const Branch b = Continue(model, DefaultsWith(*model, "mu", -0.05), 0, o);
  EXPECT_LE(b.points.size(), 5u);  // the step did span both events
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 1u);
  EXPECT_NEAR(hopf[0]->parameter, 0.0, 1e-10);
  EXPECT_NEAR(std::abs(hopf[0]->eigenvalues[0].imag()), std::sqrt(0.01 * 0.001), 1e-9);
  EXPECT_EQ(b.special.size(), 1u);  // no fold or branch point: the collision is not one
}

// Real eigenvalues +-1 at mu = 0 (sum zero): the bialternate-product test
// of other tools vanishes there, but it is a neutral saddle, not a Hopf point.
TEST(Continuation, NeutralSaddleIsNotAHopfPoint) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = -0.5
[equations]
x = "mu*x + y + x^3"
y = "x - y^3"
)toml");
  const Branch b = Continue(model, DefaultsWith(*model, "mu", -0.5), 0, Range(-0.5, 0.5));
  EXPECT_EQ(b.CountOf(PointType::kHopf), 0);
  EXPECT_EQ(b.CountOf(PointType::kFold), 0);
  // The trace (sum of the two real eigenvalues) did change sign.
  const auto& first = b.points.front().eigenvalues;
  const auto& last = b.points.back().eigenvalues;
  EXPECT_LT((first[0] + first[1]).real(), 0.0);
  EXPECT_GT((last[0] + last[1]).real(), 0.0);
  EXPECT_EQ(first[0].imag(), 0.0);
}

TEST(Continuation, BrusselatorHopfAtClosedFormLocation) {
  auto model = LoadModel("brusselator");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p << 1.5, 2.0;
  at.x << 1.5, 2.0 / 1.5;
  const Branch b = Continue(model, at, 1, Range(2.0, 4.0));
  const auto hopf = Special(b, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 1u);
  EXPECT_NEAR(hopf[0]->parameter, 1 + 1.5 * 1.5, 1e-10);
  EXPECT_NEAR(hopf[0]->x[1], hopf[0]->parameter / 1.5, 1e-10);
}

TEST(Continuation, LorenzPitchforkThenHopfOnTheSwitchedBranch) {
  auto model = LoadModel("lorenz");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x.setZero();
  at.p[1] = 0.5;
  ContinuationOptions o = Range(0.5, 30.0);
  o.max_step = 0.5;
  const Branch trivial = Continue(model, at, 1, o);
  const auto bps = Special(trivial, PointType::kBranchPoint);
  ASSERT_EQ(bps.size(), 1u);
  EXPECT_NEAR(bps[0]->parameter, 1.0, 1e-10);
  EXPECT_EQ(trivial.CountOf(PointType::kHopf), 0);

  const Eigen::VectorXd t = BranchSwitchTangent(*model, trivial, trivial.special[0]);
  OperatingPoint start = trivial.At(trivial.special[0]);
  start.x += 0.05 * t.head(3);
  start.p[1] += 0.05 * t[3];
  const Branch convective = Continue(model, start, 1, o, Eigen::VectorXd(t));
  const auto hopf = Special(convective, PointType::kHopf);
  ASSERT_EQ(hopf.size(), 1u);
  const double sigma = 10, beta = 8.0 / 3.0;
  EXPECT_NEAR(hopf[0]->parameter, sigma * (sigma + beta + 3) / (sigma - beta - 1), 1e-10);
  EXPECT_NEAR(std::abs(hopf[0]->x[0]), std::sqrt(beta * (hopf[0]->parameter - 1)), 1e-8);
}

TEST(Continuation, Hp115HopfPoint) {
  for (const std::string& source :
       {std::string("hp115"), testing::SourcePath("models/hp115.toml")}) {
    auto model = LoadModel(source);
    const Branch b = Continue(model, DefaultsWith(*model, "alpha", 0.05), 0, Range(0.05, 0.6));
    const auto hopf = Special(b, PointType::kHopf);
    ASSERT_EQ(hopf.size(), 1u) << source;
    EXPECT_NEAR(hopf[0]->parameter, 0.2753014971813611, 1e-10) << source;
    EXPECT_EQ(b.points.front().stability, Stability::kUnstable);  // wing rock below
    EXPECT_EQ(b.points.back().stability, Stability::kStable);
  }
}

TEST(Continuation, Hp115AsPrintedHasNoHopfPoint) {
  auto model = LoadModel(testing::SourcePath("models/hp115_as_printed.toml"));
  const Branch b = Continue(model, DefaultsWith(*model, "alpha", 0.001), 0, Range(0.001, 0.8));
  EXPECT_EQ(b.CountOf(PointType::kHopf), 0);
  EXPECT_EQ(b.termination, ContinuationTermination::kParameterBound);
}

TEST(Continuation, IteratorStepsMatchBatchCall) {
  auto model = LoadModel("hp115");
  const OperatingPoint at = DefaultsWith(*model, "alpha", 0.05);
  Continuation c(model, at, 0, Range(0.05, 0.6));
  int steps = 0;
  while (!c.done()) {
    c.Step();
    ++steps;
  }
  const Branch batch = Continue(model, at, 0, Range(0.05, 0.6));
  EXPECT_EQ(c.branch().points.size(), batch.points.size());
  EXPECT_GT(steps, 5);
}

TEST(Continuation, InvalidOptionsAreInputErrors) {
  auto model = LoadModel("hp115");
  ContinuationOptions o = Range(0.05, 0.6);
  o.min_step = -1;
  EXPECT_THROW(Continue(model, DefaultsWith(*model, "alpha", 0.05), 0, o), InputError);
  o = Range(0.05, 0.6);
  EXPECT_THROW(Continue(model, DefaultsWith(*model, "alpha", 0.9), 0, o), InputError);
}

TEST(Continuation, MaxStepsTerminationKeepsPoints) {
  auto model = LoadModel("hp115");
  ContinuationOptions o = Range(0.05, 0.6);
  o.max_steps = 3;
  const Branch b = Continue(model, DefaultsWith(*model, "alpha", 0.05), 0, o);
  EXPECT_EQ(b.termination, ContinuationTermination::kMaxSteps);
  EXPECT_EQ(b.points.size(), 4u);
  EXPECT_NE(b.message.find("maximum of 3 steps"), std::string::npos);
}

}  // namespace
}  // namespace bifctl

namespace bifctl {
namespace {

// A branch that would outgrow its memory budget stops there with the
// points it has, and they are the points of the same branch without a
// budget: the budget changes where it ends, nothing else.
TEST(ContinuationMemory, StopsAtTheBudgetWithThePointsOfTheUnlimitedBranch) {
  const ModelPtr model = LoadModel("hp115");
  OperatingPoint start = DefaultsWith(*model, "alpha", 0.05);
  ContinuationOptions o = Range(0.05, 0.6);
  o.initial_step = 0.001;
  o.max_step = 0.002;
  const Branch full = Continue(model, start, model->info().ParameterIndex("alpha"), o);
  ASSERT_EQ(full.termination, ContinuationTermination::kParameterBound);
  ASSERT_GT(full.points.size(), 200u);
  const double point = BranchPointBytes(4);
  o.max_memory = MemoryBudget::Bytes(100.5 * point);
  const Branch cut = Continue(model, start, model->info().ParameterIndex("alpha"), o);
  EXPECT_EQ(cut.termination, ContinuationTermination::kMemoryLimit);
  EXPECT_EQ(ToString(cut.termination), "memory_limit");
  // Stopped before the next step could pass the budget (a point and room
  // for an event).
  EXPECT_LE((cut.points.size() + 2) * point, o.max_memory.bytes() + 2 * point);
  EXPECT_GE(cut.points.size(), 97u);
  EXPECT_LE(cut.points.size() * point, o.max_memory.bytes());
  EXPECT_EQ(cut.points.back().type, PointType::kEnd);
  EXPECT_NE(
      cut.message.find("stopped at the memory budget of 59.5 KB: the 99 points kept take 58.6 KB"),
      std::string::npos)
      << cut.message;
  for (size_t k = 0; k + 1 < cut.points.size(); ++k) {
    EXPECT_EQ(cut.points[k].parameter, full.points[k].parameter) << k;
    EXPECT_EQ(cut.points[k].x, full.points[k].x) << k;
    EXPECT_EQ(cut.points[k].type, full.points[k].type) << k;
  }
}

TEST(ContinuationMemory, BytesOfAPointCountItsVectorsOnTheHeap) {
  // HP115: 4 states; x, the tangent (5) and the eigenvalues (4 complex).
  EXPECT_EQ(BranchPointBytes(4), 2.0 * sizeof(BranchPoint) + HeapBlockBytes(32) +
                                     HeapBlockBytes(40) + HeapBlockBytes(64));
  EXPECT_GT(BranchPointBytes(4), 2.0 * sizeof(BranchPoint) + 17 * 8);
}

TEST(ContinuationMemory, OptionsRejectANonPositiveBudgetAndInfiniteSteps) {
  ContinuationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  EXPECT_TRUE(o.max_memory.is_default());
  EXPECT_EQ(o.max_memory.bytes(), DefaultMemoryBudget());
  o.max_memory = MemoryBudget::Bytes(0);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "the memory budget must be positive");
  o = ContinuationOptions();
  o.max_step = INFINITY;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "the maximum step must be a number at least the minimum step");
  o = ContinuationOptions();
  o.min_step = NAN;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace bifctl
