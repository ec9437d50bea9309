// Two-parameter continuation: a Hopf curve of 1000 points with the
// codimension-two test functions (BT, GH, ZH, HH), their location and the
// Hopf normal form (beta2, l1) at every point, on HP115 in (alpha, n3) and
// on the F-16 (13 states, table aerodynamics) in (elevator, xcg).

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace {

using bifctl::HopfNormalForm;
using bifctl::ModelPtr;
using bifctl::OperatingPoint;

struct Case {
  ModelPtr model;
  HopfNormalForm hopf;
  bifctl::ParameterPair parameters;
  bifctl::TwoParameterOptions options;
};

// A fixed step and a box wide enough that the curve takes all 1000 steps:
// the cost per point is what is measured, with the points where events are
// located included.
bifctl::TwoParameterOptions ThousandPoints(double step) {
  bifctl::TwoParameterOptions o;
  o.curve.initial_step = step;
  o.curve.min_step = step;
  o.curve.max_step = step;
  o.curve.max_steps = 1000;
  return o;
}

const Case& Hp115() {
  static const Case c = [] {
    Case k;
    k.model = bifctl::LoadModel("hp115");
    const auto& info = k.model->info();
    const int alpha = info.ParameterIndex("alpha"), n3 = info.ParameterIndex("n3");
    OperatingPoint at = OperatingPoint::Defaults(*k.model);
    at.p[alpha] = 0.2753;
    k.hopf = bifctl::ComputeHopfNormalForm(*k.model, at, alpha);
    k.parameters = {alpha, n3};
    k.options = ThousandPoints(0.01);
    k.options.first_min = 0.0;
    k.options.first_max = 1.5;
    k.options.second_min = -40.0;
    k.options.second_max = 40.0;
    return k;
  }();
  return c;
}

const std::string kF16Data = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";

// The Dutch-roll Hopf point of docs/aircraft.md (elevator branch from the
// level trim at 502 ft/s).
const Case& F16() {
  static const Case c = [] {
    Case k;
    auto aircraft = std::make_shared<bifctl::F16Model>(
        bifctl::F16Form::kFlight,
        bifctl::LoadF16Tables(kF16Data, bifctl::Interpolation::kCubicSpline));
    k.model = aircraft;
    const auto& info = aircraft->info();
    const int elevator = info.ParameterIndex("elevator"), xcg = info.ParameterIndex("xcg");
    const auto trim = std::make_shared<bifctl::TrimModel>(aircraft, bifctl::TrimOptions{});
    OperatingPoint guess = OperatingPoint::Defaults(*trim);
    guess.p[trim->info().ParameterIndex("V")] = 502.0;
    const bifctl::EquilibriumResult trimmed = bifctl::SolveEquilibrium(*trim, guess);
    bifctl::ContinuationOptions branch_options;
    branch_options.parameter_min = -0.4363;
    branch_options.parameter_max = 0.4363;
    branch_options.max_step = 2.0;
    branch_options.initial_step = 0.1;
    branch_options.max_steps = 5000;
    const bifctl::Branch branch =
        bifctl::Continue(aircraft, trim->AircraftPoint(trimmed.point), elevator, branch_options);
    for (int index : branch.special) {
      if (branch.points[index].type == bifctl::PointType::kHopf &&
          std::abs(branch.points[index].parameter + 0.0340769) < 1e-6) {
        bifctl::HopfOptions on_beta;
        on_beta.normalise_component = info.StateIndex("beta");
        k.hopf = bifctl::ComputeHopfNormalForm(*aircraft, branch.At(index), elevator, on_beta);
      }
    }
    k.parameters = {elevator, xcg};
    k.options = ThousandPoints(0.002);
    k.options.first_min = -0.4363;
    k.options.first_max = 0.4363;
    k.options.second_min = -1.0;
    k.options.second_max = 2.0;
    return k;
  }();
  return c;
}

void RunHopfCurve(benchmark::State& state, const Case& c) {
  int64_t points = 0;
  bifctl::TwoParameterCurve last;
  for (auto _ : state) {
    bifctl::TwoParameterCurve curve =
        bifctl::ContinueHopfCurve(c.model, c.hopf, c.parameters, c.options);
    points += static_cast<int64_t>(curve.points.size());
    benchmark::DoNotOptimize(curve.points.data());
    last = std::move(curve);
  }
  state.SetItemsProcessed(points);
  // The size of the work, so that a faster run cannot hide a shorter curve
  // or missed points.
  state.counters["points"] = static_cast<double>(last.points.size());
  state.counters["codim2"] = static_cast<double>(last.codim2.size());
}

void BM_HopfCurveHp115(benchmark::State& state) { RunHopfCurve(state, Hp115()); }
BENCHMARK(BM_HopfCurveHp115)->Unit(benchmark::kMillisecond);

void BM_HopfCurveF16(benchmark::State& state) {
  if (!std::filesystem::exists(kF16Data + "/cx.csv")) {
    state.SkipWithError(("F-16 data not found at " + kF16Data).c_str());
    return;
  }
  RunHopfCurve(state, F16());
}
BENCHMARK(BM_HopfCurveF16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
