// Cost of evaluating the HP115 right-hand side and its state Jacobian: the
// built-in C++ model against the same equations loaded from
// models/hp115.toml. Target: the text model no slower than 3x the C++ model.

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <array>
#include <random>
#include <string>
#include <vector>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/model/text_model.hpp"

namespace {

using bifctl::Model;
using bifctl::ModelPtr;
using bifctl::OperatingPoint;

enum class Kind { kCpp, kText };

// Loaded once: loading is not what is measured. Both are held as ModelPtr so
// every call goes through the virtual Model interface, as in the library.
const Model& GetModel(Kind kind) {
  static const ModelPtr cpp = bifctl::LoadModel("hp115");
  static const ModelPtr text =
      bifctl::TextModel::LoadFile(std::string(BIFCTL_SOURCE_DIR) + "/models/hp115.toml");
  return kind == Kind::kCpp ? *cpp : *text;
}

// A power of two so the cycling index is a mask, not a division.
constexpr int kStateCount = 64;
constexpr int kStates = 4;  // beta, p, r, phi

// The fixed-size arrays below assume HP115's four states.
bool CheckStateCount(benchmark::State& state, const Model& model) {
  if (model.info().state_count() == kStates) return true;
  state.SkipWithError("model does not have 4 states");
  return false;
}

// Random states around the origin (where the continuation runs), fixed seed
// so runs are comparable. Cycling through them keeps the compiler from
// hoisting or constant-folding anything out of the loop.
const std::vector<std::array<double, kStates>>& States() {
  static const auto states = [] {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> dist(-0.3, 0.3);
    std::vector<std::array<double, kStates>> v(kStateCount);
    for (auto& x : v)
      for (double& xi : x) xi = dist(rng);
    return v;
  }();
  return states;
}

// f(x, p, u) with p fixed: the common case (Newton corrector, equilibria).
// The text model may reuse its parameter-only instructions here.
void BM_Evaluate(benchmark::State& state, Kind kind) {
  const Model& model = GetModel(kind);
  if (!CheckStateCount(state, model)) return;
  const auto& states = States();
  const std::vector<double> p = model.info().DefaultParameters();
  const std::vector<double> u = model.info().DefaultInputs();
  std::array<double, kStates> f{};
  int i = 0;
  for (auto _ : state) {
    const double* x = states[i++ & (kStateCount - 1)].data();
    model.Evaluate(x, p.data(), u.data(), f.data());
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_Evaluate, cpp, Kind::kCpp);
BENCHMARK_CAPTURE(BM_Evaluate, text, Kind::kText);

// f(x, p, u) with alpha changing every call, as along a branch in alpha:
// defeats any caching of the parameter-only part, so this is the text
// model's worst case.
void BM_EvaluateVaryingAlpha(benchmark::State& state, Kind kind) {
  const Model& model = GetModel(kind);
  if (!CheckStateCount(state, model)) return;
  const auto& states = States();
  std::vector<double> p = model.info().DefaultParameters();
  const std::vector<double> u = model.info().DefaultInputs();
  const int alpha = model.info().ParameterIndex("alpha");
  std::array<double, kStates> f{};
  int i = 0;
  for (auto _ : state) {
    const int k = i++ & (kStateCount - 1);
    p[alpha] = 0.05 + 0.01 * k;
    model.Evaluate(states[k].data(), p.data(), u.data(), f.data());
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_EvaluateVaryingAlpha, cpp, Kind::kCpp);
BENCHMARK_CAPTURE(BM_EvaluateVaryingAlpha, text, Kind::kText);

// f_x by dual numbers (n evaluations plus the Eigen allocation): what each
// Newton iteration and eigenvalue computation pays.
void BM_StateJacobian(benchmark::State& state, Kind kind) {
  const Model& model = GetModel(kind);
  if (!CheckStateCount(state, model)) return;
  const auto& states = States();
  OperatingPoint at = OperatingPoint::Defaults(model);
  int i = 0;
  for (auto _ : state) {
    const auto& x = states[i++ & (kStateCount - 1)];
    for (int j = 0; j < kStates; ++j) at.x[j] = x[j];
    Eigen::MatrixXd jacobian = bifctl::StateJacobian(model, at);
    benchmark::DoNotOptimize(jacobian.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_StateJacobian, cpp, Kind::kCpp);
BENCHMARK_CAPTURE(BM_StateJacobian, text, Kind::kText);

}  // namespace

BENCHMARK_MAIN();
