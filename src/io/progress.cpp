#include "bifctl/io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <ostream>

namespace bifctl {

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::ostream& out, std::string label, int64_t total, bool enabled)
    : out_(out),
      label_(std::move(label)),
      total_(std::max<int64_t>(total, 1)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (enabled_ && !finished_ && last_done_ >= 0) out_ << "\n" << std::flush;
}

std::string ProgressBar::Format(const std::string& label, int64_t done, int64_t total,
                                double elapsed, int width) {
  total = std::max<int64_t>(total, 1);
  done = std::clamp<int64_t>(done, 0, total);
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * width);
  std::string bar = std::string(filled, '#') + std::string(width - filled, ' ');
  std::string eta;
  if (done > 0 && done < total)
    eta = fmt::format(", {:.1f} s left", elapsed * (1 - fraction) / fraction);
  return fmt::format("{} [{}] {:3d}% {}/{}  {:.1f} s{}", label, bar,
                     static_cast<int>(100 * fraction), done, total, elapsed, eta);
}

void ProgressBar::Update(int64_t done) {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done == last_done_) return;
  if (done < total_ && last_done_ >= 0 && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_done_ = done;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  out_ << "\r" << Format(label_, done, total_, elapsed) << "\033[K" << std::flush;
}

void ProgressBar::Finish() {
  if (!enabled_ || finished_) return;
  last_draw_ = {};
  Update(total_);
  finished_ = true;
  out_ << "\n" << std::flush;
}

}  // namespace bifctl
