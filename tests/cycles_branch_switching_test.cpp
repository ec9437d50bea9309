// Branch switching at branch points of cycles (StartsFromCycleBranchPoint,
// cycle_start.hpp) against closed forms: a pitchfork and a transcritical
// point of cycles of an oscillator with a third state, whose new branches
// are known exactly; and HP115, whose symmetric wing-rock orbit has two
// pitchforks joined by a closed loop of asymmetric orbits, checked against
// direct simulation.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/driven_model.hpp"
#include "bifctl/simulate/simulation.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

// x, y: the circle x^2 + y^2 = 1 of period 2 pi, attracting; z: a third
// state along which the orbit z = 0 has the Floquet exponent mu.
std::string Oscillator(const std::string& z_equation) {
  return fmt::format(R"toml(
[states]
x = 1.0
y = 0.0
z = 0.0
[parameters]
mu = -0.3
[equations]
x = "x - y - x*(x^2 + y^2)"
y = "x + y - y*(x^2 + y^2)"
z = "{}"
)toml",
                     z_equation);
}

// The orbit (cos 2 pi s, sin 2 pi s, z) on a uniform mesh.
PeriodicOrbit Circle(int ntst, int ncol, double z) {
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(ntst);
  o.ncol = ncol;
  o.period = 2 * M_PI;
  o.nodes.resize(3, ntst * ncol + 1);
  for (int c = 0; c < o.node_count(); ++c) {
    const double s = 2 * M_PI * o.NodeTime(c);
    o.nodes.col(c) << std::cos(s), std::sin(s), z;
  }
  return o;
}

// The nontrivial multiplier along z: the one that is not the radial
// exp(-4 pi) of the circle.
double AlongZ(const CyclePoint& p) {
  double along_z = 0;
  for (const auto& m : p.multipliers.Nontrivial())
    if (std::abs(m - std::exp(-4 * M_PI)) > 1e-6) along_z = m.real();
  return along_z;
}

CycleOptions Options(double low, double high) {
  CycleOptions o;
  o.ntst = 20;
  o.parameter_min = low;
  o.parameter_max = high;
  o.max_step = 0.05;
  o.newton_tolerance = 1e-11;
  return o;
}

// The z = 0 branch from mu = -0.3 up to 0.3 with its one branch point, and
// the branches switched to there.
struct Switched {
  CycleBranch base;
  std::vector<CycleBranch> others;
};

Switched SwitchAtTheBranchPoint(const std::shared_ptr<TextModel>& model, bool keep_orbits = true) {
  CycleOptions o = Options(-0.3, 0.3);
  o.keep_orbits = keep_orbits;
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  Switched s;
  s.base = ContinueCycles(model, at, 0, StartFromOrbit(at, 0, Circle(o.ntst, o.ncol, 0.0), o), o);
  int bp = -1;
  for (int index : s.base.special)
    if (s.base.points[index].type == CyclePointType::kBranchPoint) {
      EXPECT_EQ(bp, -1) << "a second branch point";
      bp = index;
    }
  if (bp < 0) {
    ADD_FAILURE() << "no branch point on the z = 0 branch";
    return s;
  }
  EXPECT_NEAR(s.base.points[bp].parameter, 0.0, 1e-9);
  for (const CycleStart& start : StartsFromCycleBranchPoint(*model, s.base, bp, o))
    s.others.push_back(ContinueCycles(model, s.base.base, 0, start, o));
  return s;
}

// z' = mu z - z^3: a pitchfork of cycles at mu = 0, the new orbits
// z = +-sqrt(mu) for mu > 0, with the z-multiplier exp(2 pi (mu - 3 z^2)) =
// exp(-4 pi mu).
TEST(CycleBranchSwitching, PitchforkOfCyclesGivesBothHalvesOfTheNewBranch) {
  auto model = ModelFromText(Oscillator("mu*z - z^3"));
  const Switched s = SwitchAtTheBranchPoint(model);
  ASSERT_EQ(s.others.size(), 2u);
  double signs = 0;
  for (const CycleBranch& b : s.others) {
    EXPECT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
    EXPECT_GT(b.points.size(), 5u);
    EXPECT_TRUE(b.special.empty());
    const double sign = b.points.back().measures.maximum[2] > 0 ? 1.0 : -1.0;
    signs += sign;
    for (const CyclePoint& p : b.points) {
      ASSERT_GT(p.parameter, 0.0);
      const double z = sign * std::sqrt(p.parameter);
      EXPECT_NEAR(p.measures.minimum[2], z, 1e-9);
      EXPECT_NEAR(p.measures.maximum[2], z, 1e-9);
      EXPECT_NEAR(p.period(), 2 * M_PI, 1e-9);
      EXPECT_NEAR(p.measures.maximum[0], 1.0, 1e-7);
      // Multipliers 1, exp(-4 pi) (radial) and exp(-4 pi mu) (along z).
      EXPECT_NEAR(AlongZ(p), std::exp(-4 * M_PI * p.parameter), 1e-7) << p.parameter;
    }
    EXPECT_NEAR(b.points.back().parameter, 0.3, 1e-12);
  }
  EXPECT_EQ(signs, 0.0);  // one branch each way
}

// z' = mu z - z^2: a transcritical point of cycles at mu = 0 with the new
// branch z = mu on both sides, z-multiplier exp(2 pi (mu - 2 z)) =
// exp(-2 pi mu).
// The same without keeping the orbits of regular points (as when no JSON
// is written): the point before the branch point keeps its own, for the
// direction of the branch.
class Transcritical : public ::testing::TestWithParam<bool> {};

TEST_P(Transcritical, APointOfCyclesGivesTheCrossingBranch) {
  auto model = ModelFromText(Oscillator("mu*z - z^2"));
  const Switched s = SwitchAtTheBranchPoint(model, GetParam());
  ASSERT_EQ(s.others.size(), 2u);
  bool below = false, above = false;
  for (const CycleBranch& b : s.others) {
    EXPECT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
    const double end = b.points.back().parameter;
    below = below || end < 0;
    above = above || end > 0;
    EXPECT_NEAR(std::abs(end), 0.3, 1e-12);
    for (const CyclePoint& p : b.points) {
      EXPECT_NEAR(p.measures.minimum[2], p.parameter, 1e-9);
      EXPECT_NEAR(p.measures.maximum[2], p.parameter, 1e-9);
      EXPECT_NEAR(AlongZ(p), std::exp(-2 * M_PI * p.parameter), 1e-6) << p.parameter;
    }
  }
  EXPECT_TRUE(below && above);
}

INSTANTIATE_TEST_SUITE_P(CycleBranchSwitching, Transcritical, ::testing::Bool(),
                         [](const auto& info) {
                           return info.param ? std::string("KeepingOrbits")
                                             : std::string("WithoutOrbits");
                         });

// Where z = 0 has a nontrivial multiplier 1 only once the phase-shift one is
// counted, nothing is switched: a point that is no branch point is refused.
TEST(CycleBranchSwitching, APointWithOneMultiplierAtOneIsRefused) {
  auto model = ModelFromText(Oscillator("mu*z - z^3"));
  const CycleOptions o = Options(-0.3, 0.3);
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  const CycleBranch b =
      ContinueCycles(model, at, 0, StartFromOrbit(at, 0, Circle(o.ntst, o.ncol, 0.0), o), o);
  EXPECT_THROW(StartsFromCycleBranchPoint(*model, b, 0, o), NumericalError);
}

// The largest deviation (max norm) of a simulation started on the orbit of
// `point` from that orbit over ten periods.
double DeviationOverTenPeriods(const ModelPtr& model, OperatingPoint start, int parameter,
                               const CyclePoint& point) {
  start.p[parameter] = point.parameter;
  start.x = point.orbit.Evaluate(0.0);
  SimulationOptions simulation;
  simulation.t_end = 10 * point.period();
  simulation.output_step = point.period() / 40;
  simulation.integrator.relative_tolerance = 1e-12;
  simulation.integrator.absolute_tolerance = 1e-13;
  simulation.classify = false;
  const SimulationResult run =
      Simulate({std::make_shared<DrivenModel>(model), start, {}}, simulation);
  if (run.failed()) {
    ADD_FAILURE() << run.message;
    return INFINITY;
  }
  double deviation = 0;
  for (size_t k = 0; k < run.times.size(); ++k) {
    const double s = std::fmod(run.times[k] / point.period(), 1.0);
    deviation = std::max(deviation, (run.states.row(static_cast<Eigen::Index>(k)).transpose() -
                                     point.orbit.Evaluate(s))
                                        .lpNorm<Eigen::Infinity>());
  }
  return deviation;
}

// HP115 (open loop): the symmetric wing-rock orbit has branch points at
// alpha = 0.1042 and 0.1211 (docs/cycles.md); between them the orbits that
// break the symmetry form one closed loop through both: the half born at
// one pitchfork reaches the other and goes on as its mirror image back to
// the first. Its orbits are stable, asymmetric (the sideslip swings more to
// one side), and a simulation started on one stays on it.
TEST(CycleBranchSwitching, Hp115AsymmetricWingRockOrbitsFormALoopBetweenThePitchforks) {
  ModelPtr model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.27), alpha);
  CycleOptions o;
  o.parameter_min = 0.1;
  o.parameter_max = 0.3;
  const CycleBranch symmetric =
      ContinueCycles(model, h.point, alpha, StartFromHopf(*model, h, o), o);
  std::vector<int> bps;
  for (int index : symmetric.special)
    if (symmetric.points[index].type == CyclePointType::kBranchPoint) bps.push_back(index);
  ASSERT_EQ(bps.size(), 2u);
  const double upper = symmetric.points[bps[0]].parameter,
               lower = symmetric.points[bps[1]].parameter;
  EXPECT_NEAR(upper, 0.1211111, 1e-6);
  EXPECT_NEAR(lower, 0.1042359, 1e-6);

  const std::vector<CycleStart> starts = StartsFromCycleBranchPoint(*model, symmetric, bps[0], o);
  ASSERT_EQ(starts.size(), 2u);
  const CycleBranch loop = ContinueCycles(model, symmetric.base, alpha, starts[0], o);
  EXPECT_EQ(loop.termination, CycleTermination::kClosed) << loop.message;
  // No fold of cycles on it: where it turns at the other pitchfork (onto
  // the mirror image) a multiplier only touches 1.
  for (int index : loop.special) EXPECT_NE(loop.points[index].type, CyclePointType::kFold);
  double lowest = 1, highest = 0;
  for (const CyclePoint& p : loop.points) {
    lowest = std::min(lowest, p.parameter);
    highest = std::max(highest, p.parameter);
  }
  EXPECT_NEAR(lowest, lower, 1e-7);
  EXPECT_NEAR(highest, upper, 1e-7);

  double most_asymmetric = 0;
  const CyclePoint* probe = nullptr;
  for (const CyclePoint& p : loop.points) {
    EXPECT_GE(p.parameter, lower - 1e-7);
    EXPECT_LE(p.parameter, upper + 1e-7);
    const double asymmetry = std::abs(p.measures.maximum[0] + p.measures.minimum[0]);
    if (asymmetry > most_asymmetric) {
      most_asymmetric = asymmetry;
      probe = &p;
    }
  }
  ASSERT_NE(probe, nullptr);
  EXPECT_GT(most_asymmetric, 1e-2);  // max beta != -min beta
  EXPECT_EQ(probe->multipliers.stability, Stability::kStable);

  // Ten periods from a point of the orbit: the simulation stays on it.
  const double deviation = DeviationOverTenPeriods(model, symmetric.base, alpha, *probe);
  EXPECT_LT(deviation, 1e-6);
}

// The closed loop of the README's main report (the cubic dCn law that makes
// beta2 = -10.22): its symmetric orbit has a pitchfork at alpha = 0.1938,
// where asymmetric orbits are born that go on to alpha = 0.05 on both
// sides, mirror images of each other; stable ones stay under simulation.
TEST(CycleBranchSwitching, Hp115ClosedLoopAsymmetricOrbitsFromItsPitchfork) {
  const std::string out = ::testing::TempDir() + "/bifctl_switch_design";
  const testing::CommandResult r = testing::RunBifctl(
      "design hp115 --param alpha --input dCn --measure beta --terms cubic --target-beta2 -10.22 "
      "--near 0.275 --out " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ModelPtr model = TextModel::LoadFile(out + "/closed_loop.toml");
  const int alpha = model->info().ParameterIndex("alpha");
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.275), alpha);
  CycleOptions o;
  o.parameter_min = 0.05;
  o.parameter_max = 0.3;
  const CycleBranch symmetric =
      ContinueCycles(model, h.point, alpha, StartFromHopf(*model, h, o), o);
  int bp = -1;
  for (int index : symmetric.special)
    if (symmetric.points[index].type == CyclePointType::kBranchPoint) bp = index;
  ASSERT_GE(bp, 0);
  EXPECT_NEAR(symmetric.points[bp].parameter, 0.1938125, 1e-6);
  std::vector<double> beta_max;
  int simulated = 0;
  for (const CycleStart& start : StartsFromCycleBranchPoint(*model, symmetric, bp, o)) {
    const CycleBranch b = ContinueCycles(model, symmetric.base, alpha, start, o);
    EXPECT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
    EXPECT_NEAR(b.points.back().parameter, 0.05, 1e-12);
    const CyclePoint& end = b.points.back();
    beta_max.push_back(end.measures.maximum[0]);
    // Mirror images: the two ends swap the extremes of the sideslip.
    for (const CyclePoint* p : {&end, &b.points[b.points.size() / 2]}) {
      if (p->multipliers.stability != Stability::kStable) continue;
      EXPECT_LT(DeviationOverTenPeriods(model, symmetric.base, alpha, *p), 1e-6) << p->parameter;
      ++simulated;
    }
  }
  ASSERT_EQ(beta_max.size(), 2u);
  EXPECT_GT(std::abs(beta_max[0] - beta_max[1]), 1e-3);
  EXPECT_EQ(simulated, 4);  // all four are stable
}

}  // namespace
}  // namespace bifctl
