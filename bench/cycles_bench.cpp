// Periodic-orbit continuation: the HP115 wing-rock branch from its Hopf
// point (alpha = 0.2753) down to alpha = 0.10 with NCOL = 4 and AUTO-07p's
// recommended tolerances (EPSU = EPSL = 1e-7, EPSS = 1e-5; DS = 0.01,
// DSMAX = 0.05, mesh adaptation every 3 steps), for NTST = 25, 50, 100, 200.
// The counter "per_step" is the time per continuation step: it should grow
// linearly with NTST (the condensed solver's cost). bench/compare_auto.sh
// times AUTO-07p on the same continuation.
#include <benchmark/benchmark.h>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/builtin.hpp"

namespace bifctl {
namespace {

CycleOptions WingRockOptions(int ntst) {
  CycleOptions o;
  o.ntst = ntst;
  o.ncol = 4;
  o.adapt_every = 3;
  o.initial_step = 0.01;
  o.min_step = 1e-5;
  o.max_step = 0.05;
  o.newton_tolerance = 1e-7;
  o.locate_tolerance = 1e-5;
  o.parameter_min = 0.10;
  o.parameter_max = 0.6;
  return o;
}

void BM_Hp115WingRockBranch(benchmark::State& state) {
  const ModelPtr model = LoadModel("hp115");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p[0] = 0.27;
  const HopfNormalForm hopf = ComputeHopfNormalForm(*model, at, 0);
  const CycleOptions options = WingRockOptions(static_cast<int>(state.range(0)));
  int steps = 0, points = 0;
  for (auto _ : state) {
    const CycleBranch branch =
        ContinueCycles(model, hopf.point, 0, StartFromHopf(*model, hopf, options), options);
    steps = branch.points.back().step;
    points = static_cast<int>(branch.points.size());
    benchmark::DoNotOptimize(branch.points.back().period());
  }
  state.counters["steps"] = steps;
  state.counters["points"] = points;
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(steps) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Hp115WingRockBranch)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond);

// One factorization of the collocation Jacobian (both condensation stages)
// at a wing-rock orbit: the kernel whose cost is linear in NTST.
void BM_CondensedFactorization(benchmark::State& state) {
  const ModelPtr model = LoadModel("hp115");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p[0] = 0.27;
  const HopfNormalForm hopf = ComputeHopfNormalForm(*model, at, 0);
  CycleOptions options = WingRockOptions(static_cast<int>(state.range(0)));
  options.user_values = {0.2};
  options.parameter_min = 0.19;
  const CycleBranch branch =
      ContinueCycles(model, hopf.point, 0, StartFromHopf(*model, hopf, options), options);
  const CycleState y{branch.points.back().orbit, branch.points.back().parameter};
  const CollocationSystem system(model, hopf.point, 0, options.ncol);
  CondensedSolver solver;
  for (auto _ : state) benchmark::DoNotOptimize(system.FactorJacobian(y, &solver));
  state.counters["per_interval"] =
      benchmark::Counter(static_cast<double>(state.range(0)) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CondensedFactorization)
    ->Arg(25)
    ->Arg(50)
    ->Arg(100)
    ->Arg(200)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace bifctl

BENCHMARK_MAIN();
