#include "bifctl/continuation/curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(CurveTermination t) {
  switch (t) {
    case CurveTermination::kRunning:
      return "running";
    case CurveTermination::kBound:
      return "bound";
    case CurveTermination::kMaxSteps:
      return "max_steps";
    case CurveTermination::kStepTooSmall:
      return "step_too_small";
    case CurveTermination::kClosed:
      return "closed";
    case CurveTermination::kSingular:
      return "singular";
  }
  return "";
}

bool CurveOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string text) {
    *why = std::move(text);
    return false;
  };
  if (!(min_step > 0)) return fail("the minimum step must be positive");
  if (!(max_step >= min_step)) return fail("the maximum step must be at least the minimum step");
  if (!(initial_step >= min_step && initial_step <= max_step))
    return fail(fmt::format("the initial step {} must lie between the minimum {} and maximum {}",
                            initial_step, min_step, max_step));
  if (max_steps < 1) return fail("the maximum number of steps must be >= 1");
  if (!(newton_tolerance > 0)) return fail("the Newton tolerance must be > 0");
  if (newton_max_iterations < 1) return fail("the Newton iteration limit must be >= 1");
  if (!(locate_tolerance > 0)) return fail("the location tolerance must be positive");
  for (const CurveBound& b : bounds) {
    if (!(b.min < b.max))
      return fail(fmt::format("the range of {} is empty ({} .. {})", b.name, b.min, b.max));
  }
  return true;
}

std::optional<Eigen::VectorXd> CurveTangent(const Eigen::MatrixXd& jacobian,
                                            const Eigen::VectorXd& orientation) {
  const int m = static_cast<int>(jacobian.cols());
  Eigen::MatrixXd M(m, m);
  M.topRows(m - 1) = jacobian;
  M.row(m - 1) = orientation.transpose();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  e[m - 1] = 1.0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (lu.rank() < m) return std::nullopt;
  Eigen::VectorXd t = lu.solve(e);
  if (!t.allFinite() || t.norm() == 0.0) return std::nullopt;
  t.normalize();
  if (t.dot(orientation) < 0) t = -t;
  return t;
}

struct CurveContinuation::State {
  CurveProblem* problem = nullptr;
  CurveOptions options;
  CurveTestFunctions tests;
  Curve curve;
  CurvePoint current;
  Eigen::VectorXd start;
  double step = 0.0;
  int steps = 0;

  // Newton on [F(z); t0 . (z - z0) - sigma] = 0.
  std::optional<Eigen::VectorXd> Correct(const Eigen::VectorXd& guess, const Eigen::VectorXd& z0,
                                         const Eigen::VectorXd& t0, double sigma, double tolerance,
                                         int max_iterations, int* iterations) const {
    const int m = problem->unknowns();
    Eigen::VectorXd z = guess, F;
    Eigen::MatrixXd J, M(m, m);
    Eigen::VectorXd G(m);
    double previous = std::numeric_limits<double>::infinity();
    for (int it = 0; it <= max_iterations; ++it) {
      if (!problem->Evaluate(z, &F, &J) || !F.allFinite() || !J.allFinite()) return std::nullopt;
      G.head(m - 1) = F;
      G[m - 1] = t0.dot(z - z0) - sigma;
      M.topRows(m - 1) = J;
      M.row(m - 1) = t0.transpose();
      const Eigen::VectorXd dz = M.partialPivLu().solve(-G);
      if (!dz.allFinite()) return std::nullopt;
      z += dz;
      if (iterations) *iterations = it + 1;
      const double size = dz.lpNorm<Eigen::Infinity>() / std::max(1.0, z.lpNorm<Eigen::Infinity>());
      const double residual = F.lpNorm<Eigen::Infinity>();
      if (size < tolerance && residual < 1e3 * tolerance) return z;
      if (it >= 2 && residual < 1e3 * tolerance && size < 1e-6 && size >= 0.5 * previous) return z;
      previous = size;
    }
    return std::nullopt;
  }

  // The tangent and test functions at a corrected point.
  std::optional<CurvePoint> Analyse(const Eigen::VectorXd& z, const Eigen::VectorXd& orientation) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    if (!problem->Evaluate(z, &F, &J)) return std::nullopt;
    auto t = CurveTangent(J, orientation);
    if (!t) return std::nullopt;
    CurvePoint p;
    p.z = z;
    p.t = *t;
    p.step = steps;
    if (tests) p.tests = tests(z, *t);
    return p;
  }

  // The corrected point at arclength sigma from the current point, predicted
  // from `near` (at sigma_near) when given.
  std::optional<CurvePoint> PointAt(double sigma, const CurvePoint* near = nullptr,
                                    double sigma_near = 0.0) {
    Eigen::VectorXd guess = current.z + sigma * current.t;
    if (near) {
      const double along = std::max(1e-3, current.t.dot(near->t));
      guess = near->z + ((sigma - sigma_near) / along) * near->t;
    }
    auto z = Correct(guess, current.z, current.t, sigma, std::min(1e-13, options.newton_tolerance),
                     25, nullptr);
    if (!z) return std::nullopt;
    return Analyse(*z, current.t);
  }

  // The zero of test function k on [0, h] (sigma from the current point).
  CurvePoint Locate(int k, const CurvePoint& end, double h) {
    double a = 0.0, b = h, fa = current.tests[k], fb = end.tests[k];
    std::optional<CurvePoint> pa = current, pb = end;
    const double tolerance = 0.1 * options.locate_tolerance;
    int side = 0;
    std::optional<CurvePoint> last;
    for (int it = 0; it < 100; ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      const bool from_a = c - a <= b - c;
      std::optional<CurvePoint> d = PointAt(c, from_a ? &*pa : &*pb, from_a ? a : b);
      if (!d) d = PointAt(c);
      if (!d || !std::isfinite(d->tests[k])) {
        CurvePoint p = std::abs(fa) <= std::abs(fb) ? *pa : *pb;
        p.located = false;
        p.not_a_zero = d.has_value();
        p.note = fmt::format(
            "detected but not located: test function {} changes sign from {:.3g} to {:.3g} over "
            "the step, and {} inside it",
            k, current.tests[k], end.tests[k],
            d ? "the test function is not defined" : "the corrector failed");
        return p;
      }
      last = d;
      const double fc = d->tests[k];
      if (fc == 0.0) break;
      if ((fc > 0) == (fa > 0)) {
        a = c;
        fa = fc;
        pa = d;
        if (side == -1) fb *= 0.5;
        side = -1;
      } else {
        b = c;
        fb = fc;
        pb = d;
        if (side == +1) fa *= 0.5;
        side = +1;
      }
      if (b - a < tolerance) break;
    }
    last->located = b - a < tolerance || last->tests[k] == 0.0;
    if (!last->located) last->note = "the bracket did not shrink to the tolerance";
    // A zero makes the function small; a sign change through a pole (or a
    // jump) leaves it as large as at the ends.
    if (std::abs(last->tests[k]) >= std::min(std::abs(current.tests[k]), std::abs(end.tests[k]))) {
      last->not_a_zero = true;
      last->note = "the test function changes sign through a pole or a jump, not a zero";
    }
    return *last;
  }

  // The first bound that z violates, with the value of the component there.
  const CurveBound* Violated(const Eigen::VectorXd& z) const {
    for (const CurveBound& b : options.bounds)
      if (z[b.index] < b.min || z[b.index] > b.max) return &b;
    return nullptr;
  }

  void Finish(CurveTermination t, std::string message) {
    curve.termination = t;
    curve.message = std::move(message);
  }
};

CurveContinuation::CurveContinuation(CurveProblem* problem, const Eigen::VectorXd& start,
                                     const Eigen::VectorXd& direction, const CurveOptions& options,
                                     CurveTestFunctions tests)
    : state_(std::make_unique<State>()) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("curve continuation options: " + why);
  if (start.size() != problem->unknowns() || direction.size() != problem->unknowns())
    throw InputError("the start of the curve has the wrong number of unknowns");
  State& s = *state_;
  s.problem = problem;
  s.options = options;
  s.tests = std::move(tests);
  s.step = options.initial_step;
  // Corrected in the hyperplane through the start normal to the direction.
  const Eigen::VectorXd orientation = direction.normalized();
  auto z = s.Correct(start, start, orientation, 0.0, options.newton_tolerance, 25, nullptr);
  if (!z) throw NumericalError("the start of the curve does not solve its defining system");
  problem->Accept(*z);
  auto first = s.Analyse(*z, orientation);
  if (!first)
    throw NumericalError("the curve has no tangent at its start (its Jacobian is singular)");
  s.current = *first;
  s.start = *z;
  s.curve.points.push_back(s.current);
}

CurveContinuation::~CurveContinuation() = default;
CurveContinuation::CurveContinuation(CurveContinuation&&) noexcept = default;

bool CurveContinuation::done() const {
  return state_->curve.termination != CurveTermination::kRunning;
}

const Curve& CurveContinuation::curve() const { return state_->curve; }
Curve CurveContinuation::TakeCurve() { return std::move(state_->curve); }

void CurveContinuation::Step() {
  State& s = *state_;
  if (done()) return;
  const CurveOptions& o = s.options;
  if (s.steps >= o.max_steps) {
    s.Finish(CurveTermination::kMaxSteps,
             fmt::format("stopped after the maximum of {} steps", o.max_steps));
    return;
  }
  std::optional<CurvePoint> next;
  int iterations = 0;
  for (;;) {
    const Eigen::VectorXd guess = s.current.z + s.step * s.current.t;
    auto z = s.Correct(guess, s.current.z, s.current.t, s.step, o.newton_tolerance,
                       o.newton_max_iterations, &iterations);
    if (z) next = s.Analyse(*z, s.current.t);
    if (next) break;
    s.step *= 0.5;
    if (s.step < o.min_step) {
      s.Finish(CurveTermination::kStepTooSmall,
               fmt::format("the corrector failed even with the minimum step {}", o.min_step));
      return;
    }
  }
  ++s.steps;
  double h = s.step;
  // A bound crossed: the point on its face ends the curve.
  const CurveBound* bound = s.Violated(next->z);
  if (bound) {
    const double limit = next->z[bound->index] > bound->max ? bound->max : bound->min;
    double a = 0, b = h, fa = s.current.z[bound->index] - limit, fb = next->z[bound->index] - limit;
    for (int it = 0; it < 60; ++it) {
      double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
      if (!(c > a && c < b)) c = 0.5 * (a + b);
      auto hit = s.PointAt(c);
      if (!hit) break;
      next = hit;
      h = c;
      const double fc = hit->z[bound->index] - limit;
      if (std::abs(fc) < 1e-14 * std::max(1.0, std::abs(limit))) break;
      if ((fc > 0) == (fa > 0)) {
        a = c;
        fa = fc;
      } else {
        b = c;
        fb = fc;
      }
    }
  }
  // Events over the step, in arclength order.
  const double s0 = s.current.arclength;
  std::vector<std::pair<double, CurvePoint>> found;
  for (size_t k = 0; k < s.current.tests.size() && k < next->tests.size(); ++k) {
    const double f0 = s.current.tests[k], f1 = next->tests[k];
    if (!std::isfinite(f0) || !std::isfinite(f1) || (f0 > 0) == (f1 > 0)) continue;
    CurvePoint p = s.Locate(static_cast<int>(k), *next, h);
    p.event = static_cast<int>(k);
    p.arclength = s0 + (p.z - s.current.z).norm();
    const double sigma = s.current.t.dot(p.z - s.current.z);
    found.emplace_back(sigma, std::move(p));
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [sigma, p] : found) {
    s.curve.events.push_back(static_cast<int>(s.curve.points.size()));
    s.curve.points.push_back(std::move(p));
  }
  next->arclength = s0 + (next->z - s.current.z).norm();
  s.problem->Accept(next->z);
  s.curve.points.push_back(*next);
  // How near the step passed to the start.
  const Eigen::VectorXd segment = next->z - s.current.z;
  const double along = std::clamp(
      (s.start - s.current.z).dot(segment) / std::max(segment.squaredNorm(), 1e-300), 0.0, 1.0);
  const double passed = (s.current.z + along * segment - s.start).norm();
  const double covered = next->arclength;
  s.current = std::move(*next);
  if (bound) {
    s.Finish(CurveTermination::kBound,
             fmt::format("reached the end of the range of {}",
                         bound->name.empty() ? std::to_string(bound->index) : bound->name));
    return;
  }
  // Back at the start after going round: a closed curve.
  if (covered > 3 * h && passed < 0.25 * h && s.current.t.dot(s.curve.points.front().t) > 0) {
    s.Finish(CurveTermination::kClosed, "the curve closed on itself");
    return;
  }
  if (iterations <= 3) {
    s.step = std::min(o.max_step, s.step * 1.5);
  } else if (iterations >= 6) {
    s.step = std::max(o.min_step, s.step * 0.6);
  }
}

Curve ContinueCurve(CurveProblem* problem, const Eigen::VectorXd& start,
                    const Eigen::VectorXd& direction, const CurveOptions& options,
                    CurveTestFunctions tests) {
  CurveContinuation c(problem, start, direction, options, std::move(tests));
  while (!c.done()) c.Step();
  return c.TakeCurve();
}

}  // namespace bifctl
