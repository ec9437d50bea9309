#include "bifctl/simulate/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/continuation/equilibrium.hpp"

namespace bifctl {

namespace {

// Hermite cubic on one segment in s in [0, 1]: value and the coefficients
// of its derivative d/ds = a s^2 + b s + c.
struct HermiteSegment {
  double x0, x1, d0, d1;  // d = h * rate
  double Value(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * x1 +
           (s3 - s2) * d1;
  }
  // Interior stationary points in (lo, hi).
  int Stationary(double lo, double hi, double out[2]) const {
    const double a = 6 * x0 + 3 * d0 - 6 * x1 + 3 * d1;
    const double b = -6 * x0 - 4 * d0 + 6 * x1 - 2 * d1;
    const double c = d0;
    int count = 0;
    auto keep = [&](double s) {
      if (s > lo && s < hi) out[count++] = s;
    };
    if (std::abs(a) < 1e-300) {
      if (std::abs(b) > 1e-300) keep(-c / b);
      return count;
    }
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return 0;
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    keep(q / a);
    if (q != 0) keep(c / q);
    return count;
  }
};

HermiteSegment Segment(const TrajectoryWindow& w, int k, int i) {
  const double h = w.time(k + 1) - w.time(k);
  return {w.state(k)[i], w.state(k + 1)[i], h * w.rate(k)[i], h * w.rate(k + 1)[i]};
}

// Segment index containing t (clamped to the window).
int SegmentAt(const TrajectoryWindow& w, double t) {
  int lo = 0, hi = w.size() - 2;
  if (hi < 0) return 0;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (w.time(mid) <= t) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

// Upward crossings of x_i = level, located on the interpolant.
std::vector<double> UpCrossings(const TrajectoryWindow& w, int i, double level) {
  std::vector<double> times;
  for (int k = 0; k + 1 < w.size(); ++k) {
    const double a = w.state(k)[i] - level, b = w.state(k + 1)[i] - level;
    if (!(a < 0 && b >= 0)) continue;
    const HermiteSegment seg = Segment(w, k, i);
    // Illinois (modified regula falsi) on s in [0, 1].
    double s0 = 0, s1 = 1, g0 = a, g1 = b;
    int side = 0;
    for (int it = 0; it < 100 && s1 - s0 > 1e-15; ++it) {
      const double s = (s0 * g1 - s1 * g0) / (g1 - g0);
      const double g = seg.Value(s) - level;
      if (g < 0) {
        s0 = s, g0 = g;
        if (side == -1) g1 *= 0.5;
        side = -1;
      } else {
        s1 = s, g1 = g;
        if (side == +1) g0 *= 0.5;
        side = +1;
      }
      if (g == 0) break;
    }
    times.push_back(w.time(k) + s1 * (w.time(k + 1) - w.time(k)));
  }
  return times;
}

Eigen::VectorXd StateAt(const TrajectoryWindow& w, double t) {
  const int k = SegmentAt(w, t);
  Eigen::VectorXd x(w.state_count());
  for (int i = 0; i < x.size(); ++i) x[i] = w.Interpolate(k, i, t);
  return x;
}

// Minimum and maximum of every state on [t0, t1].
void Extremes(const TrajectoryWindow& w, double t0, double t1, Eigen::VectorXd* lo,
              Eigen::VectorXd* hi) {
  const int n = w.state_count();
  *lo = Eigen::VectorXd::Constant(n, INFINITY);
  *hi = Eigen::VectorXd::Constant(n, -INFINITY);
  const int first = SegmentAt(w, t0), last = SegmentAt(w, t1);
  for (int k = first; k <= last && k + 1 < w.size(); ++k) {
    const double h = w.time(k + 1) - w.time(k);
    const double s_lo = std::clamp((t0 - w.time(k)) / h, 0.0, 1.0);
    const double s_hi = std::clamp((t1 - w.time(k)) / h, 0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      const HermiteSegment seg = Segment(w, k, i);
      double s[4] = {s_lo, s_hi};
      const int count = 2 + seg.Stationary(s_lo, s_hi, s + 2);
      for (int j = 0; j < count; ++j) {
        const double v = seg.Value(s[j]);
        (*lo)[i] = std::min((*lo)[i], v);
        (*hi)[i] = std::max((*hi)[i], v);
      }
    }
  }
}

}  // namespace

bool SteadyStateOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(window >= 0) || !std::isfinite(window))
    return fail("the steady-state window must be positive (or 0 for a quarter of the run)");
  if (!(equilibrium_tolerance > 0) || !std::isfinite(equilibrium_tolerance))
    return fail("the equilibrium tolerance must be positive");
  if (!(orbit_tolerance > 0) || !(orbit_tolerance < 1))
    return fail("the orbit tolerance must be in (0, 1)");
  if (min_cycles < 1) return fail("at least one cycle is needed to call a run periodic");
  if (!(divergence_bound > 0)) return fail("the divergence bound must be positive");
  return true;
}

std::string ToString(SteadyStateKind kind) {
  switch (kind) {
    case SteadyStateKind::kEquilibrium:
      return "equilibrium";
    case SteadyStateKind::kPeriodic:
      return "periodic";
    case SteadyStateKind::kDiverged:
      return "diverged";
    case SteadyStateKind::kUndecided:
      return "undecided";
    case SteadyStateKind::kStopped:
      return "stopped";
    case SteadyStateKind::kNonFinite:
      return "non-finite";
  }
  return "";
}

void TrajectoryWindow::Clear() {
  first_ = 0;
  t_.clear();
  x_.clear();
  f_.clear();
}

void TrajectoryWindow::Append(double t, const double* x, const double* rate) {
  if (!t_.empty() && t <= t_.back()) return;  // restarts repeat a knot
  t_.push_back(t);
  x_.insert(x_.end(), x, x + n_);
  f_.insert(f_.end(), rate, rate + n_);
}

void TrajectoryWindow::DropBefore(double t) {
  while (first_ + 1 < t_.size() && t_[first_ + 1] <= t) ++first_;
  // Compact once the dropped part dominates, so memory stays bounded.
  if (first_ > 1024 && first_ * 2 > t_.size()) {
    t_.erase(t_.begin(), t_.begin() + first_);
    x_.erase(x_.begin(), x_.begin() + first_ * n_);
    f_.erase(f_.begin(), f_.begin() + first_ * n_);
    first_ = 0;
  }
}

double TrajectoryWindow::Interpolate(int k, int i, double t) const {
  if (k + 1 >= size()) return state(k)[i];
  const double h = time(k + 1) - time(k);
  return Segment(*this, k, i).Value((t - time(k)) / h);
}

SteadyState ClassifySteadyState(const DrivenModel& model, const OperatingPoint& at,
                                const TrajectoryWindow& w, const SteadyStateOptions& options) {
  SteadyState s;
  s.kind = SteadyStateKind::kUndecided;
  const int n = w.state_count();
  if (w.size() < 2) {
    s.message = "too few steps in the window to decide";
    return s;
  }
  s.window_begin = w.time(0);
  s.window_end = w.time(w.size() - 1);
  s.time = s.window_end;
  Eigen::VectorXd lo, hi;
  Extremes(w, s.window_begin, s.window_end, &lo, &hi);
  const Eigen::VectorXd range = hi - lo;
  const Eigen::Map<const Eigen::VectorXd> last(w.state(w.size() - 1), n);

  // Equilibrium: nothing moves, and Newton agrees.
  bool still = true;
  for (int i = 0; i < n; ++i)
    still = still && range[i] <= options.equilibrium_tolerance * std::max(1.0, std::abs(last[i]));
  if (still) {
    OperatingPoint guess = at;
    guess.x = last;
    const EquilibriumResult e = SolveEquilibrium(model, guess);
    bool near = e.converged();
    if (near) {
      for (int i = 0; i < n; ++i)
        near = near && std::abs(e.point.x[i] - last[i]) <=
                           options.equilibrium_tolerance * std::max(1.0, std::abs(last[i]));
    }
    if (near || !e.converged()) {
      s.kind = SteadyStateKind::kEquilibrium;
      s.newton_converged = e.converged();
      s.equilibrium = e.converged() ? e.point.x : Eigen::VectorXd(last);
      if (e.converged()) {
        s.eigenvalues = e.spectrum.eigenvalues;
        s.stability = e.spectrum.stability;
      }
      s.message = fmt::format(
          "converges to an equilibrium ({}{})",
          e.converged() ? ToString(s.stability) : "not refined: ", e.converged() ? "" : e.message);
      return s;
    }
    s.message = "nearly still, but not at an equilibrium yet (slow drift)";
    return s;
  }

  // Periodic orbit: repeated crossings of a section.
  int k = 0;
  range.maxCoeff(&k);
  const double scale = range[k];
  const double level = 0.5 * (lo[k] + hi[k]);
  const std::vector<double> c = UpCrossings(w, k, level);
  const int count = static_cast<int>(c.size());
  std::vector<Eigen::VectorXd> points;
  for (double t : c) points.push_back(StateAt(w, t));
  double single_change = 0.0;  // change between successive crossings (m = 1)
  for (int m = 1; m <= 3; ++m) {
    if (count < m * options.min_cycles + 1) break;
    // Several crossings per period only when successive crossings are
    // clearly different points, not a period-1 orbit still converging.
    if (m > 1 && single_change < 0.1) break;
    // Change of the crossing point from cycle to cycle; when it shrinks by a
    // factor rho per cycle, the run is still d rho / (1 - rho) away from the
    // orbit, which can be far more than the last change when rho is near 1
    // (a weakly attracting orbit). rho is the slowest contraction over the
    // last four cycles, so fast-decaying parts of the transient do not make
    // the approach look faster than it is; and the change over the whole
    // window must be within the tolerance too.
    std::vector<double> change;
    for (int j = 0; j + m < count; ++j)
      change.push_back((points[j + m] - points[j]).cwiseAbs().maxCoeff() / scale);
    const int changes = static_cast<int>(change.size());
    const double last_change = change.back();
    if (m == 1) single_change = last_change;
    const int window_cycles = (count - 1) / m;
    double mismatch = std::max(
        last_change,
        (points[count - 1] - points[count - 1 - window_cycles * m]).cwiseAbs().maxCoeff() / scale);
    if (last_change > 0.01 * options.orbit_tolerance) {
      double rho = changes > m ? 0.0 : 1.0;
      for (int j = std::max(m, changes - 4 * m); j < changes; ++j)
        rho = std::max(rho, change[j - m] > 0 ? change[j] / change[j - m] : 1.0);
      mismatch = std::max(mismatch, rho < 0.999 ? last_change * std::max(1.0, rho / (1 - rho))
                                                : 1000 * last_change);
    }
    const int cycles = (count - 1) / m;
    const double period = (c[count - 1] - c[count - 1 - cycles * m]) / cycles;
    double spread = 0.0;
    for (int j = 0; j + m < count; ++j)
      spread = std::max(spread, std::abs(c[j + m] - c[j] - period) / period);
    if (mismatch > options.orbit_tolerance || spread > options.orbit_tolerance) continue;
    s.kind = SteadyStateKind::kPeriodic;
    s.period = period;
    s.period_spread = spread;
    s.orbit_mismatch = mismatch;
    s.cycles = cycles;
    s.section_state = k;
    s.section_level = level;
    s.section_time = c[count - 1];
    s.section_point = points[count - 1];
    Extremes(w, c[count - 1 - m], c[count - 1], &s.minimum, &s.maximum);
    s.amplitude = 0.5 * (s.maximum - s.minimum);
    s.message =
        fmt::format("settles on a periodic orbit, period {:.10g} (over {} cycles)", period, cycles);
    return s;
  }
  if (count >= 3) {
    // Compare the range of the section state over the first and last cycle.
    Eigen::VectorXd first_lo, first_hi, last_lo, last_hi;
    Extremes(w, c[0], c[1], &first_lo, &first_hi);
    Extremes(w, c[count - 2], c[count - 1], &last_lo, &last_hi);
    const double first = first_hi[k] - first_lo[k], last_range = last_hi[k] - last_lo[k];
    const char* trend = last_range < first * (1 - options.orbit_tolerance)   ? "decaying"
                        : last_range > first * (1 + options.orbit_tolerance) ? "growing"
                                                                             : "steady";
    s.message = fmt::format(
        "oscillating ({} amplitude over the last {} cycles) but not yet "
        "periodic or at rest: a longer run or window may settle it",
        trend, count - 1);
  } else {
    s.message = "still moving, neither at rest nor periodic";
  }
  return s;
}

}  // namespace bifctl
