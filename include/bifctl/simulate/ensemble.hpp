// Many independent runs over all cores (std::thread). Work is handed out
// one index at a time; each result is stored at its index, and every run is
// computed the same way whichever thread takes it, so results come back in
// input order and bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "bifctl/simulate/simulation.hpp"

namespace bifctl {

// Threads for `requested` (0: every core).
int ThreadCount(int requested);

// Calls body(i) for every i in [0, count) on `threads` threads and
// `progress(done)` from the calling thread about ten times a second and once
// at the end. When bodies throw, every index still runs, and the exception
// of the lowest index is rethrown.
void ParallelFor(int64_t count, int threads, const std::function<void(int64_t)>& body,
                 const std::function<void(int64_t)>& progress = {});

// One Simulate per problem, in parallel, results in the same order. The
// runs at a time share options.max_memory: each may keep its share (the
// budget divided by the number of threads), and one that reaches it stops
// with kMemoryLimit (the one way the thread count can change a result).
std::vector<SimulationResult> SimulateEnsemble(const std::vector<SimulationProblem>& problems,
                                               const SimulationOptions& options, int threads,
                                               const std::function<void(int64_t)>& progress = {});

}  // namespace bifctl
