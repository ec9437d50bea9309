// F-16 right-hand-side evaluations per second (13-state book model, linear
// tables; 8-state flight form, cubic tables; Jacobian by AD) and an
// equilibrium continuation of 500 points.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"

namespace bifctl {
namespace {

// Right-hand-side evaluations of `model` at `at`, one item each.
void MeasureRhs(benchmark::State& state, const Model& model, const OperatingPoint& at) {
  Eigen::VectorXd f(at.x.size());
  for (auto _ : state) {
    model.Evaluate(at.x.data(), at.p.data(), at.u.data(), f.data());
    benchmark::DoNotOptimize(f.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_F16FullRhs(benchmark::State& state) {
  const ModelPtr model = LoadModel("f16");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x << 500, 0.5, -0.2, -1, 1, -1, 0.7, -0.8, 0.9, 1000, 900, 10000, 90;
  MeasureRhs(state, *model, at);
}
BENCHMARK(BM_F16FullRhs);

// The same 8-state model built from models/f16.aircraft.toml: the cost of
// describing the aircraft as data (expression program plus tables).
void BM_F16FileFlightRhsCubic(benchmark::State& state) {
  // The source tree from this file's path (CMake compiles it by absolute path).
  const std::filesystem::path file =
      std::filesystem::path(__FILE__).parent_path().parent_path() / "models/f16.aircraft.toml";
  const ModelPtr model = LoadModel(file.string());
  MeasureRhs(state, *model, OperatingPoint::Defaults(*model));
}
BENCHMARK(BM_F16FileFlightRhsCubic);

void BM_F16FlightRhsCubic(benchmark::State& state) {
  const ModelPtr model = LoadModel("f16_flight");
  MeasureRhs(state, *model, OperatingPoint::Defaults(*model));
}
BENCHMARK(BM_F16FlightRhsCubic);

void BM_F16FlightJacobian(benchmark::State& state) {
  const ModelPtr model = LoadModel("f16_flight");
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  for (auto _ : state) benchmark::DoNotOptimize(StateJacobian(*model, at));
}
BENCHMARK(BM_F16FlightJacobian);

// 500 continuation steps of the roll-coupling form in aileron.
void BM_F16Continuation500(benchmark::State& state) {
  const ModelPtr model = LoadModel("f16_roll");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x << -0.1891775603, 1.04e-4, 1.3e-5, -0.1288974223, -1.8e-5;  // trim, docs/aircraft.md
  at.p[model->info().ParameterIndex("V")] = 350.0;
  at.p[model->info().ParameterIndex("altitude")] = 10000.0;
  at.p[model->info().ParameterIndex("elevator")] = -0.05;
  ContinuationOptions o;
  o.max_steps = 500;
  o.max_step = 0.002;
  o.initial_step = 0.001;
  o.parameter_min = -10.0;
  o.parameter_max = 10.0;
  int points = 0;
  for (auto _ : state) {
    const Branch b = Continue(model, at, model->info().ParameterIndex("aileron"), o);
    points = static_cast<int>(b.points.size());
  }
  state.counters["points"] = points;
}
BENCHMARK(BM_F16Continuation500)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bifctl

BENCHMARK_MAIN();
