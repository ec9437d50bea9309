// One-parameter continuation of equilibria: pseudo-arclength with a tangent
// predictor, Newton corrector, adaptive step, and bifurcation detection as
// events (a test function changes sign over a step, then the zero is located
// on the branch; branch_events.hpp says what is guaranteed). The
// continuation is an iterator over its state; Continue() is the batch loop.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/continuation/point_type.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct ContinuationOptions {
  double initial_step = 0.01;  // ds, in arclength of (x, parameter)
  double min_step = 1e-8;
  double max_step = 0.05;
  int max_steps = 2000;
  double parameter_min = -std::numeric_limits<double>::infinity();
  double parameter_max = std::numeric_limits<double>::infinity();
  double max_state_norm = 1e6;
  // Initial direction of the parameter: +1 increasing, -1 decreasing.
  int direction = +1;
  double newton_tolerance = 1e-10;
  int newton_max_iterations = 8;
  bool detect_bifurcations = true;
  // Bifurcation points are located to this accuracy in the parameter.
  double locate_tolerance = 1e-10;
  // The most memory the branch's points may take (BranchPointBytes each):
  // the branch stops there (kMemoryLimit) and keeps the points it has.
  MemoryBudget max_memory;
  bool IsValid(std::string* why) const;
};

enum class ContinuationTermination {
  kRunning,
  kParameterBound,
  kMaxSteps,
  kStateNormBound,
  kStepTooSmall,
  kSingular,
  kMemoryLimit,  // the points reached ContinuationOptions::max_memory
};
// "running", "parameter_bound", "max_steps", "state_norm_bound",
// "step_too_small", "singular", "memory_limit"
std::string ToString(ContinuationTermination t);

struct BranchPoint {
  Eigen::VectorXd x;
  double parameter = 0.0;
  Eigen::VectorXd tangent;  // unit, (t_x, t_parameter)
  double arclength = 0.0;
  int step = 0;
  Eigen::VectorXcd eigenvalues;  // sorted by decreasing real part
  int unstable_count = 0;
  Stability stability = Stability::kStable;
  PointType type = PointType::kRegular;
  // Special points: `located` when the test function's zero was found to the
  // location tolerance. Otherwise the event was detected (its test function
  // changes sign over [bracket_low, bracket_high] in the parameter, from
  // psi_low to psi_high) but the corrector failed inside the bracket; the
  // point is then the nearer end and `note` says why.
  bool located = true;
  double bracket_low = 0.0, bracket_high = 0.0;
  double psi_low = 0.0, psi_high = 0.0;
  // Hopf points: the number of pairs on the imaginary axis at +-i omega
  // (2 or more: a repeated eigenvalue, non-generic, e.g. by symmetry).
  int multiplicity = 1;
  // Hopf points: the real part touches zero without a sign change that
  // rounding can resolve (two crossings within rounding, or none).
  bool tangency = false;
  std::string note;
};

// The memory one point of a branch of a model with `state_count` states
// takes: the point, its share of the vector's spare capacity (the vector
// doubles, so up to as much again), and its three vectors on the heap.
double BranchPointBytes(int state_count);

struct Branch {
  int parameter = -1;
  std::string parameter_name;
  OperatingPoint base;  // parameters and inputs held fixed (except parameter)
  std::vector<BranchPoint> points;
  std::vector<int> special;  // indices of LP, HB, BP points in `points`
  ContinuationTermination termination = ContinuationTermination::kRunning;
  std::string message;
  // What detection could not settle (e.g. eigenvalues it could not follow
  // unambiguously), each said once.
  std::vector<std::string> warnings;
  // The full operating point of points[index].
  OperatingPoint At(int index) const;
  int CountOf(PointType type) const;
};

class Continuation {
 public:
  // Solves for the equilibrium at `start` (x is the guess) and starts the
  // branch there. Throws InputError for invalid options, NumericalError when
  // the first equilibrium cannot be found. An initial tangent (n + 1
  // components) starts along a given direction, e.g. next to a branch point:
  // the start is then corrected in the hyperplane through `start` normal to
  // the tangent (not at fixed parameter, which at a pitchfork would fall
  // back onto the branch point).
  Continuation(ModelPtr model, const OperatingPoint& start, int parameter,
               const ContinuationOptions& options,
               std::optional<Eigen::VectorXd> initial_tangent = std::nullopt);
  ~Continuation();
  Continuation(Continuation&&) noexcept;

  bool done() const;
  // One predictor-corrector step, with event location. No-op once done.
  void Step();
  const Branch& branch() const;
  Branch TakeBranch();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The batch call: iterate until done.
Branch Continue(ModelPtr model, const OperatingPoint& start, int parameter,
                const ContinuationOptions& options,
                std::optional<Eigen::VectorXd> initial_tangent = std::nullopt);

// Tangent of the other branch through a branch point (n + 1 components,
// oriented towards increasing parameter), from the algebraic branching
// equation on the two-dimensional null space of [f_x f_p].
Eigen::VectorXd BranchSwitchTangent(const Model& model, const Branch& branch, int point_index);

}  // namespace bifctl
