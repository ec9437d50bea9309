// Steady-state recognition: where a run ends up, decided from the last part
// of the trajectory (the window). The window is kept as the integrator's
// accepted steps (time, state, rate), between which the trajectory is the
// cubic Hermite interpolant, so crossings and extrema are located between
// steps rather than read off samples.
//
//   equilibrium  every state's peak-to-peak range over the window is within
//                equilibrium_tolerance * max(1, |x_i|), and Newton from the
//                last state finds the equilibrium within that distance
//                (its eigenvalues are reported);
//   periodic     the state with the largest range crosses the middle of its
//                range upwards at least min_cycles + 1 times, the crossing
//                points repeat and so do the periods (spread within
//                orbit_tolerance * period), with m = 1, 2 or 3 crossings per
//                period. "Repeat": the distance still to go to the orbit,
//                estimated from the change d of the crossing point per cycle
//                (relative to the largest range) and its rate of decrease rho
//                over the last cycles as d rho / (1 - rho), is within
//                orbit_tolerance; so a weakly attracting orbit, which
//                changes little per cycle but is still far, is not yet
//                called periodic. The period is the mean over all
//                cycles in the window; minimum, maximum and amplitude
//                ((max - min) / 2) per state are over the last cycle;
//   diverged     some |x_i| exceeded divergence_bound (decided while
//                integrating);
//   undecided    none of these yet (a longer run or a longer window helps).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/simulate/driven_model.hpp"

namespace bifctl {

struct SteadyStateOptions {
  // Length of the analysed tail; 0: a quarter of the run.
  double window = 0.0;
  double equilibrium_tolerance = 1e-6;
  double orbit_tolerance = 1e-4;
  int min_cycles = 3;
  double divergence_bound = 1e6;
  bool IsValid(std::string* why) const;
};

enum class SteadyStateKind {
  kEquilibrium,
  kPeriodic,
  kDiverged,
  kUndecided,
  kStopped,    // an event ended the run
  kNonFinite,  // the run produced NaN or Inf
};
// "equilibrium", "periodic", "diverged", "undecided", "stopped", "non-finite"
std::string ToString(SteadyStateKind kind);

struct SteadyState {
  SteadyStateKind kind = SteadyStateKind::kUndecided;
  std::string message;  // the verdict in words
  double window_begin = 0.0, window_end = 0.0;
  // kEquilibrium
  Eigen::VectorXd equilibrium;
  bool newton_converged = false;
  Eigen::VectorXcd eigenvalues;
  Stability stability = Stability::kNeutral;
  // kPeriodic
  double period = 0.0;
  double period_spread = 0.0;   // max |T_j - period| / period
  double orbit_mismatch = 0.0;  // estimated distance to the orbit / largest range
  int cycles = 0;               // cycles in the window
  int section_state = -1;       // the state whose crossings define a cycle
  double section_level = 0.0;
  double section_time = 0.0;      // the last crossing
  Eigen::VectorXd section_point;  // the state there: a point on the orbit
  Eigen::VectorXd minimum, maximum, amplitude;
  // kDiverged, kStopped, kNonFinite
  double time = 0.0;
};

// The tail of a trajectory: accepted steps (t, x, x'), oldest first.
class TrajectoryWindow {
 public:
  explicit TrajectoryWindow(int state_count = 0) : n_(state_count) {}
  int state_count() const { return n_; }
  int size() const { return static_cast<int>(t_.size() - first_); }
  void Clear();
  void Append(double t, const double* x, const double* rate);
  // Forgets knots before t, keeping the last one at or before t.
  void DropBefore(double t);
  double time(int k) const { return t_[first_ + k]; }
  const double* state(int k) const { return &x_[(first_ + k) * n_]; }
  const double* rate(int k) const { return &f_[(first_ + k) * n_]; }
  // Hermite interpolant on segment k (time(k) <= t <= time(k + 1)).
  double Interpolate(int k, int i, double t) const;
  // The memory the knots take, with room for the buffers to double as they
  // grow (what they can come to before the next knot), in bytes.
  double StoredBytes() const {
    return 16.0 * static_cast<double>(t_.size() + x_.size() + f_.size());
  }

 private:
  int n_;
  size_t first_ = 0;
  std::vector<double> t_, x_, f_;
};

// Decides the steady state from `window`. `model` and `at` (parameters with
// the time set to the end of the window, and constant inputs) are used to
// refine an equilibrium by Newton.
SteadyState ClassifySteadyState(const DrivenModel& model, const OperatingPoint& at,
                                const TrajectoryWindow& window, const SteadyStateOptions& options);

}  // namespace bifctl
