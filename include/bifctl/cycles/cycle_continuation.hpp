// One-parameter continuation of periodic orbits by orthogonal collocation
// (collocation_system.hpp) and pseudo-arclength, in the style of the
// equilibrium continuation: an iterator over its state with a thin batch
// loop, events located on the branch, and an explicit termination.
//
// Each step: tangent predictor with a curvature term (from the last two
// tangents); Newton-chord corrector on the collocation
// equations, periodicity, the integral phase condition
// int_0^1 u(s).u_k'(s) ds = 0 (u_k the previous orbit) and the
// pseudo-arclength condition
// <t_u, u - u_k> + theta t_T (T - T_k) + t_mu (mu - mu_k) = ds
// (theta = CycleOptions::period_weight; the chord matrix is the one already
// factored at u_k for its tangent, refactored when convergence slows). At
// the new point the Jacobian is factored once more: it gives the tangent
// and the Floquet multipliers (floquet.hpp). The mesh is re-equidistributed
// every `adapt_every` steps (mesh_adaptation.hpp).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/cycles/collocation_system.hpp"
#include "bifctl/cycles/cycle_events.hpp"
#include "bifctl/cycles/cycle_normal_forms.hpp"
#include "bifctl/cycles/floquet.hpp"
#include "bifctl/cycles/periodic_orbit.hpp"
#include "bifctl/limits/memory.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct CycleOptions {
  int ntst = 50;               // mesh intervals
  int ncol = 4;                // Gauss points per interval, 2..7
  int adapt_every = 3;         // re-equidistribute the mesh every so many steps; 0: fixed
  double initial_step = 0.01;  // ds in the arclength of (u, theta T, mu)
  double min_step = 1e-6;
  double max_step = 0.1;
  int max_steps = 500;
  double parameter_min = -std::numeric_limits<double>::infinity();
  double parameter_max = std::numeric_limits<double>::infinity();
  // Initial direction of the parameter for a start from a given orbit.
  int direction = +1;
  // Weight of the period in the arclength; 0 as AUTO-07p does for periodic
  // orbits (THL(11) = 0), so that steps are not limited near orbits of very
  // long period.
  double period_weight = 0.0;
  // Stop when the period exceeds this, or this many times the first one.
  double max_period = std::numeric_limits<double>::infinity();
  double max_period_ratio = 100.0;
  // Newton: max |change| / (1 + max |value|) for the nodes, period and
  // parameter (AUTO-07p's EPSU and EPSL).
  double newton_tolerance = 1e-9;
  int newton_max_iterations = 10;
  bool detect_bifurcations = true;
  // Special points are located to this fraction of the step in arclength
  // (AUTO-07p's EPSS).
  double locate_tolerance = 1e-7;
  // |mu| within this of 1 counts as neutral.
  double multiplier_tolerance = 1e-6;
  // Points located at these parameter values (type UZ).
  std::vector<double> user_values;
  // false: only special points and the newest point keep their orbit (the
  // others their period and measures), for runs whose output has no orbits.
  bool keep_orbits = true;
  // The most memory the branch may take, in bytes: the working storage
  // (EstimateCycleMemory, checked before anything is allocated: an
  // InputError when it does not fit) and the points kept (CyclePointBytes
  // each, counted as they come: the branch stops there, kMemoryLimit, with
  // the points it has).
  MemoryBudget max_memory;
  bool IsValid(std::string* why) const;
};

// The largest NTST accepted (NTST NCOL + 1 nodes are counted in an int),
// and the largest number of values of one orbit (NTST NCOL n), beyond which
// products of indices of 32 bits could overflow.
inline constexpr int kMaxCycleIntervals = 1 << 28;
inline constexpr double kMaxOrbitValues = 1 << 28;

// The memory a branch of orbits of a model with `state_count` states needs
// before it grows: two condensed solvers (CondensedSolver::StorageBytes)
// and the orbit-sized arrays a step works on, in bytes.
double EstimateCycleMemory(int state_count, const CycleOptions& options);

// InputError unless `options` are valid for a model with `state_count`
// states and EstimateCycleMemory fits into options.max_memory. Starts and
// the continuation call it before they allocate.
void CheckCycleOptions(int state_count, const CycleOptions& options);

enum class CycleTermination {
  kRunning,
  kParameterBound,
  kMaxSteps,
  kStepTooSmall,  // the corrector failed with the minimum step
  kPeriodBound,   // the period grew beyond the bound (homoclinic orbit?)
  kEquilibrium,   // the orbit shrank to a point (a Hopf point)
  kMemoryLimit,   // the branch reached CycleOptions::max_memory
  kClosed,        // the branch came back to its first orbit (a closed loop)
};
// "running", "parameter_bound", "max_steps", "step_too_small",
// "period_bound", "reached_equilibrium", "memory_limit", "closed"
std::string ToString(CycleTermination t);

struct CyclePoint {
  PeriodicOrbit orbit;  // with its period
  double parameter = 0.0;
  OrbitMeasures measures;
  FloquetMultipliers multipliers;
  double parameter_rate = 0.0;  // d mu / ds: the parameter part of the tangent
  double arclength = 0.0;
  int step = 0;
  CyclePointType type = CyclePointType::kRegular;
  // At a located fold of cycles: its normal form (cycle_normal_forms.hpp).
  std::optional<FoldOfCyclesNormalForm> fold_of_cycles;
  // At a located period doubling: its normal form (cycle_normal_forms.hpp),
  // whose sign says whether the period-doubled orbit is stable.
  std::optional<PeriodDoublingNormalForm> period_doubling;
  // At a located Neimark-Sacker point: its normal form (the torus' stability).
  std::optional<NeimarkSackerNormalForm> neimark_sacker;
  double period() const { return orbit.period; }
  double Amplitude(int state) const { return measures.Amplitude(state); }
};

// What identifies an orbit whatever its phase: the parameter, the period
// and the range (minimum, maximum) of every state; a mirror image has other
// ranges. Branches compare their points by it (closed loops, branches that
// pass through a point).
Eigen::VectorXd OrbitSignature(const CyclePoint& point);

// The memory one point of a branch takes: the point, its share of the
// vector's spare capacity, its measures and multipliers, and with
// `with_orbit` its orbit (NTST intervals of NCOL nodes of `state_count`
// states).
double CyclePointBytes(int state_count, int ntst, int ncol, bool with_orbit);

struct CycleBranch {
  int parameter = -1;
  std::string parameter_name;
  OperatingPoint base;  // the other parameters and the inputs
  std::string origin;   // how the branch started, in words
  std::vector<CyclePoint> points;
  std::vector<int> special;  // indices of LPC, PD, NS, BP and UZ points
  CycleTermination termination = CycleTermination::kRunning;
  std::string message;
  // What detection could not settle, each said once (e.g. a fold of cycles
  // shallower than the corrector's accuracy in the parameter).
  std::vector<std::string> warnings;
  int CountOf(CyclePointType type) const;
  // CyclePointBytes of every point, each with or without its orbit as it is.
  double StoredBytes() const;
};

// How a branch begins (cycle_start.hpp makes these).
struct CycleStart {
  enum class Correction {
    kHyperplane,      // Newton on the hyperplane through `guess` orthogonal to `direction`
    kFixedParameter,  // Newton at the guess's parameter value
    kNone,            // `guess` is a solution; `direction` is the tangent
  };
  CycleState guess;
  CycleState direction;  // orients the first tangent
  Correction correction = Correction::kHyperplane;
  std::string origin;
};

class CycleContinuation {
 public:
  // Corrects the first orbit and starts the branch there. Throws InputError
  // for invalid options and NumericalError when the first orbit does not
  // converge.
  CycleContinuation(ModelPtr model, const OperatingPoint& base, int parameter,
                    const CycleStart& start, const CycleOptions& options);
  ~CycleContinuation();
  CycleContinuation(CycleContinuation&&) noexcept;

  bool done() const;
  // One step, with event location. No-op once done.
  void Step();
  const CycleBranch& branch() const;
  CycleBranch TakeBranch();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The batch call: iterate until done.
CycleBranch ContinueCycles(ModelPtr model, const OperatingPoint& base, int parameter,
                           const CycleStart& start, const CycleOptions& options);

}  // namespace bifctl
