#include "bifctl/continuation/continuation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "bifctl/continuation/branch_events.hpp"
#include "bifctl/continuation/branch_point_system.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(PointType t) {
  switch (t) {
    case PointType::kRegular:
      return "";
    case PointType::kStart:
      return "start";
    case PointType::kEnd:
      return "end";
    case PointType::kFold:
      return "LP";
    case PointType::kHopf:
      return "HB";
    case PointType::kBranchPoint:
      return "BP";
  }
  return "";
}

std::optional<PointType> PointTypeFromString(const std::string& s) {
  for (PointType t : {PointType::kRegular, PointType::kStart, PointType::kEnd, PointType::kFold,
                      PointType::kHopf, PointType::kBranchPoint}) {
    if (ToString(t) == s) return t;
  }
  return std::nullopt;
}

std::string ToString(ContinuationTermination t) {
  switch (t) {
    case ContinuationTermination::kRunning:
      return "running";
    case ContinuationTermination::kParameterBound:
      return "parameter_bound";
    case ContinuationTermination::kMaxSteps:
      return "max_steps";
    case ContinuationTermination::kStateNormBound:
      return "state_norm_bound";
    case ContinuationTermination::kStepTooSmall:
      return "step_too_small";
    case ContinuationTermination::kSingular:
      return "singular";
    case ContinuationTermination::kMemoryLimit:
      return "memory_limit";
  }
  return "";
}

bool ContinuationOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string text) {
    *why = std::move(text);
    return false;
  };
  if (!(min_step > 0) || !std::isfinite(min_step))
    return fail("the minimum step must be a positive number");
  if (!(max_step >= min_step) || !std::isfinite(max_step))
    return fail("the maximum step must be a number at least the minimum step");
  if (!(initial_step >= min_step && initial_step <= max_step))
    return fail(
        fmt::format("the initial step {} must lie between the "
                    "minimum {} and maximum {} steps",
                    initial_step, min_step, max_step));
  if (max_steps < 1) return fail("the maximum number of steps must be >= 1");
  if (!(parameter_min < parameter_max)) return fail("the parameter range is empty");
  if (!(max_state_norm > 0)) return fail("the state norm bound must be > 0");
  if (direction != 1 && direction != -1) return fail("the direction must be +1 or -1");
  if (!(newton_tolerance > 0)) return fail("the Newton tolerance must be > 0");
  if (newton_max_iterations < 1) return fail("the Newton iteration limit must be >= 1");
  if (!(locate_tolerance > 0)) return fail("the location tolerance must be positive");
  if (!max_memory.IsValid()) return fail("the memory budget must be positive");
  return true;
}

double BranchPointBytes(int state_count) {
  const double n = state_count;
  return 2.0 * sizeof(BranchPoint) + HeapBlockBytes(8 * n) + HeapBlockBytes(8 * (n + 1)) +
         HeapBlockBytes(16 * n);
}

OperatingPoint Branch::At(int index) const {
  OperatingPoint at = base;
  at.x = points[index].x;
  at.p[parameter] = points[index].parameter;
  return at;
}

int Branch::CountOf(PointType type) const {
  int count = 0;
  for (int i : special) count += points[i].type == type;
  return count;
}

namespace {

// A Hopf point found at an end of the branch (the start, or a bound it
// stopped on) lies within this many location tolerances of it.
constexpr double kEndHopfTolerance = 10.0;

}  // namespace

struct Continuation::State {
  ModelPtr model;
  int parameter;
  ContinuationOptions options;
  Branch branch;
  BranchSample current;
  double step = 0.0;
  int steps = 0;
  int n = 0;
  double point_bytes = 0.0;  // BranchPointBytes(n)

  OperatingPoint AtY(const Eigen::VectorXd& y) const {
    OperatingPoint at = branch.base;
    at.x = y.head(n);
    at.p[parameter] = y[n];
    return at;
  }

  // Newton on [f(y); t0 . (y - y0) - sigma] = 0 from y_guess. Converged when
  // the update and the residual are below the tolerance, or, next to a
  // singular point (a branch point, where this system is singular and the
  // update cannot shrink below rounding divided by the smallest singular
  // value), when the residual is within tolerance and the updates stop
  // shrinking.
  std::optional<Eigen::VectorXd> Correct(const Eigen::VectorXd& y_guess, const Eigen::VectorXd& y0,
                                         const Eigen::VectorXd& t0, double sigma, double tolerance,
                                         int max_iterations, int* iterations) const {
    Eigen::VectorXd y = y_guess;
    Eigen::MatrixXd M(n + 1, n + 1);
    Eigen::VectorXd G(n + 1);
    double previous_size = std::numeric_limits<double>::infinity();
    for (int it = 0; it <= max_iterations; ++it) {
      const OperatingPoint at = AtY(y);
      const Eigen::VectorXd f = Rhs(*model, at);
      if (!f.allFinite()) return std::nullopt;
      G.head(n) = f;
      G[n] = t0.dot(y - y0) - sigma;
      M.topRows(n) = ExtendedJacobian(*model, at, parameter);
      M.row(n) = t0.transpose();
      Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
      const Eigen::VectorXd dy = lu.solve(-G);
      if (!dy.allFinite()) return std::nullopt;
      y += dy;
      if (iterations) *iterations = it + 1;
      const double size = dy.lpNorm<Eigen::Infinity>() / std::max(1.0, y.lpNorm<Eigen::Infinity>());
      const double residual = f.lpNorm<Eigen::Infinity>();
      if (size < tolerance && residual < 1e3 * tolerance) return y;
      if (it >= 2 && residual < 1e3 * tolerance && size < 1e-6 && size >= 0.5 * previous_size)
        return y;
      previous_size = size;
    }
    return std::nullopt;
  }

  // Tangent, spectrum and test-function values at a corrected point.
  BranchSample Analyse(const Eigen::VectorXd& y, const Eigen::VectorXd& t_ref) const {
    BranchSample d;
    d.y = y;
    const OperatingPoint at = AtY(y);
    const Eigen::MatrixXd A = ExtendedJacobian(*model, at, parameter);
    Eigen::MatrixXd M(n + 1, n + 1);
    M.topRows(n) = A;
    M.row(n) = t_ref.transpose();
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n + 1);
    e[n] = 1.0;
    d.t = M.partialPivLu().solve(e);
    d.t.normalize();
    if (d.t.dot(t_ref) < 0) d.t = -d.t;
    M.row(n) = d.t.transpose();
    d.bordered_det = M.partialPivLu().determinant();
    d.spectrum = ComputeSpectrum(A.leftCols(n));
    // Exact d lambda/ds = l (dJ/ds) r with l r = 1.
    Eigen::VectorXd tp = Eigen::VectorXd::Zero(at.p.size());
    tp[parameter] = d.t[n];
    const Eigen::MatrixXd dJ = JacobianDerivative(*model, at, d.t.head(n), tp);
    d.eigenvalue_rate.resize(n);
    for (int k = 0; k < n; ++k) {
      d.eigenvalue_rate[k] = (d.spectrum.left.row(k) * dJ.cast<std::complex<double>>() *
                              d.spectrum.right.col(k))(0, 0);
    }
    return d;
  }

  BranchPoint MakePoint(const BranchSample& d, PointType type, double arclength) const {
    BranchPoint p;
    p.x = d.y.head(n);
    p.parameter = d.y[n];
    p.tangent = d.t;
    p.arclength = arclength;
    p.step = steps;
    p.eigenvalues = d.spectrum.eigenvalues;
    p.unstable_count = d.spectrum.unstable_count;
    p.stability = d.spectrum.stability;
    p.type = type;
    return p;
  }

  // Corrected point at arclength sigma from the current point.
  std::optional<BranchSample> PointAt(double sigma) const {
    const Eigen::VectorXd guess = current.y + sigma * current.t;
    auto y = Correct(guess, current.y, current.t, sigma, std::min(1e-13, options.newton_tolerance),
                     25, nullptr);
    if (!y) return std::nullopt;
    return Analyse(*y, current.t);
  }

  StepContext Context() const {
    StepContext c;
    c.start = &current;
    c.sample_at = [this](double sigma) { return PointAt(sigma); };
    c.parameter_name = branch.parameter_name;
    return c;
  }

  void Warn(const std::string& text) {
    if (std::find(branch.warnings.begin(), branch.warnings.end(), text) == branch.warnings.end())
      branch.warnings.push_back(text);
  }

  // The number of eigenvalue pairs of `s` within rounding of `lambda` (the
  // critical pair's multiplicity at a Hopf point).
  static int PairMultiplicity(const Spectrum& s, std::complex<double> lambda) {
    int count = 0;
    const double tolerance = 1e-6 * std::max(1.0, std::abs(lambda));
    for (int k = 0; k < s.eigenvalues.size(); ++k)
      count += s.eigenvalues[k].imag() > 0 && std::abs(s.eigenvalues[k] - lambda) <= tolerance;
    return std::max(count, 1);
  }

  // The special points of the step current -> next (next at sigma = h), in
  // arclength order.
  std::vector<BranchPoint> StepEvents(const BranchSample& next, double h, double s0) {
    std::vector<BranchPoint> found;
    if (!options.detect_bifurcations) return found;
    const StepContext context = Context();
    EventScan scan = ScanStep(context, next, h);
    for (const std::string& w : scan.warnings) Warn(w);
    std::vector<std::pair<double, BranchPoint>> points;
    for (const BranchEvent& e : scan.events) {
      LocatedEvent located = LocateEvent(context, e, 0.1 * options.locate_tolerance);
      if (e.type == PointType::kBranchPoint) RefineBranchPoint(e, &located);
      const BranchSample& d = located.sample;
      if (located.located && e.type == PointType::kHopf) {
        // A crossing with vanishing frequency is a real eigenvalue (LP/BP),
        // and one whose tracked pair is not on the axis there is a real
        // crossing that the tracking mistook for it.
        if (std::abs(located.lambda.imag()) <= FrequencyTolerance(d.spectrum)) continue;
        if (!e.tangency &&
            std::abs(located.lambda.real()) > 1e-3 * std::max(std::abs(e.psi_a), std::abs(e.psi_b)))
          continue;
      }
      BranchPoint p = MakePoint(d, e.type, s0 + (d.y - current.y).norm());
      const double mu_a = e.sample_a->y[n], mu_b = e.sample_b->y[n];
      p.bracket_low = std::min(mu_a, mu_b);
      p.bracket_high = std::max(mu_a, mu_b);
      p.psi_low = mu_a <= mu_b ? e.psi_a : e.psi_b;
      p.psi_high = mu_a <= mu_b ? e.psi_b : e.psi_a;
      p.located = located.located;
      p.tangency = e.tangency;
      if (!located.located) {
        p.note = fmt::format(
            "detected but not located: the test function changes sign from {:.3g} to {:.3g} "
            "between {} = {:.12g} and {:.12g}; {}",
            p.psi_low, p.psi_high, branch.parameter_name, p.bracket_low, p.bracket_high,
            located.reason);
      } else if (e.tangency) {
        p.note =
            "the real part of a complex pair touches zero here without a sign change that "
            "rounding can resolve: two Hopf points within rounding of each other, or none";
      }
      if (e.type == PointType::kHopf) p.multiplicity = PairMultiplicity(d.spectrum, located.lambda);
      points.emplace_back(located.sigma, std::move(p));
    }
    std::sort(points.begin(), points.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [sigma, p] : points) {
      if (!found.empty() && Duplicate(found.back(), p)) {
        // Two pairs crossing at one point (a repeated eigenvalue) are one
        // Hopf point of higher multiplicity; a fold on top of a branch point
        // is the branch point (the parameter turns on a branch through it).
        if (p.type == PointType::kBranchPoint) found.back() = std::move(p);
        if (p.type == PointType::kHopf && found.back().multiplicity < 2)
          Warn(fmt::format(
              "two crossings of the imaginary axis were located at the same simple Hopf point "
              "({} = {:.10g}): a pair was followed wrongly and another Hopf point nearby may be "
              "missing (a smaller --ds-max helps)",
              branch.parameter_name, p.parameter));
        continue;
      }
      found.push_back(std::move(p));
    }
    return found;
  }

  // Next to a branch point the corrector is accurate to about sqrt(rounding)
  // only (it is singular there): the regular defining system of
  // branch_point_system.hpp gives the point itself, when it converges to a
  // point inside the event's bracket.
  void RefineBranchPoint(const BranchEvent& e, LocatedEvent* located) const {
    const auto solution = SolveBranchPointSystem(*model, branch.base, parameter, located->sample.y);
    if (!solution) return;
    const double mu = solution->y[n];
    const double lo = std::min(e.sample_a->y[n], e.sample_b->y[n]);
    const double hi = std::max(e.sample_a->y[n], e.sample_b->y[n]);
    const double margin = options.locate_tolerance * std::max(1.0, std::abs(mu));
    const double span = (e.sample_b->y - e.sample_a->y).norm();
    if (mu < lo - margin || mu > hi + margin) return;
    if ((solution->y - located->sample.y).norm() > span + margin) return;
    // The branch's own tangent, from the nearby point: at the branch point
    // itself the bordered system that defines it is singular.
    const Eigen::VectorXd tangent = located->sample.t;
    located->sample = Analyse(solution->y, current.t);
    located->sample.t = tangent;
    located->sigma = current.t.dot(solution->y - current.y);
    located->located = true;
    located->reason.clear();
  }

  bool Duplicate(const BranchPoint& a, const BranchPoint& b) const {
    if (!a.located || !b.located) return false;
    const double close = 10 * options.locate_tolerance * std::max(1.0, std::abs(a.parameter));
    if (std::abs(a.parameter - b.parameter) > close) return false;
    if (a.type == PointType::kHopf && b.type == PointType::kHopf) return true;
    auto is = [](const BranchPoint& p, PointType t) { return p.type == t; };
    return (is(a, PointType::kFold) && is(b, PointType::kBranchPoint)) ||
           (is(a, PointType::kBranchPoint) && is(b, PointType::kFold));
  }

  // A complex pair of `d` on the imaginary axis to within the location
  // tolerance in arclength (its real part over its rate): a Hopf point at
  // an end of the branch, where no step brackets it.
  std::optional<BranchPoint> HopfAtEnd(const BranchSample& d, double arclength) const {
    const Eigen::VectorXcd rates = SigmaRates(d, d.t);
    const double tolerance = FrequencyTolerance(d.spectrum);
    for (int k = 0; k < d.spectrum.eigenvalues.size(); ++k) {
      const std::complex<double> lambda = d.spectrum.eigenvalues[k];
      if (!(lambda.imag() > tolerance)) continue;
      // Crossing with a speed above rounding (a pair that sits on the axis
      // for every parameter value, as in a conservative system, crosses
      // nothing), within the tolerance of this point.
      const double rate = std::abs(rates[k].real());
      if (!(rate > 1e-12 * d.spectrum.scale)) continue;
      if (std::abs(lambda.real()) / rate > kEndHopfTolerance * options.locate_tolerance) continue;
      BranchPoint p = MakePoint(d, PointType::kHopf, arclength);
      p.multiplicity = PairMultiplicity(d.spectrum, lambda);
      p.bracket_low = p.bracket_high = p.parameter;
      p.psi_low = p.psi_high = lambda.real();
      p.note = "on the end of the branch";
      return p;
    }
    return std::nullopt;
  }

  // Adds a Hopf point at the last point of the branch when one lies there
  // and the last step did not report it.
  void CheckEndForHopf() {
    if (!options.detect_bifurcations) return;
    const BranchPoint& last = branch.points.back();
    auto hopf = HopfAtEnd(current, last.arclength);
    if (!hopf) return;
    if (!branch.special.empty()) {
      const BranchPoint& previous = branch.points[branch.special.back()];
      if (Duplicate(previous, *hopf)) return;
    }
    const int index = static_cast<int>(branch.points.size()) - 1;
    branch.points.insert(branch.points.begin() + index, *hopf);
    branch.special.push_back(index);
  }
};

Continuation::Continuation(ModelPtr model, const OperatingPoint& start, int parameter,
                           const ContinuationOptions& options,
                           std::optional<Eigen::VectorXd> initial_tangent)
    : state_(std::make_unique<State>()) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("continuation options: " + why);
  State& s = *state_;
  s.model = std::move(model);
  s.parameter = parameter;
  s.options = options;
  s.n = static_cast<int>(start.x.size());
  s.point_bytes = BranchPointBytes(s.n);
  s.step = options.initial_step;
  const ModelInfo& info = s.model->info();
  if (parameter < 0 || parameter >= info.parameter_count())
    throw InputError("continuation parameter index out of range");
  s.branch.parameter = parameter;
  s.branch.parameter_name = info.parameters[parameter].name;
  s.branch.base = start;
  const double mu0 = start.p[parameter];
  if (mu0 < options.parameter_min || mu0 > options.parameter_max) {
    throw InputError(
        fmt::format("the starting value {} = {} lies outside the continuation range "
                    "[{}, {}]",
                    s.branch.parameter_name, mu0, options.parameter_min, options.parameter_max));
  }
  Eigen::VectorXd y(s.n + 1);
  y.head(s.n) = start.x;
  y[s.n] = mu0;
  Eigen::VectorXd reference = Eigen::VectorXd::Zero(s.n + 1);
  if (initial_tangent) {
    if (initial_tangent->size() != s.n + 1)
      throw InputError("the initial tangent must have n + 1 components");
    reference = initial_tangent->normalized();
    const auto corrected = s.Correct(y, y, reference, 0.0, options.newton_tolerance, 25, nullptr);
    if (!corrected) {
      throw NumericalError(
          fmt::format("no equilibrium near the start of the branch ({} = {}) in the hyperplane "
                      "normal to the initial direction",
                      s.branch.parameter_name, mu0));
    }
    y = *corrected;
    if (y[s.n] < options.parameter_min || y[s.n] > options.parameter_max)
      throw NumericalError(
          fmt::format("the start of the branch moved outside the range, to {} = {}",
                      s.branch.parameter_name, y[s.n]));
  } else {
    NewtonOptions newton;
    newton.residual_tolerance = options.newton_tolerance;
    const EquilibriumResult eq = SolveEquilibrium(*s.model, start, newton);
    if (!eq.converged()) {
      throw NumericalError(fmt::format("no equilibrium at the start of the branch ({} = {}): {}",
                                       s.branch.parameter_name, mu0, eq.message));
    }
    y.head(s.n) = eq.point.x;
    reference[s.n] = options.direction;
  }
  s.current = s.Analyse(y, reference);
  s.branch.points.push_back(s.MakePoint(s.current, PointType::kStart, 0.0));
  if (options.detect_bifurcations) {
    if (auto hopf = s.HopfAtEnd(s.current, 0.0)) {
      s.branch.special.push_back(1);
      s.branch.points.push_back(*hopf);
    }
  }
}

Continuation::~Continuation() = default;
Continuation::Continuation(Continuation&&) noexcept = default;

bool Continuation::done() const {
  return state_->branch.termination != ContinuationTermination::kRunning;
}

const Branch& Continuation::branch() const { return state_->branch; }
Branch Continuation::TakeBranch() { return std::move(state_->branch); }

void Continuation::Step() {
  State& s = *state_;
  if (done()) return;
  Branch& branch = s.branch;
  const ContinuationOptions& o = s.options;
  const int n = s.n;
  if (s.steps >= o.max_steps) {
    branch.termination = ContinuationTermination::kMaxSteps;
    branch.message = fmt::format("stopped after the maximum of {} steps", o.max_steps);
    branch.points.back().type = PointType::kEnd;
    return;
  }
  // A step adds a point (and one per event, rarely more than one): stop
  // before the points pass the budget.
  if (!o.max_memory.Fits(static_cast<double>(branch.points.size() + 2) * s.point_bytes)) {
    branch.termination = ContinuationTermination::kMemoryLimit;
    branch.message = fmt::format(
        "stopped at the memory budget of {}: the {} points kept take {} (at {} = {:.10g})",
        FormatBytes(o.max_memory.bytes()), branch.points.size(),
        FormatBytes(static_cast<double>(branch.points.size()) * s.point_bytes),
        branch.parameter_name, s.current.y[n]);
    branch.points.back().type = PointType::kEnd;
    return;
  }
  // Predictor-corrector with step halving on failure.
  std::optional<Eigen::VectorXd> y;
  int iterations = 0;
  for (;;) {
    const Eigen::VectorXd guess = s.current.y + s.step * s.current.t;
    y = s.Correct(guess, s.current.y, s.current.t, s.step, o.newton_tolerance,
                  o.newton_max_iterations, &iterations);
    if (y) break;
    s.step *= 0.5;
    if (s.step < o.min_step) {
      branch.termination = ContinuationTermination::kStepTooSmall;
      branch.message = fmt::format(
          "the corrector failed even with the minimum step {} (at {} = {}): "
          "the branch may end, turn sharply, or the model is not smooth here",
          o.min_step, branch.parameter_name, s.current.y[n]);
      branch.points.back().type = PointType::kEnd;
      return;
    }
  }
  ++s.steps;
  double h = s.step;
  BranchSample next = s.Analyse(*y, s.current.t);

  // Stop exactly on a parameter bound.
  bool at_bound = false;
  const double mu1 = next.y[n];
  if (mu1 > o.parameter_max || mu1 < o.parameter_min) {
    const double bound = mu1 > o.parameter_max ? o.parameter_max : o.parameter_min;
    const double f0 = s.current.y[n] - bound, f1 = mu1 - bound;
    double a = 0, b = h, fa = f0, fb = f1;
    std::optional<BranchSample> hit;
    for (int it = 0; it < 60; ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      hit = s.PointAt(c);
      if (!hit) break;
      const double fc = hit->y[n] - bound;
      if (std::abs(fc) < 1e-14 * std::max(1.0, std::abs(bound))) {
        h = c;
        break;
      }
      if ((fc > 0) == (fa > 0)) {
        a = c;
        fa = fc;
      } else {
        b = c;
        fb = fc;
      }
      h = c;
    }
    if (hit) {
      next = *hit;
      next.y[n] = bound;  // within rounding of the bound already
      at_bound = true;
    }
  }
  if (next.y.head(n).norm() > o.max_state_norm) {
    branch.termination = ContinuationTermination::kStateNormBound;
    branch.message = fmt::format("the state norm exceeded the bound {} at {} = {}",
                                 o.max_state_norm, branch.parameter_name, next.y[n]);
    branch.points.back().type = PointType::kEnd;
    return;
  }

  // Events over this step, located and inserted in arclength order.
  const double s0 = branch.points.back().arclength;
  for (BranchPoint& point : s.StepEvents(next, h, s0)) {
    // A point found at the very start of this step may be the one found at
    // the end of the last (or at the start of the branch).
    if (!branch.special.empty() && s.Duplicate(branch.points[branch.special.back()], point))
      continue;
    branch.special.push_back(static_cast<int>(branch.points.size()));
    branch.points.push_back(std::move(point));
  }
  const double arclength = s0 + (next.y - s.current.y).norm();
  branch.points.push_back(s.MakePoint(next, PointType::kRegular, arclength));
  s.current = next;

  if (at_bound) {
    branch.termination = ContinuationTermination::kParameterBound;
    branch.message =
        fmt::format("reached the end of the range, {} = {}", branch.parameter_name, next.y[n]);
    branch.points.back().type = PointType::kEnd;
    s.CheckEndForHopf();
    return;
  }
  // Step adaptation from the corrector's effort.
  if (iterations <= 3) {
    s.step = std::min(o.max_step, s.step * 1.5);
  } else if (iterations >= 6) {
    s.step = std::max(o.min_step, s.step * 0.6);
  }
}

Branch Continue(ModelPtr model, const OperatingPoint& start, int parameter,
                const ContinuationOptions& options,
                std::optional<Eigen::VectorXd> initial_tangent) {
  Continuation c(std::move(model), start, parameter, options, std::move(initial_tangent));
  while (!c.done()) c.Step();
  return c.TakeBranch();
}

Eigen::VectorXd BranchSwitchTangent(const Model& model, const Branch& branch, int point_index) {
  const BranchPoint& bp = branch.points[point_index];
  const OperatingPoint at = branch.At(point_index);
  const int n = static_cast<int>(bp.x.size());
  const Eigen::MatrixXd A = ExtendedJacobian(model, at, branch.parameter);
  // Null space of A (2-dimensional at a simple branch point) and the left
  // null vector psi of A (A^T psi = 0).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::MatrixXd& V = svd.matrixV();
  Eigen::VectorXd phi1 = bp.tangent.normalized();
  // The null vector most orthogonal to the current tangent.
  Eigen::VectorXd phi2 = V.col(n);
  const Eigen::VectorXd other = V.col(n - 1);
  if (std::abs(other.dot(phi1)) < std::abs(phi2.dot(phi1))) phi2 = other;
  phi2 -= phi2.dot(phi1) * phi1;
  phi2.normalize();
  const Eigen::VectorXd psi = svd.matrixU().col(n - 1);
  auto direction = [&](const Eigen::VectorXd& v) {
    Direction d;
    d.x = v.head(n).cast<std::complex<double>>();
    d.p = Eigen::VectorXcd::Zero(at.p.size());
    d.p[branch.parameter] = v[n];
    return d;
  };
  auto form = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return psi.dot(Derivative(model, at, direction(a), direction(b)).real());
  };
  // psi . D2F[c1 phi1 + c2 phi2]^2 = 0; phi1 is one root (c2 = 0) so
  // a11 = 0 and the other root is c1 / c2 = -a22 / (2 a12).
  const double a12 = form(phi1, phi2), a22 = form(phi2, phi2);
  Eigen::VectorXd t;
  if (std::abs(a12) < 1e-14 * std::max(1.0, std::abs(a22))) {
    t = phi2;  // pitchfork-like: the other branch is orthogonal
  } else {
    t = (-a22 / (2 * a12)) * phi1 + phi2;
  }
  t.normalize();
  if (t[n] < 0 || (t[n] == 0 && t.head(n).sum() < 0)) t = -t;
  return t;
}

}  // namespace bifctl
