// Time integration against closed-form solutions, for every method; time
// histories at the requested samples (dense output); breakpoints of signals;
// divergence and NaN reported with the time and state.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/simulation.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

using testing::ProblemFromText;

// x' = A x with A = [[-0.5, 2], [-2, -0.5]]: x(t) = e^{-t/2} R(-2t) x0.
const char* kLinear = R"toml(
[states]
x = 1.0
y = 0.5
[equations]
x = "-0.5*x + 2*y"
y = "-2*x - 0.5*y"
)toml";

Eigen::Vector2d LinearSolution(double t) {
  const double c = std::cos(2 * t), s = std::sin(2 * t), d = std::exp(-0.5 * t);
  return d * Eigen::Vector2d(c * 1.0 + s * 0.5, -s * 1.0 + c * 0.5);
}

double MaxSampleError(const SimulationResult& r) {
  double error = 0;
  for (size_t k = 0; k < r.times.size(); ++k)
    error = std::max(
        error, (r.states.row(k).transpose() - LinearSolution(r.times[k])).cwiseAbs().maxCoeff());
  return error;
}

SimulationOptions Options(IntegrationMethod method, double t_end) {
  SimulationOptions o;
  o.integrator.method = method;
  o.t_end = t_end;
  o.output_step = 0.1;
  o.classify = false;
  return o;
}

TEST(Simulate, LinearSystemDormandPrinceMatchesClosedFormAtEverySample) {
  SimulationOptions o = Options(IntegrationMethod::kDormandPrince, 10);
  o.integrator.relative_tolerance = 1e-11;
  o.integrator.absolute_tolerance = 1e-13;
  const SimulationResult r = Simulate(ProblemFromText(kLinear), o);
  ASSERT_EQ(r.termination, SimulationTermination::kReachedEnd) << r.message;
  ASSERT_EQ(r.times.size(), 101u);
  EXPECT_DOUBLE_EQ(r.times.back(), 10.0);
  EXPECT_LT(MaxSampleError(r), 1e-10);
  EXPECT_LT((r.x_final - LinearSolution(10)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Simulate, LinearSystemRosenbrockWithExactJacobian) {
  SimulationOptions o = Options(IntegrationMethod::kRosenbrock, 10);
  o.integrator.relative_tolerance = 1e-9;
  o.integrator.absolute_tolerance = 1e-11;
  const SimulationResult r = Simulate(ProblemFromText(kLinear), o);
  ASSERT_EQ(r.termination, SimulationTermination::kReachedEnd) << r.message;
  EXPECT_LT(MaxSampleError(r), 1e-7);
  EXPECT_GT(r.stats.jacobian_evaluations, 0);
}

TEST(Simulate, LinearSystemFixedStepRungeKuttaIsFourthOrder) {
  SimulationOptions o = Options(IntegrationMethod::kRungeKutta4, 10);
  o.integrator.fixed_step = 0.01;
  const SimulationResult coarse = Simulate(ProblemFromText(kLinear), o);
  o.integrator.fixed_step = 0.005;
  const SimulationResult fine = Simulate(ProblemFromText(kLinear), o);
  EXPECT_EQ(coarse.stats.accepted_steps, 1000);
  EXPECT_EQ(coarse.stats.rhs_evaluations, 4 * 1000 + 1);
  const double e1 = (coarse.x_final - LinearSolution(10)).cwiseAbs().maxCoeff();
  const double e2 = (fine.x_final - LinearSolution(10)).cwiseAbs().maxCoeff();
  EXPECT_LT(e1, 1e-8);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);  // halving the step: 2^4
}

// The fixed-step method keeps small states in fixed-size arrays and larger
// ones in vectors: both give the classical fourth-order result. x_i' =
// -x_i / i for i = 1..N, exact x_i = exp(-t / i); one step of RK4 multiplies
// by the degree-4 Taylor polynomial of exp(-h / i).
TEST(Simulate, FixedStepRungeKuttaOnSmallAndLargeSystems) {
  for (int count : {3, 16, 17, 24}) {
    std::string text = "[states]\n";
    for (int i = 1; i <= count; ++i) text += fmt::format("x{} = 1.0\n", i);
    text += "[equations]\n";
    for (int i = 1; i <= count; ++i) text += fmt::format("x{} = \"-x{}/{}\"\n", i, i, i);
    SimulationOptions o = Options(IntegrationMethod::kRungeKutta4, 2);
    o.integrator.fixed_step = 0.1;
    const SimulationResult r = Simulate(ProblemFromText(text), o);
    ASSERT_EQ(r.termination, SimulationTermination::kReachedEnd) << r.message;
    EXPECT_EQ(r.stats.accepted_steps, 20);
    for (int i = 1; i <= count; ++i) {
      const double z = -0.1 / i;
      const double factor = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
      EXPECT_NEAR(r.x_final[i - 1], std::pow(factor, 20), 1e-14) << count << " " << i;
      EXPECT_NEAR(r.x_final[i - 1], std::exp(-2.0 / i), 3e-7) << count << " " << i;
    }
  }
}

// x1' = -1000 x1, x2' = -x2: the Rosenbrock method is not limited by
// stability, Dormand-Prince is (about 3.3 / 1000 per step).
TEST(Simulate, StiffSystemRosenbrockTakesFarFewerSteps) {
  const char* stiff = R"toml(
[states]
a = 1.0
b = 1.0
[equations]
a = "-1000*a"
b = "-b"
)toml";
  SimulationOptions o = Options(IntegrationMethod::kRosenbrock, 10);
  o.integrator.relative_tolerance = 1e-6;
  o.integrator.absolute_tolerance = 1e-9;
  const SimulationResult rosenbrock = Simulate(ProblemFromText(stiff), o);
  o.integrator.method = IntegrationMethod::kDormandPrince;
  const SimulationResult dopri = Simulate(ProblemFromText(stiff), o);
  EXPECT_NEAR(rosenbrock.x_final[1], std::exp(-10.0), 1e-8);
  EXPECT_NEAR(dopri.x_final[1], std::exp(-10.0), 1e-8);
  EXPECT_LT(rosenbrock.stats.accepted_steps, 300);
  EXPECT_GT(dopri.stats.accepted_steps, 2000);
}

// The Hopf normal form in polar form: r' = r (mu - r^2), theta' = 1, so
// r(t) = sqrt(mu / (1 + (mu / r0^2 - 1) e^{-2 mu t})), theta = t.
TEST(Simulate, HopfNormalFormTrajectoryMatchesClosedForm) {
  SimulationOptions o = Options(IntegrationMethod::kDormandPrince, 50);
  o.integrator.relative_tolerance = 1e-11;
  o.integrator.absolute_tolerance = 1e-13;
  const SimulationResult r = Simulate(ProblemFromText(testing::kHopfNormalForm), o);
  const double mu = 0.04, r0 = 0.1;
  double error = 0;
  for (size_t k = 0; k < r.times.size(); ++k) {
    const double t = r.times[k];
    const double radius = std::sqrt(mu / (1 + (mu / (r0 * r0) - 1) * std::exp(-2 * mu * t)));
    error = std::max(error, std::abs(r.states(k, 0) - radius * std::cos(t)));
    error = std::max(error, std::abs(r.states(k, 1) - radius * std::sin(t)));
  }
  EXPECT_LT(error, 1e-9);
}

// x' = u with u = step(t0=1, amplitude=2): x = 2 max(0, t - 1). The
// integrator restarts at the breakpoint, so the kink costs no accuracy.
TEST(Simulate, StepInputIsIntegratedExactlyAcrossItsBreakpoint) {
  const char* ramp = R"toml(
[states]
x = 0.0
[inputs]
u = 0.0
[equations]
x = "u"
)toml";
  SimulationOptions o = Options(IntegrationMethod::kDormandPrince, 3);
  const SimulationResult r = Simulate(ProblemFromText(ramp, {"u=step(t0=1, amplitude=2)"}), o);
  EXPECT_NEAR(r.x_final[0], 4.0, 1e-12);
  for (size_t k = 0; k < r.times.size(); ++k) {
    EXPECT_NEAR(r.states(k, 0), 2 * std::max(0.0, r.times[k] - 1), 1e-12) << r.times[k];
    EXPECT_DOUBLE_EQ(r.inputs(k, 0), r.times[k] < 1 ? 0.0 : 2.0) << r.times[k];
  }
  // A doublet integrates to zero; a pulse to amplitude * width.
  EXPECT_NEAR(
      Simulate(ProblemFromText(ramp, {"u=doublet(t0=0.5, width=0.7, amplitude=3)"}), o).x_final[0],
      0.0, 1e-12);
  EXPECT_NEAR(
      Simulate(ProblemFromText(ramp, {"u=pulse(t0=0.25, width=0.5, amplitude=3)"}), o).x_final[0],
      1.5, 1e-12);
  // A sweep with f0 = f1 is a sine: x = A (1 - cos(2 pi f tau)) / (2 pi f).
  SimulationOptions fine = o;
  fine.integrator.relative_tolerance = 1e-12;
  fine.integrator.absolute_tolerance = 1e-14;
  const double x = Simulate(ProblemFromText(ramp, {"u=sweep(t0=0.5, duration=2, f0=0.3, f1=0.3, "
                                                   "amplitude=1.5)"}),
                            fine)
                       .x_final[0];
  EXPECT_NEAR(x, 1.5 * (1 - std::cos(2 * M_PI * 0.3 * 2)) / (2 * M_PI * 0.3), 1e-10);
}

// x' = u, u = -2 x + 0.5 t: x = (x0 - c) e^{-2t} + 0.25 t - 0.125 with
// c = -0.125. The Rosenbrock method gets J = -2 and df/dt = 0.5 through the
// law.
TEST(Simulate, FeedbackLawOfStateAndTimeWithEveryMethod) {
  const char* plant = R"toml(
[states]
x = 1.0
[inputs]
u = 0.0
[equations]
x = "u"
)toml";
  const auto exact = [](double t) { return 1.125 * std::exp(-2 * t) + 0.25 * t - 0.125; };
  for (auto method : {IntegrationMethod::kDormandPrince, IntegrationMethod::kRosenbrock,
                      IntegrationMethod::kRungeKutta4}) {
    SimulationOptions o = Options(method, 4);
    o.integrator.fixed_step = 1e-3;
    o.integrator.relative_tolerance = 1e-10;
    o.integrator.absolute_tolerance = 1e-12;
    const SimulationResult r = Simulate(ProblemFromText(plant, {"u=-2*x + 0.5*t"}), o);
    EXPECT_NEAR(r.x_final[0], exact(4), 1e-8) << ToString(method);
    EXPECT_NEAR(r.inputs(r.inputs.rows() - 1, 0), -2 * exact(4) + 2.0, 1e-7);
  }
}

TEST(Simulate, DivergenceIsReportedWhereTheBoundIsPassed) {
  // x' = x^2 from 1: x = 1 / (1 - t) blows up at t = 1.
  const char* blowup = "[states]\nx = 1.0\n[equations]\nx = \"x^2\"\n";
  SimulationOptions o = Options(IntegrationMethod::kDormandPrince, 5);
  o.steady_state.divergence_bound = 1e6;
  const SimulationResult r = Simulate(ProblemFromText(blowup), o);
  EXPECT_EQ(r.termination, SimulationTermination::kDiverged);
  EXPECT_EQ(r.steady_state.kind, SteadyStateKind::kDiverged);
  EXPECT_GT(r.x_final[0], 1e6);
  EXPECT_NEAR(r.t_final, 1.0, 1e-5);
}

TEST(Simulate, NanStopsTheRunWithTimeAndState) {
  // y' = sqrt(x) with x = 1 - t: NaN from t = 1 on.
  const char* nan = R"toml(
[states]
x = 1.0
y = 0.0
[equations]
x = "-1"
y = "sqrt(x)"
)toml";
  const SimulationResult r =
      Simulate(ProblemFromText(nan), Options(IntegrationMethod::kDormandPrince, 3));
  EXPECT_EQ(r.termination, SimulationTermination::kNonFinite);
  EXPECT_TRUE(r.failed());
  EXPECT_NEAR(r.t_final, 1.0, 1e-6);
  EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("in the step after t = 1 (x="), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("y=0.666666"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(r.x_final[1]));
  EXPECT_NEAR(r.x_final[1], 2.0 / 3.0, 1e-4);
}

TEST(Simulate, InvalidOptionsAreInputErrors) {
  SimulationOptions o;
  o.integrator.relative_tolerance = 0;
  o.integrator.absolute_tolerance = 0;
  EXPECT_THROW(Simulate(ProblemFromText(kLinear), o), InputError);
  o = SimulationOptions();
  o.t_end = 0;
  EXPECT_THROW(Simulate(ProblemFromText(kLinear), o), InputError);
}

}  // namespace
}  // namespace bifctl

namespace bifctl {
namespace {

// A run that would keep more than its budget (here the steady-state window
// of a run until settled whose first check is far away: a quarter of 1e9)
// stops there, with its samples up to that time and the state of the run
// without a budget there.
TEST(SimulateMemory, ARunStopsAtTheBudgetWithItsSamplesSoFar) {
  SimulationOptions o = Options(IntegrationMethod::kRungeKutta4, 1e9);
  o.integrator.fixed_step = 0.01;
  o.output_step = 1e5;
  o.stop_when_settled = true;
  o.classify = true;
  o.max_memory = MemoryBudget::Bytes(1e6);
  const SimulationResult r = Simulate(ProblemFromText(kLinear), o);
  EXPECT_EQ(r.termination, SimulationTermination::kMemoryLimit) << r.message;
  EXPECT_EQ(ToString(r.termination), "memory limit");
  EXPECT_TRUE(r.failed());
  EXPECT_EQ(r.steady_state.kind, SteadyStateKind::kUndecided);
  EXPECT_NE(r.message.find("at the memory budget of 1.00 MB: the steady-state window ("),
            std::string::npos)
      << r.message;
  // 2 states: 5 doubles a step in the window, whose buffers double: 12,500
  // to 25,000 steps of 0.01 fit into 1 MB.
  EXPECT_GT(r.t_final, 125.0);
  EXPECT_LT(r.t_final, 250.0);
  ASSERT_EQ(r.times.size(), 2u);
  EXPECT_EQ(r.times.front(), 0.0);
  EXPECT_EQ(r.times.back(), r.t_final);
  SimulationOptions unlimited = o;
  unlimited.t_end = r.t_final;
  unlimited.stop_when_settled = false;
  unlimited.max_memory = MemoryBudget::Bytes(1e12);
  const SimulationResult reference = Simulate(ProblemFromText(kLinear), unlimited);
  ASSERT_EQ(reference.termination, SimulationTermination::kReachedEnd);
  EXPECT_LT((r.x_final - reference.x_final).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((r.x_final - LinearSolution(r.t_final)).cwiseAbs().maxCoeff(), 1e-9);
}

// The samples are known before the run: a run whose samples cannot fit is
// refused before it starts.
TEST(SimulateMemory, SamplesThatCannotFitAreRefused) {
  SimulationOptions o = Options(IntegrationMethod::kDormandPrince, 1e6);
  o.output_step = 0.1;
  EXPECT_EQ(SimulationSampleCount(o), 1e7 + 3);
  // Time, 2 states, no inputs: 3 doubles, three times over.
  EXPECT_EQ(SimulationSampleBytes(o, 2, 0), (1e7 + 3) * 8 * 3 * 3);
  o.max_memory = MemoryBudget::Bytes(1e8);
  try {
    Simulate(ProblemFromText(kLinear), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the 10000003 samples of the time history (2 states and "
                                         "0 inputs each) would take 720 MB, more than the memory "
                                         "budget of 100 MB"),
              std::string::npos)
        << e.what();
  }
  o.record_samples = false;
  EXPECT_EQ(SimulationSampleBytes(o, 2, 0), 0.0);
}

TEST(SimulateMemory, OptionsRejectANegativeOutputStep) {
  SimulationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.output_step = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "the output step must be a positive number (or 0 for 1000 intervals)");
  o.output_step = 0;
  o.max_memory = MemoryBudget::Bytes(-1);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "the memory budget must be positive");
}

}  // namespace
}  // namespace bifctl
