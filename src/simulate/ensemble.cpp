#include "bifctl/simulate/ensemble.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace bifctl {

int ThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

void ParallelFor(int64_t count, int threads, const std::function<void(int64_t)>& body,
                 const std::function<void(int64_t)>& progress) {
  if (count <= 0) {
    if (progress) progress(0);
    return;
  }
  threads = static_cast<int>(std::min<int64_t>(ThreadCount(threads), count));
  std::atomic<int64_t> next{0}, done{0};
  std::mutex mutex;
  std::condition_variable finished;
  int64_t failed_index = -1;
  std::exception_ptr failure;
  int running = threads;
  auto worker = [&] {
    for (int64_t i; (i = next.fetch_add(1)) < count;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (failed_index < 0 || i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
      }
      done.fetch_add(1);
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (--running == 0) finished.notify_all();
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      finished.wait_for(lock, std::chrono::milliseconds(100));
      if (progress && running > 0) {
        lock.unlock();
        progress(done.load());
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();
  if (progress) progress(count);
  if (failure) std::rethrow_exception(failure);
}

std::vector<SimulationResult> SimulateEnsemble(const std::vector<SimulationProblem>& problems,
                                               const SimulationOptions& options, int threads,
                                               const std::function<void(int64_t)>& progress) {
  std::vector<SimulationResult> results(problems.size());
  const int64_t count = static_cast<int64_t>(problems.size());
  // The runs at the same time share the memory budget.
  SimulationOptions run_options = options;
  run_options.max_memory =
      options.max_memory.Share(1.0 / static_cast<double>(std::max<int64_t>(
                                         1, std::min<int64_t>(ThreadCount(threads), count))));
  ParallelFor(
      count, threads, [&](int64_t i) { results[i] = Simulate(problems[i], run_options); },
      progress);
  return results;
}

}  // namespace bifctl
