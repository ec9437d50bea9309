// Periodic-orbit continuation against closed forms: the subcritical Hopf
// normal form with a quintic term (cycle radii, period, Floquet multipliers
// down to 1e-13, the fold of cycles at mu = -1/4), a Neimark-Sacker point of
// a product system, the convergence of the first orbits to the Hopf normal
// form at the expected orders, a start from a time series and the explicit
// end of a branch whose period grows without bound, and the HP115 wing-rock
// orbits against direct time integration (simulate/).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/simulate/periodic_orbit.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

CycleBranch FromHopf(ModelPtr model, const OperatingPoint& near, int parameter,
                     const CycleOptions& options) {
  const HopfNormalForm h = ComputeHopfNormalForm(*model, near, parameter);
  return ContinueCycles(model, h.point, parameter, StartFromHopf(*model, h, options), options);
}

std::vector<const CyclePoint*> Points(const CycleBranch& b, CyclePointType type) {
  std::vector<const CyclePoint*> out;
  for (const auto& p : b.points)
    if (p.type == type) out.push_back(&p);
  return out;
}

// The quintic Hopf model's orbit branch from mu = -0.6 to mu_max.
CycleOptions QuinticOptions(int ntst, double mu_max) {
  CycleOptions o;
  o.ntst = ntst;
  o.parameter_min = -0.6;
  o.parameter_max = mu_max;
  o.max_step = 0.1;
  return o;
}

TEST(CycleContinuation, QuinticHopfNormalFormMatchesTheClosedForm) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  CycleOptions o = QuinticOptions(30, 0.6);
  o.newton_tolerance = 1e-11;
  o.user_values = {-0.2, -0.1, 0.5};
  const CycleBranch b = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  ASSERT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
  EXPECT_NEAR(b.points.back().parameter, 0.6, 1e-12);
  // One fold of cycles, at mu = -1/4 with radius^2 = 1/2, and nothing else.
  ASSERT_EQ(b.special.size(), 6u);
  const auto folds = Points(b, CyclePointType::kFold);
  ASSERT_EQ(folds.size(), 1u);
  EXPECT_NEAR(folds[0]->parameter, -0.25, 1e-9);
  EXPECT_NEAR(folds[0]->Amplitude(0), std::sqrt(0.5), 1e-8);
  EXPECT_NEAR(folds[0]->period(), 2 * M_PI, 1e-9);
  EXPECT_NEAR(std::abs(folds[0]->parameter_rate), 0.0, 1e-6);
  // Every user point: radius^2 = (1 -+ sqrt(1 + 4 mu)) / 2 on the two sides
  // of the fold, period 2 pi, the multiplier exp(2 pi (mu + 3 r^2 - 5 r^4)).
  const auto user = Points(b, CyclePointType::kUserValue);
  ASSERT_EQ(user.size(), 5u);  // -0.1, -0.2 (small), -0.2, -0.1, 0.5 (large)
  for (size_t k = 0; k < user.size(); ++k) {
    const CyclePoint& p = *user[k];
    const double mu = p.parameter;
    const bool small = k < 2;
    const double r2 = 0.5 * (1.0 + (small ? -1.0 : 1.0) * std::sqrt(1.0 + 4.0 * mu));
    SCOPED_TRACE(::testing::Message() << "mu = " << mu << (small ? " small" : " large"));
    EXPECT_NEAR(p.Amplitude(0), std::sqrt(r2), 1e-9);
    EXPECT_NEAR(p.Amplitude(1), std::sqrt(r2), 1e-9);
    EXPECT_NEAR(p.measures.l2_norm, std::sqrt(r2), 1e-9);
    EXPECT_NEAR(p.period(), 2 * M_PI, 1e-9);
    const double expected = std::exp(2 * M_PI * (mu + 3 * r2 - 5 * r2 * r2));
    const Eigen::VectorXcd mu_nontrivial = p.multipliers.Nontrivial();
    ASSERT_EQ(mu_nontrivial.size(), 1);
    EXPECT_NEAR(mu_nontrivial[0].real() / expected, 1.0, 1e-6) << expected;
    EXPECT_LT(p.multipliers.trivial_error, 1e-9);
    EXPECT_EQ(p.multipliers.stability, small ? Stability::kUnstable : Stability::kStable);
  }
  // The multiplier 1.2e-13 at mu = 0.5 comes out to 1e-6 relative (above;
  // 6e-7 measured with NTST = 30: the discretisation error of its exponent).
  EXPECT_LT(user.back()->multipliers.Nontrivial()[0].real(), 1e-12);
}

TEST(CycleContinuation, WithoutKeepingOrbitsOnlySpecialPointsAndTheLastHaveThem) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  CycleOptions o = QuinticOptions(20, 0.3);
  o.user_values = {-0.1};
  const CycleBranch kept = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  o.keep_orbits = false;
  const CycleBranch lean = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  ASSERT_EQ(lean.points.size(), kept.points.size());
  ASSERT_GT(lean.points.size(), 10u);
  ASSERT_EQ(lean.special, kept.special);
  int stripped = 0;
  for (size_t i = 0; i < lean.points.size(); ++i) {
    const CyclePoint& p = lean.points[i];
    const CyclePoint& q = kept.points[i];
    // The same branch: parameters, periods and measures to the bit.
    EXPECT_EQ(p.parameter, q.parameter);
    EXPECT_EQ(p.period(), q.period());
    EXPECT_EQ(p.measures.l2_norm, q.measures.l2_norm);
    const bool orbit_kept = p.type != CyclePointType::kRegular || i + 1 == lean.points.size();
    if (orbit_kept) {
      EXPECT_EQ(p.orbit.nodes, q.orbit.nodes) << "point " << i;
    } else {
      EXPECT_EQ(p.orbit.nodes.size(), 0) << "point " << i;
      ++stripped;
    }
  }
  EXPECT_GT(stripped, 5);
}

TEST(CycleContinuation, ModelsBeyondTheFixedDimensionKernelsGiveTheClosedForm) {
  // The planar Hopf oscillator x' = mu x - y - x (x^2 + y^2), y' = x + mu y -
  // y (x^2 + y^2) (orbits of radius sqrt(mu), period 2 pi, multiplier
  // exp(-4 pi mu)) coupled one way into eight stable states z_k' = -k z_k + x^2:
  // ten states, past the kernels instantiated for n <= 8. The z_k follow x^2
  // and their multipliers are exp(-2 pi k).
  std::string text = "[states]\nx = 0\ny = 0\n";
  for (int k = 1; k <= 8; ++k) text += fmt::format("z{} = 0\n", k);
  text += "[parameters]\nmu = 0.05\n[equations]\n";
  text += "x = \"mu*x - y - x*(x^2 + y^2)\"\ny = \"x + mu*y - y*(x^2 + y^2)\"\n";
  for (int k = 1; k <= 8; ++k) text += fmt::format("z{} = \"-{}*z{} + x^2\"\n", k, k, k);
  const auto model = ModelFromText(text);
  CycleOptions o;
  o.ntst = 30;
  o.parameter_min = -0.1;
  o.parameter_max = 0.3;
  o.newton_tolerance = 1e-11;
  o.user_values = {0.2};
  const CycleBranch b = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  ASSERT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
  const auto user = Points(b, CyclePointType::kUserValue);
  ASSERT_EQ(user.size(), 1u);
  const CyclePoint& p = *user[0];
  EXPECT_NEAR(p.parameter, 0.2, 1e-12);
  EXPECT_NEAR(p.Amplitude(0), std::sqrt(0.2), 1e-9);
  EXPECT_NEAR(p.Amplitude(1), std::sqrt(0.2), 1e-9);
  EXPECT_NEAR(p.period(), 2 * M_PI, 1e-9);
  const Eigen::VectorXcd mu = p.multipliers.Nontrivial();
  ASSERT_EQ(mu.size(), 9);
  // The radial multiplier exp(-4 pi mu) is the largest nontrivial one.
  double largest = 0.0;
  for (int i = 0; i < mu.size(); ++i) largest = std::max(largest, std::abs(mu[i]));
  EXPECT_NEAR(largest / std::exp(-4 * M_PI * 0.2), 1.0, 1e-6);
  EXPECT_EQ(p.multipliers.stability, Stability::kStable);
}

TEST(CycleContinuation, FindsTheNeimarkSackerPointOfAProductSystem) {
  // A planar Hopf oscillator (radius sqrt(mu), period 2 pi) times a focus
  // whose eigenvalues mu - 1 +- 2.3 i cross at mu = 1: the cycle's
  // multipliers exp(2 pi (mu - 1 +- 2.3 i)) leave the unit circle there.
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
w = 0.0
[parameters]
mu = 0.1
[definitions]
g = "mu - x^2 - y^2"
[equations]
x = "g*x - y"
y = "x + g*y"
z = "(mu - 1)*z - 2.3*w + 0.1*z*x^2"
w = "2.3*z + (mu - 1)*w"
)toml");
  CycleOptions o;
  o.ntst = 30;
  o.parameter_max = 1.4;
  o.max_step = 0.2;
  o.newton_tolerance = 1e-11;
  const CycleBranch b = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  ASSERT_EQ(b.termination, CycleTermination::kParameterBound) << b.message;
  const auto ns = Points(b, CyclePointType::kNeimarkSacker);
  ASSERT_EQ(ns.size(), 1u);
  EXPECT_EQ(b.special.size(), 1u);
  // With the coupling 0.1 z x^2 the crossing moves. By Liouville's formula
  // the pair's |mu|^2 = exp(int_0^T trace) = exp(2 pi (2 (mu - 1) + 0.1
  // <x^2>)) with <x^2> = mu / 2 on the circle of radius sqrt(mu): |mu| = 1
  // at mu = 1 / 1.025 exactly.
  const double mu_ns = 1.0 / 1.025;
  EXPECT_NEAR(ns[0]->parameter, mu_ns, 1e-7);
  const Eigen::VectorXcd m = ns[0]->multipliers.Nontrivial();
  bool found = false;
  for (int k = 0; k < m.size(); ++k) {
    if (m[k].imag() > 0) {
      EXPECT_NEAR(std::abs(m[k]), 1.0, 1e-7);
      // The angle is near 2 pi 2.3 (mod 2 pi), not exactly: the coupling
      // varies along the orbit.
      EXPECT_NEAR(std::arg(m[k]), 2 * M_PI * 2.3 - 4 * M_PI, 5e-3);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  // Stable before, unstable after.
  EXPECT_EQ(b.points[b.special[0] - 1].multipliers.stability, Stability::kStable);
  EXPECT_EQ(b.points.back().multipliers.unstable_count, 2);
}

// Error of the normal-form prediction at a distance delta from mu_c.
struct PredictionError {
  double amplitude, period;
};

TEST(CycleContinuation, FirstOrbitsApproachTheHopfNormalFormAtTheExpectedOrder) {
  ModelPtr model = LoadModel("hp115");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.27), 0);
  const std::vector<double> deltas = {4e-3, 1e-3, 2.5e-4};
  CycleOptions o;
  o.initial_step = 1e-3;
  o.max_step = 0.02;
  o.newton_tolerance = 1e-12;
  for (double d : deltas) o.user_values.push_back(h.mu_c - d);
  o.parameter_min = h.mu_c - 5e-3;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  const auto user = Points(b, CyclePointType::kUserValue);
  ASSERT_EQ(user.size(), deltas.size()) << b.message;
  std::vector<PredictionError> errors;
  for (const CyclePoint* p : user) {
    errors.push_back({std::abs(p->Amplitude(0) / h.PredictedAmplitude(p->parameter, 0) - 1.0),
                      std::abs(p->period() / h.PredictedPeriod(p->parameter) - 1.0)});
  }
  // The user points come in the order met, the smallest delta first;
  // reversed, errors[k] belongs to deltas[k].
  std::reverse(errors.begin(), errors.end());
  for (size_t k = 0; k + 1 < errors.size(); ++k) {
    // Amplitude: relative error O(mu - mu_c); period: O((mu - mu_c)^2).
    const double amplitude_order =
        std::log(errors[k].amplitude / errors[k + 1].amplitude) / std::log(4.0);
    const double period_order = std::log(errors[k].period / errors[k + 1].period) / std::log(4.0);
    EXPECT_NEAR(amplitude_order, 1.0, 0.1) << errors[k].amplitude << " " << errors[k + 1].amplitude;
    EXPECT_NEAR(period_order, 2.0, 0.15) << errors[k].period << " " << errors[k + 1].period;
  }
  EXPECT_LT(errors.back().amplitude, 1e-3);
  EXPECT_LT(errors.back().period, 1e-6);
}

}  // namespace
}  // namespace bifctl

namespace bifctl {
namespace {

// The unit circle with theta' = omega - cos(theta) (and r' = r (1 - r^2)):
// period 2 pi / sqrt(omega^2 - 1), growing without bound as omega -> 1,
// where a saddle-node appears on the circle.
constexpr const char* kCircleModel = R"toml(
[states]
x = 1.0
y = 0.0
[parameters]
omega = 2.0
[definitions]
rho = "sqrt(x^2 + y^2)"
speed = "omega - x/rho"
[equations]
x = "x*(1 - rho^2) - y*speed"
y = "y*(1 - rho^2) + x*speed"
)toml";

TEST(CycleContinuation, StartsFromATimeSeriesAndStopsWhereThePeriodDiverges) {
  auto model = ModelFromText(kCircleModel);
  // Samples of the exact solution theta(t) = 2 atan(tan(s t / 2) / k),
  // s = sqrt(omega^2 - 1), k = sqrt((omega + 1)/(omega - 1)), over one
  // period and a bit.
  const double omega = 2.0, s = std::sqrt(omega * omega - 1), k = std::sqrt(3.0);
  const double period = 2 * M_PI / s;
  const int count = 300;
  Eigen::VectorXd t(count);
  Eigen::MatrixXd x(2, count);
  for (int q = 0; q < count; ++q) {
    t[q] = 1.2 * period * q / (count - 1);
    const double theta = 2 * std::atan2(std::sin(s * t[q] / 2), k * std::cos(s * t[q] / 2));
    x(0, q) = std::cos(theta);
    x(1, q) = std::sin(theta);
  }
  CycleOptions o;
  o.ntst = 40;
  o.direction = -1;
  o.parameter_min = 1.0;
  o.parameter_max = 3.0;
  o.max_step = 0.2;
  o.newton_tolerance = 1e-10;
  o.max_period_ratio = 20.0;
  o.user_values = {1.5, 1.1};
  const PeriodicOrbit orbit = OrbitFromTimeSeries(t, x, o.ntst, o.ncol);
  const OperatingPoint at = DefaultsWith(*model, "omega", omega);
  const CycleBranch b = ContinueCycles(model, at, 0, StartFromOrbit(at, 0, orbit, o), o);
  EXPECT_NEAR(b.points.front().period(), period, 1e-8);
  for (const auto* p : Points(b, CyclePointType::kUserValue)) {
    const double w = p->parameter;
    EXPECT_NEAR(p->period(), 2 * M_PI / std::sqrt(w * w - 1), 1e-7 * p->period()) << w;
    EXPECT_NEAR(p->Amplitude(0), 1.0, 1e-7);
  }
  EXPECT_EQ(Points(b, CyclePointType::kUserValue).size(), 2u);
  // The branch ends explicitly, keeping what it computed.
  EXPECT_EQ(b.termination, CycleTermination::kPeriodBound) << b.message;
  EXPECT_NE(b.message.find("homoclinic"), std::string::npos) << b.message;
  EXPECT_GT(b.points.back().period(), 20 * period);
  EXPECT_GT(b.points.size(), 10u);
  EXPECT_EQ(b.points.back().type, CyclePointType::kEnd);
}

// The stable wing-rock orbits computed by collocation are the ones a
// simulation (simulate/, Dormand-Prince with dense output) settles on from a
// small perturbation of the unstable equilibrium: same period, same extremes
// of every state, at several angles of attack below the Hopf point.
TEST(CycleContinuation, TheStableWingRockOrbitIsWhereASimulationSettles) {
  ModelPtr model = LoadModel("hp115");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.27), 0);
  CycleOptions o;
  o.parameter_min = 0.15;
  o.newton_tolerance = 1e-11;
  o.user_values = {0.27, 0.25, 0.2, 0.16};
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  const auto user = Points(b, CyclePointType::kUserValue);
  ASSERT_EQ(user.size(), 4u);

  SimulationOptions simulation;
  simulation.t_end = 20000;
  simulation.integrator.relative_tolerance = 1e-11;
  simulation.integrator.absolute_tolerance = 1e-13;
  simulation.steady_state.window = 30;
  simulation.steady_state.orbit_tolerance = 1e-8;
  for (const CyclePoint* point : user) {
    SCOPED_TRACE(point->parameter);
    EXPECT_EQ(point->multipliers.stability, Stability::kStable);
    OperatingPoint start = DefaultsWith(*model, "alpha", point->parameter);
    start.x = SolveEquilibrium(*model, start).point.x;
    start.x[0] += 0.01;  // a small sideslip perturbation
    const SimulatedOrbit settled = SimulatePeriodicOrbit(model, start, simulation, 400);
    EXPECT_NEAR(settled.period / point->period(), 1.0, 1e-8);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(settled.maximum[i] / point->measures.maximum[i], 1.0, 1e-6) << i;
      EXPECT_NEAR(settled.minimum[i] / point->measures.minimum[i], 1.0, 1e-6) << i;
    }
  }
}

// HP115 with n3 a relative 1e-6 from where beta2 vanishes (docs/hp115.md):
// along the first orbits alpha moves by less than the corrector's accuracy
// and the sign of d alpha/ds is rounding. Folds of cycles there are noise:
// none is listed, and the branch says why.
TEST(CycleContinuation, NoiseFoldsNextToANearlyDegenerateHopfPointAreNotListed) {
  auto model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const int n3 = model->info().ParameterIndex("n3");
  auto hopf_at = [&](double value) {
    OperatingPoint at = DefaultsWith(*model, "alpha", 0.275);
    at.p[n3] = value;
    return ComputeHopfNormalForm(*model, at, alpha);
  };
  const double beta2_0 = hopf_at(0.0).beta2, beta2_10 = hopf_at(-10.0).beta2;
  const double zero = beta2_0 * 10.0 / (beta2_10 - beta2_0);
  for (double offset : {-1.565e-6, 1.565e-6}) {
    const HopfNormalForm h = hopf_at(zero + offset);
    ASSERT_TRUE(h.nearly_degenerate());
    CycleOptions o;
    o.parameter_min = 0.1;
    o.parameter_max = 0.6;
    o.initial_step = 1e-5;
    o.max_steps = 60;
    const CycleBranch b = ContinueCycles(model, h.point, alpha, StartFromHopf(*model, h, o), o);
    for (int i : b.special) {
      const CyclePoint& p = b.points[i];
      if (p.type == CyclePointType::kFold)
        EXPECT_GT(std::abs(p.parameter - h.mu_c), 1e-8) << "a fold of noise at " << p.parameter;
    }
    ASSERT_FALSE(b.warnings.empty()) << offset;
    EXPECT_NE(b.warnings.front().find("is not resolved"), std::string::npos) << b.warnings.front();
  }
}

}  // namespace
}  // namespace bifctl

namespace bifctl {
namespace {

// A branch of orbits that would outgrow its budget stops there, keeping
// the points of the same branch without a budget.
TEST(CycleMemory, ABranchStopsAtTheBudgetWithThePointsOfTheUnlimitedBranch) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  CycleOptions o = QuinticOptions(20, 0.3);
  const CycleBranch full = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  ASSERT_GT(full.points.size(), 30u);
  ASSERT_NE(full.termination, CycleTermination::kMemoryLimit);
  const double point = CyclePointBytes(2, o.ntst, o.ncol, true);
  o.max_memory = MemoryBudget::Bytes(EstimateCycleMemory(2, o) + 20.5 * point);
  const CycleBranch cut = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  EXPECT_EQ(cut.termination, CycleTermination::kMemoryLimit);
  EXPECT_EQ(ToString(cut.termination), "memory_limit");
  EXPECT_NE(cut.message.find("stopped at the memory budget of"), std::string::npos) << cut.message;
  // Stopped before the next step could pass it (a point and an event).
  EXPECT_LE(cut.StoredBytes(), o.max_memory.bytes() - EstimateCycleMemory(2, o));
  EXPECT_GE(cut.points.size(), 15u);
  for (size_t k = 0; k < cut.points.size(); ++k) {
    EXPECT_EQ(cut.points[k].parameter, full.points[k].parameter) << k;
    EXPECT_EQ(cut.points[k].period(), full.points[k].period()) << k;
  }
}

TEST(CycleMemory, PointsCountTheirOrbitOnlyWhileTheyKeepIt) {
  const double lean = CyclePointBytes(4, 50, 4, false);
  const double kept = CyclePointBytes(4, 50, 4, true);
  EXPECT_EQ(kept - lean, HeapBlockBytes(8.0 * 4 * 201) + HeapBlockBytes(8.0 * 51));
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  CycleOptions o = QuinticOptions(20, 0.3);
  o.keep_orbits = false;
  const CycleBranch b = FromHopf(model, DefaultsWith(*model, "mu", 0.05), 0, o);
  double expected = 0.0;
  for (const CyclePoint& p : b.points)
    expected += CyclePointBytes(2, 20, o.ncol, p.orbit.nodes.size() > 0);
  EXPECT_EQ(b.StoredBytes(), expected);
  EXPECT_LT(b.StoredBytes(), b.points.size() * CyclePointBytes(2, 20, o.ncol, true));
}

// cycles --ntst 100000000 used to end in std::bad_alloc: the estimate
// refuses it before anything is allocated, also in the starts.
TEST(CycleMemory, MeshesThatCannotFitAreRefusedBeforeAllocating) {
  ModelPtr model = LoadModel("hp115");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "alpha", 0.27), 0);
  CycleOptions o;
  o.ntst = 100000000;
  // 2 solvers of NTST x 16 x 24 doubles of blocks and more: about 100 GB.
  EXPECT_GT(EstimateCycleMemory(4, o), 6e10);
  o.max_memory = MemoryBudget::Bytes(1e9);
  try {
    StartFromHopf(*model, h, o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "the collocation system of NTST 100000000 x NCOL 4 x 4 states needs about"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("more than the memory budget of 1.00 GB"),
              std::string::npos)
        << e.what();
  }
  o.ntst = kMaxCycleIntervals + 1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "NTST = 268435457: at most 268435456 mesh intervals");
  // The estimate is linear in NTST: two solvers and 30 orbits' worth.
  o.ntst = 1000;
  const double a = EstimateCycleMemory(4, o);
  o.ntst = 2000;
  const double b = EstimateCycleMemory(4, o);
  EXPECT_NEAR(b / a, 2.0, 0.01);
  EXPECT_GT(a, 2 * CondensedSolver::StorageBytes(4, 1000, 4, 2));
}

}  // namespace
}  // namespace bifctl
