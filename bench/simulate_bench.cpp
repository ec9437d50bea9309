// Time integration of HP115: accepted steps per second per core for the
// fixed-step rk4 (target: at least 10 million) and the adaptive methods,
// through Simulate() as the commands use it, on the built-in C++ model and
// on the same equations from models/hp115.toml; and the speed-up of an
// ensemble on 2 threads over 1 (target: at least 1.8x).
//
// Runs are on the wing-rock cycle (alpha = 0.27, beta0 = 0.05), with no
// samples and no steady-state analysis, so the steps are what is measured.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/simulate/ensemble.hpp"
#include "bifctl/simulate/simulation.hpp"

namespace {

using bifctl::IntegrationMethod;

enum class Kind { kCpp, kText };

std::shared_ptr<const bifctl::DrivenModel> Hp115(Kind kind) {
  static const auto cpp = std::make_shared<const bifctl::DrivenModel>(bifctl::LoadModel("hp115"));
  static const auto text = std::make_shared<const bifctl::DrivenModel>(
      bifctl::TextModel::LoadFile(std::string(BIFCTL_SOURCE_DIR) + "/models/hp115.toml"));
  return kind == Kind::kCpp ? cpp : text;
}

bifctl::SimulationProblem WingRock(Kind kind) {
  bifctl::SimulationProblem problem;
  problem.model = Hp115(kind);
  problem.start = bifctl::OperatingPoint::Defaults(problem.model->base());
  problem.start.p[0] = 0.27;
  problem.start.x[0] = 0.05;
  return problem;
}

bifctl::SimulationOptions Options(IntegrationMethod method, double t_end) {
  bifctl::SimulationOptions o;
  o.integrator.method = method;
  o.integrator.fixed_step = 0.01;
  o.integrator.relative_tolerance = 1e-8;
  o.integrator.absolute_tolerance = 1e-10;
  o.t_end = t_end;
  o.record_samples = false;
  o.classify = false;
  return o;
}

void BM_Steps(benchmark::State& state, Kind kind, IntegrationMethod method) {
  const bifctl::SimulationProblem problem = WingRock(kind);
  const bifctl::SimulationOptions options = Options(method, 1000);
  long long steps = 0, evaluations = 0;
  for (auto _ : state) {
    const bifctl::SimulationResult r = bifctl::Simulate(problem, options);
    benchmark::DoNotOptimize(r.x_final.data());
    steps += r.stats.accepted_steps;
    evaluations += r.stats.rhs_evaluations;
  }
  state.SetItemsProcessed(steps);  // items = accepted steps
  state.counters["evaluations/step"] =
      static_cast<double>(evaluations) / static_cast<double>(std::max(steps, 1LL));
}
BENCHMARK_CAPTURE(BM_Steps, rk4_cpp, Kind::kCpp, IntegrationMethod::kRungeKutta4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Steps, rk4_text, Kind::kText, IntegrationMethod::kRungeKutta4)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Steps, dopri5_cpp, Kind::kCpp, IntegrationMethod::kDormandPrince)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Steps, dopri5_text, Kind::kText, IntegrationMethod::kDormandPrince)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Steps, rosenbrock4_cpp, Kind::kCpp, IntegrationMethod::kRosenbrock)
    ->Unit(benchmark::kMillisecond);

// The same rk4 path on the built-in Lorenz system (a few multiplications
// per evaluation): what the integrator itself costs per step.
void BM_Rk4StepsLorenz(benchmark::State& state) {
  bifctl::SimulationProblem problem;
  problem.model = std::make_shared<const bifctl::DrivenModel>(bifctl::LoadModel("lorenz"));
  problem.start = bifctl::OperatingPoint::Defaults(problem.model->base());
  bifctl::SimulationOptions options = Options(IntegrationMethod::kRungeKutta4, 100);
  options.integrator.fixed_step = 0.001;
  long long steps = 0;
  for (auto _ : state) {
    const bifctl::SimulationResult r = bifctl::Simulate(problem, options);
    benchmark::DoNotOptimize(r.x_final.data());
    steps += r.stats.accepted_steps;
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_Rk4StepsLorenz)->Unit(benchmark::kMillisecond);

// One model evaluation: the floor under the cost of a step (rk4: 4 of them).
void BM_Evaluation(benchmark::State& state, Kind kind) {
  const bifctl::SimulationProblem problem = WingRock(kind);
  const bifctl::Model& model = problem.model->base();
  std::vector<double> x(problem.start.x.data(), problem.start.x.data() + 4), f(4);
  for (auto _ : state) {
    model.Evaluate(x.data(), problem.start.p.data(), problem.start.u.data(), f.data());
    x[0] = 0.05 + 1e-3 * f[1];
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_Evaluation, cpp, Kind::kCpp);
BENCHMARK_CAPTURE(BM_Evaluation, text, Kind::kText);

// 16 independent dopri5 runs (alpha from 0.26 to 0.29) on 1 and 2 threads,
// wall-clock time: the speed-up is the ratio of the two.
void BM_Ensemble(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  std::vector<bifctl::SimulationProblem> problems(16, WingRock(Kind::kCpp));
  for (size_t k = 0; k < problems.size(); ++k) problems[k].start.p[0] = 0.26 + 0.002 * k;
  const bifctl::SimulationOptions options = Options(IntegrationMethod::kDormandPrince, 500);
  for (auto _ : state) {
    const auto results = bifctl::SimulateEnsemble(problems, options, threads);
    benchmark::DoNotOptimize(results.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(problems.size()));
}
BENCHMARK(BM_Ensemble)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
