#include "bifctl/cycles/cycle_continuation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/cycle_normal_forms.hpp"
#include "bifctl/cycles/mesh_adaptation.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(CycleTermination t) {
  switch (t) {
    case CycleTermination::kRunning:
      return "running";
    case CycleTermination::kParameterBound:
      return "parameter_bound";
    case CycleTermination::kMaxSteps:
      return "max_steps";
    case CycleTermination::kStepTooSmall:
      return "step_too_small";
    case CycleTermination::kPeriodBound:
      return "period_bound";
    case CycleTermination::kEquilibrium:
      return "reached_equilibrium";
    case CycleTermination::kMemoryLimit:
      return "memory_limit";
    case CycleTermination::kClosed:
      return "closed";
  }
  return "";
}

namespace {

// True when the newest point of `branch` has come back to its first orbit:
// the first point is nearer than the last step covered, the branch heads
// the way it first went, and it has gone some way round.
bool ClosesOnItself(const CycleBranch& branch) {
  const auto& points = branch.points;
  if (points.size() < 8) return false;
  const Eigen::VectorXd first = OrbitSignature(points[0]), second = OrbitSignature(points[1]);
  const Eigen::VectorXd last = OrbitSignature(points.back());
  const Eigen::VectorXd before = OrbitSignature(points[points.size() - 2]);
  const double step = (last - before).norm();
  if ((last - first).norm() > step || (last - before).dot(second - first) <= 0) return false;
  double farthest = 0.0;
  for (const CyclePoint& p : points)
    farthest = std::max(farthest, (OrbitSignature(p) - first).norm());
  return farthest > 4.0 * step;
}

// A branch that passes through a symmetry-breaking pitchfork of cycles
// from one of its asymmetric halves onto the mirror image turns there in
// the parameter, and a multiplier touches 1: the turn looks like a fold of
// cycles (LPC) but is none. At a fold a multiplier crosses 1 and the
// orbits on the two sides differ in stability; here both sides are mirror
// images with the same multipliers. So a turn whose two sides have the
// same number of unstable multipliers is the branch point: labelled BP
// (or dropped beside a BP located there already), with a warning.
void RelabelTurnsAtBranchPoints(CycleBranch* branch) {
  auto& points = branch->points;
  auto is_special = [&](int k) {
    const CyclePointType t = points[k].type;
    return t != CyclePointType::kRegular && t != CyclePointType::kStart &&
           t != CyclePointType::kEnd;
  };
  // The nearest non-special point at least two points away on one side.
  auto neighbour = [&](int from, int direction) {
    for (int k = from + 2 * direction; k >= 0 && k < static_cast<int>(points.size());
         k += direction)
      if (!is_special(k)) return k;
    return -1;
  };
  std::vector<int> kept;
  for (int index : branch->special) {
    CyclePoint& p = points[index];
    if (p.type != CyclePointType::kFold) {
      kept.push_back(index);
      continue;
    }
    const int before = neighbour(index, -1), after = neighbour(index, +1);
    if (before < 0 || after < 0 ||
        points[before].multipliers.unstable_count != points[after].multipliers.unstable_count) {
      kept.push_back(index);
      continue;
    }
    bool beside_branch_point = false;
    for (int other : branch->special)
      if (points[other].type == CyclePointType::kBranchPoint && std::abs(other - index) <= 3 &&
          std::abs(points[other].parameter - p.parameter) <=
              1e-6 * std::max(1.0, std::abs(p.parameter)))
        beside_branch_point = true;
    branch->warnings.push_back(fmt::format(
        "the branch turns in {} at {:.10g} where a multiplier touches 1 and the orbits on both "
        "sides have the same stability: a branch point of cycles (the branch passes through a "
        "pitchfork onto its mirror image), not a fold of cycles",
        branch->parameter_name, p.parameter));
    if (beside_branch_point) {
      p.type = CyclePointType::kRegular;
    } else {
      p.type = CyclePointType::kBranchPoint;
      kept.push_back(index);
    }
  }
  branch->special = std::move(kept);
}

}  // namespace

bool CycleOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string text) {
    *why = std::move(text);
    return false;
  };
  if (ntst < 2) return fail(fmt::format("NTST = {}: at least 2 mesh intervals are needed", ntst));
  if (ntst > kMaxCycleIntervals)
    return fail(fmt::format("NTST = {}: at most {} mesh intervals", ntst, kMaxCycleIntervals));
  if (ncol < CollocationScheme::kMinColumns || ncol > CollocationScheme::kMaxColumns)
    return fail(
        fmt::format("NCOL = {}: the number of collocation points must lie between {} and {}", ncol,
                    CollocationScheme::kMinColumns, CollocationScheme::kMaxColumns));
  if (adapt_every < 0) return fail("the mesh adaptation interval must be >= 0");
  if (!(min_step > 0) || !std::isfinite(min_step))
    return fail("the minimum step must be a positive number");
  if (!(max_step >= min_step) || !std::isfinite(max_step))
    return fail("the maximum step must be a number at least the minimum step");
  if (!(initial_step >= min_step && initial_step <= max_step))
    return fail(
        fmt::format("the initial step {} must lie between the minimum {} and maximum {} steps",
                    initial_step, min_step, max_step));
  if (max_steps < 1) return fail("the maximum number of steps must be >= 1");
  if (!(parameter_min < parameter_max)) return fail("the parameter range is empty");
  if (direction != 1 && direction != -1) return fail("the direction must be +1 or -1");
  if (!(period_weight >= 0) || !std::isfinite(period_weight))
    return fail("the period weight must be a number >= 0");
  if (!(max_period > 0)) return fail("the period bound must be > 0");
  if (!(max_period_ratio > 1)) return fail("the period growth bound must be > 1");
  if (!(newton_tolerance > 0) || !(newton_tolerance < 1))
    return fail("the Newton tolerance must lie in (0, 1)");
  if (newton_max_iterations < 2) return fail("the Newton iteration limit must be >= 2");
  if (!(locate_tolerance > 0) || !(locate_tolerance < 1))
    return fail("the location tolerance must lie in (0, 1)");
  if (!(multiplier_tolerance > 0)) return fail("the multiplier tolerance must be positive");
  for (double v : user_values)
    if (!std::isfinite(v)) return fail("the user values (UZ) must be finite");
  if (!max_memory.IsValid()) return fail("the memory budget must be positive");
  return true;
}

namespace {
// Orbit-sized arrays (NTST NCOL + 1 nodes of n values, and a mesh) alive
// during a step: the current and next points' states, tangents, recorded
// orbits and rows, the previous tangent, the corrector's iterates and
// residuals, the location's best point, mesh adaptation's copies. HP115 at
// NTST 20000 and 40000 peaks at 16.1 KB per interval, the two solvers' 12.4
// KB and about 25 such arrays; 30 leave a margin (16.5 KB estimated).
constexpr double kWorkOrbits = 30;
}  // namespace

double EstimateCycleMemory(int state_count, const CycleOptions& options) {
  const double orbit = 8.0 * state_count * (static_cast<double>(options.ntst) * options.ncol + 1);
  return 2 * CondensedSolver::StorageBytes(state_count, options.ntst, options.ncol, 2) +
         kWorkOrbits * (orbit + 8.0 * (options.ntst + 1));
}

void CheckCycleOptions(int state_count, const CycleOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("cycle continuation options: " + why);
  const double needed = EstimateCycleMemory(state_count, options);
  if (!options.max_memory.Fits(needed))
    throw InputError(fmt::format(
        "the collocation system of NTST {} x NCOL {} x {} states needs about {}, more than "
        "the memory budget of {}: fewer mesh intervals (NTST) or collocation points (NCOL)",
        options.ntst, options.ncol, state_count, FormatBytes(needed),
        FormatBytes(options.max_memory.bytes())));
  const double values = static_cast<double>(options.ntst) * options.ncol * state_count;
  if (values > kMaxOrbitValues)
    throw InputError(fmt::format(
        "NTST {} x NCOL {} x {} states = {:.4g} values per orbit, more than the {:.4g} that "
        "can be indexed: fewer mesh intervals",
        options.ntst, options.ncol, state_count, values, kMaxOrbitValues));
}

Eigen::VectorXd OrbitSignature(const CyclePoint& p) {
  const int n = static_cast<int>(p.measures.minimum.size());
  Eigen::VectorXd v(2 + 2 * n);
  v << p.parameter, p.period(), p.measures.minimum, p.measures.maximum;
  return v;
}

double CyclePointBytes(int state_count, int ntst, int ncol, bool with_orbit) {
  const double n = state_count;
  double bytes = 2.0 * sizeof(CyclePoint) + 2 * HeapBlockBytes(8 * n) + HeapBlockBytes(16 * n);
  if (with_orbit)
    bytes += HeapBlockBytes(8 * n * (static_cast<double>(ntst) * ncol + 1)) +
             HeapBlockBytes(8.0 * (ntst + 1));
  return bytes;
}

double CycleBranch::StoredBytes() const {
  const int n = static_cast<int>(base.x.size());
  double bytes = 0.0;
  for (const CyclePoint& p : points)
    bytes += CyclePointBytes(n, p.orbit.ntst(), p.orbit.ncol, p.orbit.nodes.size() > 0);
  return bytes;
}

int CycleBranch::CountOf(CyclePointType type) const {
  int count = 0;
  for (int i : special) count += points[i].type == type;
  return count;
}

namespace {

// Multiplier-based test functions are trusted while the trivial multiplier
// is this accurate.
constexpr double kTrivialMultiplierTrust = 1e-5;

// What the continuation knows about a corrected point.
struct PointData {
  CycleState y;
  // The orbit as computed (y.orbit, or the same solution before it was put
  // on an adapted mesh).
  PeriodicOrbit recorded_orbit;
  // The phase row with reference y and the row <t, .> (empty when unknown);
  // the solver that analysed the point holds the phase row as border 0.
  Eigen::MatrixXd phase_row;
  Eigen::MatrixXd tangent_row;
  CycleState t;  // unit tangent in the weighted norm
  FloquetMultipliers multipliers;
  double psi_bp = 0.0, psi_pd = 0.0, psi_ns = 0.0;
  bool multipliers_trusted() const { return multipliers.trivial_error < kTrivialMultiplierTrust; }
};

// A linear functional of (nodes, period, parameter) and its target value.
struct LinearRow {
  Eigen::MatrixXd nodes;
  double period = 0.0;
  double parameter = 0.0;
  double target = 0.0;
  double Value(const CycleState& y) const {
    return Apply(nodes, y.orbit.nodes) + period * y.orbit.period + parameter * y.parameter;
  }
};

struct Event {
  CyclePointType type;
  double a, b;
  double psi_a, psi_b;
  double value = 0.0;  // the user value (UZ)
};

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

struct CycleContinuation::State {
  State(ModelPtr model, const OperatingPoint& base, int parameter, const CycleOptions& o)
      : options(o), system(std::move(model), base, parameter, o.ncol) {}

  CycleOptions options;
  CollocationSystem system;
  CycleBranch branch;
  PointData current;
  // Factored at current.y with the corrector's rows (chord matrix).
  CondensedSolver current_solver;
  bool chord_valid = false;
  // Factored at the next point (its tangent and multipliers), and before
  // that the corrector's fresh Jacobians. Event location also analyses its
  // iterates here (next_solver_spent), and the next point is factored again
  // afterwards: one factorization per event step, where a third solver
  // would be a few hundred KB more memory, slow to touch fresh. (Location
  // keeps the chord of the current point: iterates near a branch point are
  // nearly singular and make a poor chord.)
  CondensedSolver next_solver;
  bool next_solver_spent = false;
  Eigen::MatrixXd phase_row;  // phase condition with reference current.y
  LinearRow arclength_row;    // <current.t, .>, target for step 0
  double step = 0.0;
  // The tangent at the previous point and the step from it: the predictor
  // adds the curvature term (ds^2 / 2) dt/ds from their difference.
  CycleState previous_t;
  double previous_step = 0.0;
  int steps = 0;
  int steps_since_adapt = 0;
  double first_period = 0.0;
  // Small steps near a branch point can all fail where one longer step
  // passes it: tried once per step before the branch gives up.
  bool jump_tried = false;
  std::vector<double> unresolved_folds;  // where ResolvedFold warned
  bool skip_events_once = false;
  // Memory: the working storage (EstimateCycleMemory) and the points kept
  // (CyclePointBytes each, their orbits taken off when dropped).
  double working_bytes = 0.0;
  double stored_bytes = 0.0;
  double PointBytes(bool with_orbit) const {
    return CyclePointBytes(system.dimension(), options.ntst, options.ncol, with_orbit);
  }

  double Weighted(const CycleState& a, const CycleState& b) const {
    return system.InnerProduct(a.orbit, b.orbit) +
           options.period_weight * a.orbit.period * b.orbit.period + a.parameter * b.parameter;
  }

  // Weighted(p.t, x) through p's tangent row where it has one (one dot
  // product instead of the Gram matrices of every interval); x on p's mesh.
  double AlongTangent(const PointData& p, const CycleState& x) const {
    if (p.tangent_row.size() == 0) return Weighted(p.t, x);
    return Apply(p.tangent_row, x.orbit.nodes) +
           options.period_weight * p.t.orbit.period * x.orbit.period + p.t.parameter * x.parameter;
  }

  LinearRow RowAlong(const CycleState& t) const {
    LinearRow row;
    row.nodes = system.InnerProductRow(t.orbit);
    row.period = options.period_weight * t.orbit.period;
    row.parameter = t.parameter;
    return row;
  }

  bool SetRows(CondensedSolver* solver, const Eigen::MatrixXd& phase, const LinearRow& row) const {
    Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(2, 2);
    extra(1, 0) = row.period;
    extra(1, 1) = row.parameter;
    return solver->SetBorders({phase, row.nodes}, extra);
  }

  bool Refactor(const CycleState& y, const Eigen::MatrixXd& phase, const LinearRow& row,
                CondensedSolver* solver) const {
    return system.FactorJacobian(y, solver) && SetRows(solver, phase, row);
  }

  // Newton-chord on collocation, periodicity, phase and `row`. `chord` is a
  // factorization with these rows (or null: start with Newton). The matrix
  // is refactored (in `workspace`, another solver than the chord) when the
  // iteration contracts too slowly.
  bool Correct(CycleState* y, const Eigen::MatrixXd& phase, const LinearRow& row,
               const CondensedSolver* chord, CondensedSolver* workspace, int* iterations,
               double* contraction = nullptr, int max_iterations = 0) {
    if (contraction) *contraction = 0.0;
    if (max_iterations <= 0) max_iterations = options.newton_max_iterations;
    const CondensedSolver* solver = chord;
    bool fresh = false;
    if (!solver) {
      if (!Refactor(*y, phase, row, workspace)) return false;
      solver = workspace;
      fresh = true;
    }
    Eigen::MatrixXd collocation, dnodes;
    Eigen::VectorXd periodicity, dextra, border(2);
    double previous = std::numeric_limits<double>::infinity();
    for (int it = 0; it < max_iterations; ++it) {
      if (!system.Residual(*y, &collocation, &periodicity)) return false;
      border[0] = Apply(phase, y->orbit.nodes);
      border[1] = row.Value(*y) - row.target;
      // The Newton step is minus the solution for the residual (exactly:
      // the solve is linear and negation exact), without negated copies.
      bool solved = solver->Solve(collocation, periodicity, border, &dnodes, &dextra);
      if (!solved) {
        if (fresh) return false;
        if (!Refactor(*y, phase, row, workspace)) return false;
        solver = workspace;
        fresh = true;
        solved = solver->Solve(collocation, periodicity, border, &dnodes, &dextra);
        if (!solved) return false;
      }
      y->orbit.nodes -= dnodes;
      y->orbit.period -= dextra[0];
      y->parameter -= dextra[1];
      if (iterations) *iterations = it + 1;
      const double size =
          std::max({dnodes.cwiseAbs().maxCoeff() / (1.0 + y->orbit.nodes.cwiseAbs().maxCoeff()),
                    std::abs(dextra[0]) / (1.0 + std::abs(y->orbit.period)),
                    std::abs(dextra[1]) / (1.0 + std::abs(y->parameter))});
      if (!std::isfinite(size) || !(y->orbit.period > 0)) return false;
      if (it == 1 && contraction) *contraction = size / previous;
      if (size < options.newton_tolerance) return true;
      // A refactorization costs about as much as seven chord iterations, so
      // the chord matrix is kept while it contracts by at least 0.6.
      if (it >= 1 && size > 0.6 * previous) {
        // Slow contraction: a fresh Jacobian at this iterate.
        if (fresh && size > previous) return false;  // Newton itself diverges
        if (!Refactor(*y, phase, row, workspace)) return false;
        solver = workspace;
        fresh = true;
      } else {
        fresh = false;
      }
      previous = size;
    }
    return false;
  }

  // The unit tangent at y (solver factored at y), oriented by `reference`,
  // with the phase row of y and the row <t, .>; leaves the solver with the
  // phase row as border 0. `reference_row` is RowAlong(reference) when the
  // caller has it (the current tangent's: the step's arclength row).
  bool Tangent(const CycleState& y, const CycleState& reference, CondensedSolver* solver,
               PointData* d, const LinearRow* reference_row = nullptr) const {
    d->phase_row = system.PhaseRow(y.orbit);
    const LinearRow along = reference_row ? *reference_row : RowAlong(reference);
    solver->SetBorderRow(0, d->phase_row);
    solver->SetBorderRow(1, along.nodes);
    Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(2, 2);
    extra(1, 0) = along.period;
    extra(1, 1) = along.parameter;
    if (!solver->FinishBorders(extra)) return false;
    const int n = system.dimension();
    const Eigen::MatrixXd zero_collocation =
        Eigen::MatrixXd::Zero(options.ncol * n, y.orbit.ntst());
    Eigen::VectorXd border = Eigen::VectorXd::Zero(2);
    border[1] = 1.0;
    Eigen::MatrixXd tnodes;
    Eigen::VectorXd textra;
    if (!solver->Solve(zero_collocation, Eigen::VectorXd::Zero(n), border, &tnodes, &textra))
      return false;
    CycleState& t = d->t;
    t.orbit = y.orbit;
    t.orbit.nodes = std::move(tnodes);
    t.orbit.period = textra[0];
    t.parameter = textra[1];
    d->tangent_row = system.InnerProductRow(t.orbit);
    const double norm = std::sqrt(Apply(d->tangent_row, t.orbit.nodes) +
                                  options.period_weight * t.orbit.period * t.orbit.period +
                                  t.parameter * t.parameter);
    if (!(norm > 0) || !std::isfinite(norm)) return false;
    t.orbit.nodes /= norm;
    t.orbit.period /= norm;
    t.parameter /= norm;
    d->tangent_row /= norm;
    return true;
  }

  // Jacobian, tangent (oriented by `reference`) and multipliers at a
  // corrected point; leaves `solver` factored at y with the tangent rows.
  // `recorded` is the same solution on the mesh it was computed on, when y
  // was put on a new one: it is the point's orbit. (Measures are taken only
  // of the points recorded, in MakePoint, not of every iterate of a
  // location.)
  std::optional<PointData> Analyse(const CycleState& y, const CycleState& reference,
                                   CondensedSolver* solver, bool with_tangent = true,
                                   const PeriodicOrbit* recorded = nullptr,
                                   const LinearRow* reference_row = nullptr) const {
    PointData d;
    d.y = y;
    d.recorded_orbit = recorded ? *recorded : y.orbit;
    if (!system.FactorJacobian(y, solver)) return std::nullopt;
    // The trivial eigenvector f(u(0)): at mesh points the collocation
    // solution is superconvergent, so this is far more accurate than the
    // polynomial's derivative there.
    const Eigen::VectorXd phase_shift =
        Rhs(system.model(), system.At(y.orbit.nodes.col(0), y.parameter));
    d.multipliers = ComputeFloquetMultipliers(solver->monodromy_left(), solver->monodromy_right(),
                                              options.multiplier_tolerance, &phase_shift);
    d.psi_bp = BranchPointTest(d.multipliers);
    d.psi_pd = PeriodDoublingTest(d.multipliers);
    d.psi_ns = NeimarkSackerTest(d.multipliers);
    if (!with_tangent) {
      d.t = reference;
      return d;
    }
    if (!Tangent(y, reference, solver, &d, reference_row)) return std::nullopt;
    return d;
  }

  // Near a branch point the tangent at the new point is ill-conditioned
  // (the Jacobian has two small singular values) and may turn onto the
  // other branch. When it disagrees with the secant of the step just taken
  // by more than about 35 degrees, the secant (put on the new point's mesh)
  // is the direction instead.
  void KeepDirection(PointData* next, CycleState secant, double length) const {
    if (!(length > 0)) return;
    secant.orbit.nodes /= length;
    secant.orbit.period /= length;
    secant.parameter /= length;
    if (secant.orbit.mesh.size() != next->t.orbit.mesh.size() ||
        secant.orbit.mesh != next->t.orbit.mesh)
      secant = RemeshState(secant, next->t.orbit.mesh);
    if (AlongTangent(*next, secant) >= 0.8) return;
    const double norm = std::sqrt(Weighted(secant, secant));
    secant.orbit.nodes /= norm;
    secant.orbit.period /= norm;
    secant.parameter /= norm;
    next->t = std::move(secant);
    next->tangent_row = system.InnerProductRow(next->t.orbit);
  }

  // The corrector rows of a step from `current`, and the chord matrix.
  void PrepareStep() {
    const bool phase_known = current.phase_row.size() > 0;
    if (phase_known) {
      phase_row = current.phase_row;
    } else {
      phase_row = system.PhaseRow(current.y.orbit);
      current_solver.SetBorderRow(0, phase_row);
    }
    if (current.tangent_row.size() > 0) {
      arclength_row.nodes = current.tangent_row;
      arclength_row.period = options.period_weight * current.t.orbit.period;
      arclength_row.parameter = current.t.parameter;
    } else {
      arclength_row = RowAlong(current.t);
    }
    arclength_row.target = arclength_row.Value(current.y);
    current_solver.SetBorderRow(1, arclength_row.nodes);
    Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(2, 2);
    extra(1, 0) = arclength_row.period;
    extra(1, 1) = arclength_row.parameter;
    chord_valid = current_solver.FinishBorders(extra);
  }

  // What a test function needs of a point: the corrected state only (the
  // parameter), its multipliers, or also its tangent.
  enum class Need { kState, kMultipliers, kTangent };
  static Need NeedOf(CyclePointType type) {
    switch (type) {
      case CyclePointType::kUserValue:
        return Need::kState;
      case CyclePointType::kFold:
        return Need::kTangent;
      default:
        return Need::kMultipliers;
    }
  }

  // The corrected point at arclength sigma from the current one, analysed
  // as far as `need` asks (everything by default).
  std::optional<PointData> PointAt(double sigma, Need need = Need::kTangent,
                                   const PointData* near = nullptr, double near_sigma = 0.0) {
    // Predicted from the current point, or from a corrected point nearby.
    CycleState y = near ? Combine(near->y, sigma - near_sigma, current.t)
                        : Combine(current.y, sigma, current.t);
    LinearRow row = arclength_row;
    row.target += sigma;
    const CycleState guess = y;
    // Near a branch point (the system is singular there) the iteration
    // converges only linearly: a larger budget than for a step.
    const int budget = 3 * options.newton_max_iterations;
    next_solver_spent = true;
    if (!Correct(&y, phase_row, row, chord_valid ? &current_solver : nullptr, &next_solver, nullptr,
                 nullptr, budget)) {
      // The chord iteration may contract too slowly here: Newton from the
      // same guess.
      y = guess;
      if (!chord_valid ||
          !Correct(&y, phase_row, row, nullptr, &next_solver, nullptr, nullptr, budget))
        return std::nullopt;
    }
    if (need == Need::kState) {
      PointData d;
      d.y = y;
      d.recorded_orbit = y.orbit;
      return d;
    }
    return Analyse(y, current.t, &next_solver, need == Need::kTangent, nullptr, &arclength_row);
  }

  double Psi(const Event& e, const PointData& d) const {
    switch (e.type) {
      case CyclePointType::kFold:
        return d.t.parameter;
      case CyclePointType::kBranchPoint:
        return d.psi_bp;
      case CyclePointType::kPeriodDoubling:
        return d.psi_pd;
      case CyclePointType::kNeimarkSacker:
        return d.psi_ns;
      case CyclePointType::kUserValue:
        return d.y.parameter - e.value;
      default:
        return 0.0;
    }
  }

  // Illinois regula falsi on [a, b] in arclength from the current point.
  std::optional<std::pair<double, PointData>> Locate(Event e) {
    double a = e.a, b = e.b, fa = e.psi_a, fb = e.psi_b;
    int side = 0;
    std::optional<PointData> best;
    double best_sigma = 0.0;
    // The previous iterate, for the secant estimate of the distance to the
    // root.
    double previous_c = 0.0, previous_f = 0.0;
    const Need need = NeedOf(e.type);
    // Whether next_solver is factored at best (PointAt analyses there), so
    // that the located point needs only its tangent.
    bool solver_at_best = false;
    // User points cost only a corrector each: located to rounding.
    const double tolerance =
        (e.type == CyclePointType::kUserValue ? 1e-12 : options.locate_tolerance) *
        std::max(std::abs(e.b - e.a), 1e-300);
    for (int it = 0; it < 60; ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
      auto d = best ? PointAt(c, need, &*best, best_sigma) : PointAt(c, need);
      if (!d) {
        c = 0.5 * (a + b);
        d = PointAt(c, need);
        // Right at a branch point the corrector may fail: keep the best
        // iterate found so far.
        if (!d) {
          solver_at_best = false;
          break;
        }
      }
      const double fc = Psi(e, *d);
      best = std::move(d);
      best_sigma = c;
      solver_at_best = need == Need::kMultipliers;
      if (fc == 0.0) break;
      // Located when the secant through the last two iterates puts the root
      // within the tolerance of this one, inside the bracket (the next
      // iterate would move less).
      const double slope = it > 0 && c != previous_c ? (fc - previous_f) / (c - previous_c) : 0.0;
      if (slope != 0.0) {
        const double root = c - fc / slope;
        if (std::abs(c - root) < tolerance && root >= std::min(a, b) && root <= std::max(a, b))
          break;
      }
      previous_c = c;
      previous_f = fc;
      if (e.type == CyclePointType::kUserValue &&
          std::abs(fc) < 1e-14 * std::max(1.0, std::abs(e.value)))
        break;
      if (Sign(fc) == Sign(fa)) {
        a = c;
        fa = fc;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = c;
        fb = fc;
        if (side == +1) fa *= 0.5;
        side = +1;
      }
      if (std::abs(b - a) < tolerance) break;
    }
    if (!best) return std::nullopt;
    // The located point in full; exactly at a branch point the tangent is
    // not defined, and the current one stands in.
    if (solver_at_best) {
      if (!Tangent(best->y, current.t, &next_solver, &*best, &arclength_row)) {
        best->t = current.t;
        best->phase_row.resize(0, 0);
        best->tangent_row.resize(0, 0);
      }
    } else if (need != Need::kTangent) {
      auto full = Analyse(best->y, current.t, &next_solver, true, nullptr, &arclength_row);
      if (!full) full = Analyse(best->y, current.t, &next_solver, false);
      if (!full) return std::nullopt;
      best = std::move(full);
    }
    return std::make_pair(best_sigma, *best);
  }

  std::vector<Event> DetectEvents(const PointData& next, double h) const {
    std::vector<Event> events;
    const PointData& prev = current;
    for (double v : options.user_values) {
      const double a = prev.y.parameter - v, b = next.y.parameter - v;
      if (a != 0.0 && (Sign(a) != Sign(b)))
        events.push_back({CyclePointType::kUserValue, 0, h, a, b, v});
    }
    if (!options.detect_bifurcations || skip_events_once) return events;
    const bool fold = Sign(prev.t.parameter) != Sign(next.t.parameter);
    if (fold) events.push_back({CyclePointType::kFold, 0, h, prev.t.parameter, next.t.parameter});
    if (!prev.multipliers_trusted() || !next.multipliers_trusted()) return events;
    if (!fold && Sign(prev.psi_bp) != Sign(next.psi_bp))
      events.push_back({CyclePointType::kBranchPoint, 0, h, prev.psi_bp, next.psi_bp});
    if (Sign(prev.psi_pd) != Sign(next.psi_pd))
      events.push_back({CyclePointType::kPeriodDoubling, 0, h, prev.psi_pd, next.psi_pd});
    if (Sign(prev.psi_ns) != Sign(next.psi_ns))
      events.push_back({CyclePointType::kNeimarkSacker, 0, h, prev.psi_ns, next.psi_ns});
    return events;
  }

  // A fold of cycles is a turn of the parameter: both ends of the step lie
  // on one side of it, one of them by more than the corrector's accuracy in
  // the parameter. Where the parameter barely moves (next to a nearly
  // degenerate Hopf point, say) the sign of its rate is rounding, and a
  // "fold" there is noise: said as a warning instead.
  bool ResolvedFold(double mu_fold, double mu_end) {
    const double before = current.y.parameter - mu_fold, after = mu_end - mu_fold;
    const double resolution = options.newton_tolerance * std::max(1.0, std::abs(mu_fold));
    if (Sign(before) == Sign(after) && std::max(std::abs(before), std::abs(after)) > resolution)
      return true;
    // Said once for each place (the sign of the rate may flicker there
    // over several steps).
    for (double warned : unresolved_folds)
      if (std::abs(warned - mu_fold) <= 100 * resolution) return false;
    unresolved_folds.push_back(mu_fold);
    branch.warnings.push_back(fmt::format(
        "the parameter is stationary to within the corrector's accuracy ({:.1e}) near {} = "
        "{:.10g}: "
        "a fold of cycles there, if any, is not resolved (a smaller --cycle-tol helps)",
        resolution, branch.parameter_name, mu_fold));
    return false;
  }

  CyclePoint MakePoint(const PointData& d, CyclePointType type, double arclength) const {
    CyclePoint p;
    p.orbit = d.recorded_orbit;
    p.parameter = d.y.parameter;
    p.measures = MeasureOrbit(d.recorded_orbit);
    p.multipliers = d.multipliers;
    p.parameter_rate = d.t.parameter;
    p.arclength = arclength;
    p.step = steps;
    p.type = type;
    return p;
  }

  void Finish(CycleTermination t, std::string message) {
    branch.termination = t;
    branch.message = std::move(message);
    RelabelTurnsAtBranchPoints(&branch);
    if (branch.points.back().type == CyclePointType::kRegular)
      branch.points.back().type = CyclePointType::kEnd;
  }
};

CycleContinuation::CycleContinuation(ModelPtr model, const OperatingPoint& base, int parameter,
                                     const CycleStart& start, const CycleOptions& options) {
  const ModelInfo& info = model->info();
  const int n = info.state_count();
  CheckCycleOptions(n, options);
  if (parameter < 0 || parameter >= info.parameter_count())
    throw InputError("cycle continuation parameter index out of range");
  if (start.guess.orbit.dimension() != n)
    throw InputError(fmt::format("the starting orbit has {} components, the model {} states",
                                 start.guess.orbit.dimension(), n));
  if (start.guess.orbit.ncol != options.ncol)
    throw InputError("the starting orbit's NCOL differs from the options'");
  state_ = std::make_unique<State>(std::move(model), base, parameter, options);
  State& s = *state_;
  s.step = options.initial_step;
  s.working_bytes = EstimateCycleMemory(n, options);
  s.branch.parameter = parameter;
  s.branch.parameter_name = info.parameters[parameter].name;
  s.branch.base = base;
  s.branch.origin = start.origin;

  CycleState y = start.guess;
  CycleState reference = start.direction;
  std::optional<PointData> first;
  switch (start.correction) {
    case CycleStart::Correction::kHyperplane: {
      const Eigen::MatrixXd phase = s.system.PhaseRow(y.orbit);
      LinearRow row = s.RowAlong(reference);
      row.target = row.Value(y);
      if (!s.Correct(&y, phase, row, nullptr, &s.current_solver, nullptr))
        throw NumericalError(
            fmt::format("the first periodic orbit ({}) did not converge", start.origin));
      first = s.Analyse(y, reference, &s.current_solver);
      break;
    }
    case CycleStart::Correction::kFixedParameter: {
      const Eigen::MatrixXd phase = s.system.PhaseRow(y.orbit);
      LinearRow row;
      row.nodes = Eigen::MatrixXd::Zero(n, y.orbit.node_count());
      row.parameter = 1.0;
      row.target = y.parameter;
      if (!s.Correct(&y, phase, row, nullptr, &s.current_solver, nullptr))
        throw NumericalError(
            fmt::format("the given orbit did not converge to a periodic orbit at {} = {} ({})",
                        s.branch.parameter_name, y.parameter, start.origin));
      first = s.Analyse(y, reference, &s.current_solver);
      break;
    }
    case CycleStart::Correction::kNone: {
      const double norm = std::sqrt(s.Weighted(reference, reference));
      reference.orbit.nodes /= norm;
      reference.orbit.period /= norm;
      reference.parameter /= norm;
      first = s.Analyse(y, reference, &s.current_solver, false);
      s.skip_events_once = true;
      break;
    }
  }
  if (!first)
    throw NumericalError(fmt::format("the first periodic orbit ({}) is singular", start.origin));
  s.current = std::move(*first);
  s.first_period = s.current.y.orbit.period;
  s.branch.points.push_back(s.MakePoint(s.current, CyclePointType::kStart, 0.0));
  s.stored_bytes = s.PointBytes(true);
  s.PrepareStep();
  const double mu = s.current.y.parameter;
  if (mu < options.parameter_min || mu > options.parameter_max) {
    s.Finish(
        CycleTermination::kParameterBound,
        fmt::format("the first orbit lies outside the range: {} = {} is not in [{}, {}]",
                    s.branch.parameter_name, mu, options.parameter_min, options.parameter_max));
  }
}

CycleContinuation::~CycleContinuation() = default;
CycleContinuation::CycleContinuation(CycleContinuation&&) noexcept = default;

bool CycleContinuation::done() const {
  return state_->branch.termination != CycleTermination::kRunning;
}
const CycleBranch& CycleContinuation::branch() const { return state_->branch; }
CycleBranch CycleContinuation::TakeBranch() { return std::move(state_->branch); }

void CycleContinuation::Step() {
  State& s = *state_;
  if (done()) return;
  const CycleOptions& o = s.options;
  CycleBranch& branch = s.branch;
  if (s.steps >= o.max_steps) {
    s.Finish(CycleTermination::kMaxSteps,
             fmt::format("stopped after the maximum of {} steps", o.max_steps));
    return;
  }
  // A step adds a point with its orbit (and one per event): stop before the
  // branch passes the budget.
  if (!o.max_memory.Fits(s.working_bytes + s.stored_bytes + 2 * s.PointBytes(true))) {
    s.Finish(CycleTermination::kMemoryLimit,
             fmt::format("stopped at the memory budget of {}: the working storage takes {} and "
                         "the {} points kept {} (at {} = {:.10g})",
                         FormatBytes(o.max_memory.bytes()), FormatBytes(s.working_bytes),
                         branch.points.size(), FormatBytes(s.stored_bytes), branch.parameter_name,
                         s.current.y.parameter));
    return;
  }
  // Every `adapt_every` steps the new point is put on a mesh that
  // equidistributes its error before it is analysed, so that one
  // factorization serves both the adaptation and the point.
  const bool adapt = o.adapt_every > 0 && s.steps_since_adapt + 1 >= o.adapt_every;
  // Predictor-corrector with step halving on failure.
  std::optional<PointData> next;
  int iterations = 0;
  double contraction = 0.0;
  double step_length = 0.0;
  for (;;) {
    CycleState y = Combine(s.current.y, s.step, s.current.t);
    if (s.previous_step > 0) {
      if (s.previous_t.orbit.mesh.size() != s.current.t.orbit.mesh.size() ||
          s.previous_t.orbit.mesh != s.current.t.orbit.mesh)
        s.previous_t = RemeshState(s.previous_t, s.current.t.orbit.mesh);
      // Only while the branch bends gently: where the tangent turns fast
      // (near a branch point) the extrapolation is no better than the line.
      if (s.AlongTangent(s.current, s.previous_t) > 0.95) {
        const double c = 0.5 * s.step * s.step / s.previous_step;
        y = Combine(y, c, Combine(s.current.t, -1.0, s.previous_t));
      }
    }
    LinearRow row = s.arclength_row;
    row.target += s.step;
    bool converged = s.Correct(&y, s.phase_row, row, s.chord_valid ? &s.current_solver : nullptr,
                               &s.next_solver, &iterations, &contraction);
    CycleState secant;
    if (converged) {
      secant = Combine(y, -1.0, s.current.y);
      step_length = std::sqrt(s.Weighted(secant, secant));
    }
    if (converged && s.step > 2 * o.min_step) {
      // A corrected point far off the tangent line (the corrector jumped to
      // another branch near a branch point, or the branch turns sharply
      // within the step) is rejected: a smaller step.
      converged = step_length > 0 && s.AlongTangent(s.current, secant) >= 0.9 * step_length;
    }
    if (converged) {
      if (adapt) {
        const Eigen::VectorXd mesh = EquidistributedMesh(y.orbit, o.ntst);
        next = s.Analyse(RemeshState(y, mesh), RemeshState(s.current.t, mesh), &s.next_solver, true,
                         &y.orbit);
      } else {
        next = s.Analyse(y, s.current.t, &s.next_solver, true, nullptr, &s.arclength_row);
      }
      if (next) {
        s.KeepDirection(&*next, std::move(secant), step_length);
        break;
      }
    }
    s.step *= 0.5;
    if (s.step < o.min_step && !s.jump_tried && s.previous_step > 0) {
      s.jump_tried = true;
      s.step = std::min(o.max_step, 4.0 * std::max(o.initial_step, s.previous_step));
      continue;
    }
    if (s.step < o.min_step) {
      s.Finish(CycleTermination::kStepTooSmall,
               fmt::format("the corrector failed even with the minimum step {} (at {} = {}, "
                           "period {}): the branch may end or turn sharply here",
                           o.min_step, branch.parameter_name, s.current.y.parameter,
                           s.current.y.orbit.period));
      return;
    }
  }
  s.jump_tried = false;
  ++s.steps;
  s.steps_since_adapt = adapt ? 0 : s.steps_since_adapt + 1;
  double h = s.step;

  // Stop exactly on a parameter bound (Illinois regula falsi on the
  // parameter); if that fails, the branch ends at the last point inside.
  bool at_bound = false;
  const double mu1 = next->y.parameter;
  if (mu1 > o.parameter_max || mu1 < o.parameter_min) {
    const double bound = mu1 > o.parameter_max ? o.parameter_max : o.parameter_min;
    const double accuracy = 1e-12 * std::max(1.0, std::abs(bound));
    double a = 0, b = h, fa = s.current.y.parameter - bound, fb = mu1 - bound;
    int side = 0;
    std::optional<PointData> hit;
    for (int it = 0; it < 60 && Sign(fa) != Sign(fb); ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      hit = hit ? s.PointAt(c, State::Need::kState, &*hit, h) : s.PointAt(c, State::Need::kState);
      if (!hit) break;
      const double fc = hit->y.parameter - bound;
      h = c;
      if (std::abs(fc) < accuracy) break;
      if (Sign(fc) == Sign(fa)) {
        a = c;
        fa = fc;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = c;
        fb = fc;
        if (side == +1) fa *= 0.5;
        side = +1;
      }
    }
    if (hit && std::abs(hit->y.parameter - bound) < 1e3 * accuracy)
      hit = s.Analyse(hit->y, s.current.t, &s.next_solver, true, nullptr, &s.arclength_row);
    else
      hit.reset();
    if (!hit) {
      s.Finish(
          CycleTermination::kParameterBound,
          fmt::format("reached the end of the range, {} = {}: the last point inside is at "
                      "{} = {:.10g} (the orbit exactly at the bound did not converge)",
                      branch.parameter_name, bound, branch.parameter_name, s.current.y.parameter));
      return;
    }
    next = std::move(hit);
    s.next_solver_spent = false;
    const CycleState delta = Combine(next->y, -1.0, s.current.y);
    step_length = std::sqrt(s.Weighted(delta, delta));
    at_bound = true;
  }

  // Events over this step, located and inserted in arclength order.
  std::vector<std::pair<double, CyclePoint>> found;
  const double s0 = branch.points.back().arclength;
  for (const Event& e : s.DetectEvents(*next, h)) {
    auto located = s.Locate(e);
    if (!located) {
      // Not even one corrected point inside the step: the event is
      // reported at the end of the step, with its test-function value.
      located = std::make_pair(h, *next);
    }
    const auto& [sigma, d] = *located;
    if (e.type == CyclePointType::kNeimarkSacker && !HasUnitCirclePair(d.multipliers, 1e-4))
      continue;  // a neutral saddle (real mu_i mu_j = 1), not a torus bifurcation
    if (e.type == CyclePointType::kFold && !s.ResolvedFold(d.y.parameter, next->y.parameter))
      continue;
    const CycleState delta = Combine(d.y, -1.0, s.current.y);
    found.emplace_back(sigma, s.MakePoint(d, e.type, s0 + std::sqrt(s.Weighted(delta, delta))));
    if (e.type == CyclePointType::kFold || e.type == CyclePointType::kPeriodDoubling ||
        e.type == CyclePointType::kNeimarkSacker) {
      CyclePoint& point = found.back().second;
      const OperatingPoint at = s.system.At(point.orbit.nodes.col(0), point.parameter);
      try {
        if (e.type == CyclePointType::kFold) {
          point.fold_of_cycles = ComputeFoldOfCyclesNormalForm(s.system.model(), at, point.orbit);
        } else if (e.type == CyclePointType::kPeriodDoubling) {
          point.period_doubling =
              ComputePeriodDoublingNormalForm(s.system.model(), at, point.orbit);
        } else {
          point.neimark_sacker = ComputeNeimarkSackerNormalForm(s.system.model(), at, point.orbit);
        }
      } catch (const NumericalError& error) {
        branch.warnings.push_back(fmt::format("no normal form at the {} point at {}: {}",
                                              ToString(e.type), point.parameter, error.what()));
      }
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // The previous newest point is no longer the newest. Before a branch
  // point it keeps its orbit: the switch to the other branch there takes
  // its secant for the direction of this one (cycle_start.hpp).
  const bool before_branch_point = std::any_of(found.begin(), found.end(), [](const auto& f) {
    return f.second.type == CyclePointType::kBranchPoint;
  });
  if (!o.keep_orbits && !before_branch_point &&
      branch.points.back().type == CyclePointType::kRegular) {
    PeriodicOrbit& dropped = branch.points.back().orbit;
    dropped.nodes.resize(0, 0);
    dropped.mesh.resize(0);
    s.stored_bytes -= s.PointBytes(true) - s.PointBytes(false);
  }
  for (auto& [sigma, point] : found) {
    branch.special.push_back(static_cast<int>(branch.points.size()));
    branch.points.push_back(std::move(point));
    s.stored_bytes += s.PointBytes(true);
  }
  branch.points.push_back(s.MakePoint(*next, CyclePointType::kRegular, s0 + step_length));
  s.stored_bytes += s.PointBytes(true);
  s.previous_t = s.current.t;
  s.previous_step = at_bound ? 0.0 : step_length;
  // Location analysed its iterates in next_solver: the next point's
  // factorization again (the same as before), with the phase row as border
  // 0 as Analyse leaves it; PrepareStep sets the other. Should it fail, the
  // chord is invalid and the next step starts with Newton.
  if (s.next_solver_spent) {
    s.next_solver_spent = false;
    if (s.system.FactorJacobian(next->y, &s.next_solver))
      s.next_solver.SetBorderRow(0, next->phase_row);
  }
  s.current = std::move(*next);
  std::swap(s.current_solver, s.next_solver);
  s.skip_events_once = false;
  s.PrepareStep();

  const double period = s.current.y.orbit.period;
  const double mu = s.current.y.parameter;
  if (at_bound) {
    s.Finish(CycleTermination::kParameterBound,
             fmt::format("reached the end of the range, {} = {}", branch.parameter_name, mu));
    return;
  }
  if (period > o.max_period || period > o.max_period_ratio * s.first_period) {
    s.Finish(CycleTermination::kPeriodBound,
             fmt::format("the period grew to {:.6g} ({:.3g} times the first orbit's) at {} = "
                         "{:.10g}: the orbit probably approaches a homoclinic orbit or a "
                         "saddle-node on the cycle",
                         period, period / s.first_period, branch.parameter_name, mu));
    return;
  }
  double amplitude = 0.0, size = 1.0;
  const OrbitMeasures& measures = branch.points.back().measures;  // of s.current
  for (int k = 0; k < measures.maximum.size(); ++k) {
    amplitude = std::max(amplitude, measures.Amplitude(k));
    size = std::max({size, std::abs(measures.maximum[k]), std::abs(measures.minimum[k])});
  }
  if (amplitude < 1e-7 * size) {
    s.Finish(CycleTermination::kEquilibrium,
             fmt::format("the orbit shrank to an equilibrium at {} = {:.10g} (amplitude {:.3g}): "
                         "the branch ends at a Hopf point",
                         branch.parameter_name, mu, amplitude));
    return;
  }
  if (ClosesOnItself(branch)) {
    s.Finish(CycleTermination::kClosed,
             fmt::format("the branch closed on itself: back at its first orbit ({} = {:.10g}, "
                         "period {:.8g})",
                         branch.parameter_name, branch.points.front().parameter,
                         branch.points.front().period()));
    return;
  }
  // Step adaptation: the chord iteration contracts by a factor that grows
  // in proportion to the step; aim at 0.45 (a chord iteration costs a
  // sixth of a factorization, so longer steps with one iteration more pay).
  double factor = 2.0;
  if (iterations > 1 && contraction > 0) factor = std::clamp(0.45 / contraction, 0.5, 2.0);
  if (iterations >= o.newton_max_iterations - 2) factor = std::min(factor, 0.5);
  s.step = std::clamp(s.step * factor, o.min_step, o.max_step);
}

CycleBranch ContinueCycles(ModelPtr model, const OperatingPoint& base, int parameter,
                           const CycleStart& start, const CycleOptions& options) {
  CycleContinuation c(std::move(model), base, parameter, start, options);
  while (!c.done()) c.Step();
  return c.TakeBranch();
}

}  // namespace bifctl
