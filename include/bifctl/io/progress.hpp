// A progress bar for long computations, drawn on a terminal only: it stays
// silent when disabled (--quiet) or when the stream is not a terminal, so
// logs and pipes get no control characters. Thread-compatible: call Update
// from one thread (the ensemble runner's waiting thread does).
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace bifctl {

// Whether standard error is a terminal (isatty).
bool StderrIsTerminal();

class ProgressBar {
 public:
  // Draws on `out` only when `enabled`; `total` units of work.
  ProgressBar(std::ostream& out, std::string label, int64_t total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Redraws when at least 0.1 s has passed or the work is done.
  void Update(int64_t done);
  // Draws the final state and ends the line (once).
  void Finish();
  bool enabled() const { return enabled_; }
  // The bar line for `done` of `total` after `elapsed` seconds, e.g.
  // "basin [##########          ]  50% 5000/10000  2.1 s, 2.1 s left".
  static std::string Format(const std::string& label, int64_t done, int64_t total,
                            double elapsed_seconds, int width = 30);

 private:
  std::ostream& out_;
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  int64_t last_done_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace bifctl
