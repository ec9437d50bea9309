// One-parameter continuation of equilibria: pseudo-arclength with a tangent
// predictor, Newton corrector, adaptive step, and bifurcation detection as
// events (a test function changes sign over a step, then the zero is located
// on the branch). The continuation is an iterator over its state; Continue()
// is the batch loop.
//
// Test functions: folds (LP) the parameter component of the tangent; branch
// points (BP) the determinant of the bordered Jacobian [f_x f_p; t^T]; Hopf
// points (HB) the real part of each complex eigenvalue, tracked from step to
// step, with a cubic Hermite check on its exact arclength derivative so that
// two crossings within one step are not missed. Real eigenvalue pairs
// summing to zero (neutral saddles) are never reported as Hopf points.
#pragma once

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

enum class PointType { kRegular, kStart, kEnd, kFold, kHopf, kBranchPoint };
// "", "start", "end", "LP", "HB", "BP"
std::string ToString(PointType t);
std::optional<PointType> PointTypeFromString(const std::string& s);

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
  // The full operating point of points[index].
  OperatingPoint At(int index) const;
  int CountOf(PointType type) const;
};

class Continuation {
 public:
  // Solves for the equilibrium at `start` (x is the guess) and starts the
  // branch there. Throws InputError for invalid options, NumericalError when
  // the first equilibrium cannot be found. An initial tangent (n + 1
  // components) starts along a given direction, e.g. at a branch point.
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
