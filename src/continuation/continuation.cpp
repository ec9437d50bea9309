#include "bifctl/continuation/continuation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>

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

// What the continuation knows about an accepted point.
struct PointData {
  Eigen::VectorXd y;  // (x, parameter)
  Eigen::VectorXd t;  // unit tangent
  Spectrum spectrum;
  Eigen::VectorXcd eigenvalue_rate;  // d lambda / ds along t
  double bordered_det = 0.0;         // det [f_x f_p; t^T]
};

// An event found over one step: a test function changes sign on [a, b]
// (arclength from the anchor point along its tangent).
struct Event {
  PointType type;
  double a, b;
  double psi_a, psi_b;
  std::complex<double> lambda_a, lambda_b;  // tracked eigenvalue (Hopf)
};

}  // namespace

struct Continuation::State {
  ModelPtr model;
  int parameter;
  ContinuationOptions options;
  Branch branch;
  PointData current;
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

  // Newton on [f(y); t0 . (y - y0) - sigma] = 0 from y_guess.
  std::optional<Eigen::VectorXd> Correct(const Eigen::VectorXd& y_guess, const Eigen::VectorXd& y0,
                                         const Eigen::VectorXd& t0, double sigma, double tolerance,
                                         int max_iterations, int* iterations) const {
    Eigen::VectorXd y = y_guess;
    Eigen::MatrixXd M(n + 1, n + 1);
    Eigen::VectorXd G(n + 1);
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
      if (size < tolerance && f.lpNorm<Eigen::Infinity>() < 1e3 * tolerance) {
        return y;
      }
    }
    return std::nullopt;
  }

  // Tangent, spectrum and test-function values at a corrected point.
  PointData Analyse(const Eigen::VectorXd& y, const Eigen::VectorXd& t_ref) const {
    PointData d;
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

  BranchPoint MakePoint(const PointData& d, PointType type, double arclength) {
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

  // Nearest eigenvalue of `s` to `target` among those with Im >= 0.
  // The eigenvalue of the upper half plane nearest to `target`: among the
  // complex ones first (a tracked pair must not be taken for a real
  // eigenvalue that happens to lie nearer while the pair moves fast), else
  // among all (the pair has become real: the caller rejects it).
  static std::complex<double> Nearest(const Spectrum& s, std::complex<double> target,
                                      double min_imag) {
    std::complex<double> best = s.eigenvalues[0];
    double distance = std::numeric_limits<double>::infinity();
    for (const double floor : {min_imag, -1.0}) {
      for (int k = 0; k < s.eigenvalues.size(); ++k) {
        const auto v = s.eigenvalues[k];
        if (v.imag() < 0 || (floor > 0 && v.imag() <= floor)) continue;
        if (std::abs(v - target) < distance) {
          distance = std::abs(v - target);
          best = v;
        }
      }
      if (std::isfinite(distance)) break;
    }
    return best;
  }

  // Matches eigenvalues of `next` to those of `prev` over a step h.
  std::vector<int> Match(const PointData& prev, const PointData& next, double h) const {
    std::vector<int> match(n, -1);
    std::vector<char> used(n, 0);
    // Greedy on all pair distances, smallest first.
    std::vector<std::tuple<double, int, int>> pairs;
    for (int k = 0; k < n; ++k) {
      const auto predicted = prev.spectrum.eigenvalues[k] + h * prev.eigenvalue_rate[k];
      for (int j = 0; j < n; ++j)
        pairs.emplace_back(std::abs(next.spectrum.eigenvalues[j] - predicted), k, j);
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [dist, k, j] : pairs) {
      if (match[k] >= 0 || used[j]) continue;
      match[k] = j;
      used[j] = 1;
    }
    return match;
  }

  double FrequencyTolerance(const PointData& d) const {
    return 1e-8 * std::max(1.0, d.spectrum.eigenvalues.cwiseAbs().maxCoeff());
  }

  // Test-function value of an event type at a corrected point.
  double Psi(PointType type, const PointData& d, std::complex<double>* tracked) const {
    switch (type) {
      case PointType::kFold:
        return d.t[n];
      case PointType::kBranchPoint:
        return d.bordered_det;
      case PointType::kHopf: {
        *tracked = Nearest(d.spectrum, *tracked, FrequencyTolerance(d));
        return tracked->real();
      }
      default:
        return 0.0;
    }
  }

  // Corrected point at arclength sigma from the current point.
  std::optional<PointData> PointAt(double sigma) const {
    const Eigen::VectorXd guess = current.y + sigma * current.t;
    auto y = Correct(guess, current.y, current.t, sigma, std::min(1e-13, options.newton_tolerance),
                     25, nullptr);
    if (!y) return std::nullopt;
    return Analyse(*y, current.t);
  }

  // Locates the zero of psi on [a, b] by the Illinois variant of regula
  // falsi (superlinear, keeps the bracket).
  std::optional<std::pair<double, PointData>> Locate(Event e) const {
    double a = e.a, b = e.b, fa = e.psi_a, fb = e.psi_b;
    std::complex<double> la = e.lambda_a, lb = e.lambda_b;
    int side = 0;
    std::optional<PointData> best;
    double best_sigma = 0.0;
    const double tolerance = 0.1 * options.locate_tolerance;
    for (int it = 0; it < 100; ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
      auto d = PointAt(c);
      if (!d) {
        c = 0.5 * (a + b);
        d = PointAt(c);
        if (!d) return std::nullopt;
      }
      // Track the eigenvalue from the nearer end of the bracket.
      std::complex<double> lc = (std::abs(c - a) < std::abs(c - b)) ? la : lb;
      const double fc = Psi(e.type, *d, &lc);
      best = d;
      best_sigma = c;
      if (fc == 0.0) break;
      if ((fc > 0) == (fa > 0)) {
        a = c;
        fa = fc;
        la = lc;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = c;
        fb = fc;
        lb = lc;
        if (side == +1) fa *= 0.5;
        side = +1;
      }
      // Bracket in arclength; the parameter moves at most as fast.
      if (std::abs(b - a) < tolerance) break;
    }
    if (!best) return std::nullopt;
    return std::make_pair(best_sigma, *best);
  }

  // Hopf events on [a, b] (arclength from the current point), from the
  // spectra at both ends, appended to `events`. Returns false when the ends
  // cannot tell (the events are then incomplete): a pair that is complex at one end only and whose
  // real part has the other sign at the other end formed or split within the interval, perhaps
  // after crossing the axis as a pair (next to a fold, say); the caller then looks at the halves.
  bool HopfEvents(const PointData& pa, double a, const PointData& pb, double b,
                  std::vector<Event>* events) const {
    const double h = b - a;
    const std::vector<int> match = Match(pa, pb, h);
    const double tol0 = FrequencyTolerance(pa), tol1 = FrequencyTolerance(pb);
    bool resolved = true;
    for (int k = 0; k < n; ++k) {
      const int j = match[k];
      if (j < 0) continue;
      const auto l0 = pa.spectrum.eigenvalues[k];
      const auto l1 = pb.spectrum.eigenvalues[j];
      const bool complex0 = std::abs(l0.imag()) > tol0, complex1 = std::abs(l1.imag()) > tol1;
      if (complex0 != complex1 && (l0.real() > 0) != (l1.real() > 0)) resolved = false;
    }
    for (int k = 0; k < n; ++k) {
      const int j = match[k];
      if (j < 0) continue;
      // Each pair once, by its upper member at a. Right after a pair forms
      // its eigenvalues move fast (like a square root), and the matching may
      // give the conjugate at b: it is the same pair.
      const auto l0 = pa.spectrum.eigenvalues[k];
      const auto l1 = std::conj(pb.spectrum.eigenvalues[j]).imag() > 0
                          ? std::conj(pb.spectrum.eigenvalues[j])
                          : pb.spectrum.eigenvalues[j];
      if (!(l0.imag() > tol0 && l1.imag() > tol1)) continue;
      const double v0 = l0.real(), v1 = l1.real();
      if ((v0 > 0) != (v1 > 0)) {
        events->push_back({PointType::kHopf, a, b, v0, v1, l0, l1});
        continue;
      }
      // Same sign at both ends: does the cubic Hermite interpolant of Re
      // lambda (values and exact slopes) dip across zero in between?
      const double d0 = pa.eigenvalue_rate[k].real() * h;
      const double d1 = pb.eigenvalue_rate[j].real() * h;
      // H(s) = h00 v0 + h10 d0 + h01 v1 + h11 d1 on s in [0, 1]; find the
      // extremum from H'(s) = 0 (a quadratic).
      const double qa = 6 * v0 + 3 * d0 - 6 * v1 + 3 * d1;
      const double qb = -6 * v0 - 4 * d0 + 6 * v1 - 2 * d1;
      const double qc = d0;
      std::vector<double> roots;
      if (std::abs(qa) < 1e-300) {
        if (qb != 0) roots.push_back(-qc / qb);
      } else {
        const double disc = qb * qb - 4 * qa * qc;
        if (disc >= 0) {
          roots.push_back((-qb + std::sqrt(disc)) / (2 * qa));
          roots.push_back((-qb - std::sqrt(disc)) / (2 * qa));
        }
      }
      for (double s : roots) {
        if (!(s > 0 && s < 1)) continue;
        const double s2 = s * s, s3 = s2 * s;
        const double value = (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * d0 +
                             (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * d1;
        if ((value > 0) == (v0 > 0)) continue;
        // Confirm on the branch itself before reporting two crossings.
        const double m = a + s * h;
        auto mid = PointAt(m);
        if (!mid) continue;
        std::complex<double> lm = l0 + s * (l1 - l0);
        const double vm = Psi(PointType::kHopf, *mid, &lm);
        if ((vm > 0) == (v0 > 0)) continue;
        events->push_back({PointType::kHopf, a, m, v0, vm, l0, lm});
        events->push_back({PointType::kHopf, m, b, vm, v1, lm, l1});
        break;
      }
    }
    return resolved;
  }

  // Sign changes of the test functions over the step current -> next.
  std::vector<Event> DetectEvents(const PointData& next, double h) const {
    std::vector<Event> events;
    if (options.detect_bifurcations) EventsOn(current, 0.0, next, h, 0, &events);
    return events;
  }

  // Sign changes of the test functions on [a, b] (arclength from the current
  // point). The halves are examined instead, down to 1/1024, when the ends
  // cannot tell (see HopfEvents) or when the unstable count changes by more
  // than the events found explain (one per real crossing, two per Hopf
  // point: two crossings cancelled in one test function, or eigenvalues
  // matched wrongly because they move fast right after a pair forms).
  void EventsOn(const PointData& pa, double a, const PointData& pb, double b, int depth,
                std::vector<Event>* events) const {
    constexpr int kMaxDepth = 10;
    std::vector<Event> local;
    if ((pa.t[n] > 0) != (pb.t[n] > 0))
      local.push_back({PointType::kFold, a, b, pa.t[n], pb.t[n], {}, {}});
    if ((pa.bordered_det > 0) != (pb.bordered_det > 0))
      local.push_back({PointType::kBranchPoint, a, b, pa.bordered_det, pb.bordered_det, {}, {}});
    const bool resolved = HopfEvents(pa, a, pb, b, &local);
    int explained = 0;
    for (const Event& e : local) explained += e.type == PointType::kHopf ? 2 : 1;
    const int change = std::abs(pb.spectrum.unstable_count - pa.spectrum.unstable_count);
    if ((!resolved || change > explained) && depth < kMaxDepth) {
      const double m = 0.5 * (a + b);
      if (auto mid = PointAt(m)) {
        EventsOn(pa, a, *mid, m, depth + 1, events);
        EventsOn(*mid, m, pb, b, depth + 1, events);
        return;
      }
    }
    events->insert(events->end(), local.begin(), local.end());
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
  NewtonOptions newton;
  newton.residual_tolerance = options.newton_tolerance;
  const EquilibriumResult eq = SolveEquilibrium(*s.model, start, newton);
  if (!eq.converged()) {
    throw NumericalError(fmt::format("no equilibrium at the start of the branch ({} = {}): {}",
                                     s.branch.parameter_name, mu0, eq.message));
  }
  Eigen::VectorXd y(s.n + 1);
  y.head(s.n) = eq.point.x;
  y[s.n] = mu0;
  Eigen::VectorXd reference = Eigen::VectorXd::Zero(s.n + 1);
  if (initial_tangent) {
    if (initial_tangent->size() != s.n + 1)
      throw InputError("the initial tangent must have n + 1 components");
    reference = initial_tangent->normalized();
  } else {
    reference[s.n] = options.direction;
  }
  s.current = s.Analyse(y, reference);
  if (initial_tangent) s.current.t = reference;
  s.branch.points.push_back(s.MakePoint(s.current, PointType::kStart, 0.0));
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
  PointData next = s.Analyse(*y, s.current.t);

  // Stop exactly on a parameter bound.
  bool at_bound = false;
  const double mu1 = next.y[n];
  if (mu1 > o.parameter_max || mu1 < o.parameter_min) {
    const double bound = mu1 > o.parameter_max ? o.parameter_max : o.parameter_min;
    const double f0 = s.current.y[n] - bound, f1 = mu1 - bound;
    double a = 0, b = h, fa = f0, fb = f1;
    std::optional<PointData> hit;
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
  std::vector<std::pair<double, BranchPoint>> found;
  const double s0 = branch.points.back().arclength;
  for (const Event& e : s.DetectEvents(next, h)) {
    auto located = s.Locate(e);
    if (!located) continue;
    const auto& [sigma, d] = *located;
    if (e.type == PointType::kHopf) {
      // A crossing with vanishing frequency is a real eigenvalue (LP/BP).
      std::complex<double> lambda = e.lambda_a;
      s.Psi(PointType::kHopf, d, &lambda);
      if (std::abs(lambda.imag()) <= s.FrequencyTolerance(d)) continue;
      // ... and one whose tracked pair is not on the axis there is a real
      // crossing that the tracking mistook for it.
      if (std::abs(lambda.real()) > 1e-3 * std::max(std::abs(e.psi_a), std::abs(e.psi_b))) continue;
    }
    found.emplace_back(sigma, s.MakePoint(d, e.type, s0 + (d.y - s.current.y).norm()));
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [sigma, point] : found) {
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
