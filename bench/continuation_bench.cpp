// Throughput of equilibrium continuation on HP115 (target: >= 20000 branch
// points per second, eigenvalues and bifurcation detection included) and the
// latency of locating a Hopf point with all its normal-form quantities
// (target: < 200 microseconds).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/model/text_model.hpp"

namespace {

using bifctl::ModelPtr;
using bifctl::OperatingPoint;

enum class Kind { kCpp, kText };

// Loaded once: loading is not what is measured.
ModelPtr GetModel(Kind kind) {
  static const ModelPtr cpp = bifctl::LoadModel("hp115");
  static const ModelPtr text =
      bifctl::TextModel::LoadFile(std::string(BIFCTL_SOURCE_DIR) + "/models/hp115.toml");
  return kind == Kind::kCpp ? cpp : text;
}

// The alpha branch from 0.05 to 0.6 with default detection; it crosses the
// Hopf point near alpha = 0.275, so event location is part of the cost.
// Items are branch points, so the report's items_per_second is points/s.
void BM_ContinueAlpha(benchmark::State& state, Kind kind, double max_step) {
  const ModelPtr model = GetModel(kind);
  const int alpha = model->info().ParameterIndex("alpha");
  OperatingPoint start = OperatingPoint::Defaults(*model);
  start.p[alpha] = 0.05;
  bifctl::ContinuationOptions options;
  options.parameter_min = 0.05;
  options.parameter_max = 0.6;
  options.max_step = max_step;
  // The default initial step (0.01) must not exceed the maximum.
  options.initial_step = std::min(options.initial_step, max_step);
  int64_t points = 0;
  bifctl::Branch last;
  for (auto _ : state) {
    bifctl::Branch branch = bifctl::Continue(model, start, alpha, options);
    points += static_cast<int64_t>(branch.points.size());
    benchmark::DoNotOptimize(branch.points.data());
    last = std::move(branch);
  }
  if (last.termination != bifctl::ContinuationTermination::kParameterBound) {
    state.SkipWithError(("branch ended early: " + last.message).c_str());
    return;
  }
  state.SetItemsProcessed(points);
  // Per-branch counts, so a faster run cannot hide a shorter branch or a
  // missed Hopf point.
  state.counters["points"] = static_cast<double>(last.points.size());
  state.counters["hopf"] = last.CountOf(bifctl::PointType::kHopf);
}
BENCHMARK_CAPTURE(BM_ContinueAlpha, cpp_step_0_05, Kind::kCpp, 0.05)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ContinueAlpha, cpp_step_0_002, Kind::kCpp, 0.002)
    ->Unit(benchmark::kMicrosecond);
// The text model on the same branch: the end-to-end cost of its evaluation.
BENCHMARK_CAPTURE(BM_ContinueAlpha, text_step_0_05, Kind::kText, 0.05)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ContinueAlpha, text_step_0_002, Kind::kText, 0.002)
    ->Unit(benchmark::kMicrosecond);

// Refinement from alpha = 0.27 onto the Hopf point (about 0.2753) and every
// normal-form coefficient there: the work of one HB row in `bifctl hopf`.
void BM_HopfNormalForm(benchmark::State& state, Kind kind) {
  const ModelPtr model = GetModel(kind);
  const int alpha = model->info().ParameterIndex("alpha");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p[alpha] = 0.27;
  for (auto _ : state) {
    bifctl::HopfNormalForm h = bifctl::ComputeHopfNormalForm(*model, at, alpha);
    benchmark::DoNotOptimize(h.c1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_HopfNormalForm, cpp, Kind::kCpp)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_HopfNormalForm, text, Kind::kText)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
