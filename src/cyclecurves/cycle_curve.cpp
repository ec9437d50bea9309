#include "bifctl/cyclecurves/cycle_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "bifctl/cycles/cycle_events.hpp"
#include "bifctl/cycles/mesh_adaptation.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(CycleCurveTermination t) {
  switch (t) {
    case CycleCurveTermination::kRunning:
      return "running";
    case CycleCurveTermination::kBound:
      return "bound";
    case CycleCurveTermination::kMaxSteps:
      return "max_steps";
    case CycleCurveTermination::kStepTooSmall:
      return "step_too_small";
    case CycleCurveTermination::kPeriodBound:
      return "period_bound";
    case CycleCurveTermination::kEquilibrium:
      return "reached_equilibrium";
    case CycleCurveTermination::kClosed:
      return "closed";
  }
  return "?";
}

std::string ToString(CycleCodimTwoType t) {
  switch (t) {
    case CycleCodimTwoType::kFoldFlip:
      return "LPPD";
    case CycleCodimTwoType::kFoldNeimarkSacker:
      return "LPNS";
    case CycleCodimTwoType::kResonance11:
      return "R1";
    case CycleCodimTwoType::kResonance12:
      return "R2";
    case CycleCodimTwoType::kResonance13:
      return "R3";
    case CycleCodimTwoType::kResonance14:
      return "R4";
    case CycleCodimTwoType::kFlipNeimarkSacker:
      return "PDNS";
    case CycleCodimTwoType::kDoubleNeimarkSacker:
      return "NSNS";
    case CycleCodimTwoType::kGeneralisedPeriodDoubling:
      return "GPD";
    case CycleCodimTwoType::kChenciner:
      return "CH";
    case CycleCodimTwoType::kCuspOfCycles:
      return "CPC";
  }
  return "?";
}

int CycleCurve::CountOf(CycleCodimTwoType type) const {
  return static_cast<int>(std::count_if(
      codim2.begin(), codim2.end(), [&](const CycleCodimTwoPoint& p) { return p.type == type; }));
}

bool CycleCurveOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string text) {
    if (why != nullptr) *why = std::move(text);
    return false;
  };
  if (ntst != 0 && (ntst < 2 || ntst > 100000)) return fail("ntst must be 0 or in [2, 100000]");
  if (ncol != 0 && (ncol < CollocationScheme::kMinColumns || ncol > CollocationScheme::kMaxColumns))
    return fail("ncol must be 0 or in [2, 7]");
  if (adapt_every < 0) return fail("adapt_every must be >= 0");
  if (!(min_step > 0) || !(initial_step >= min_step) || !(max_step >= initial_step) ||
      !std::isfinite(max_step))
    return fail("steps must satisfy 0 < min_step <= initial_step <= max_step < inf");
  if (max_steps < 1 || max_steps > 1000000) return fail("max_steps must be in [1, 1000000]");
  if (std::isnan(first_min) || std::isnan(first_max) || !(first_min < first_max) ||
      std::isnan(second_min) || std::isnan(second_max) || !(second_min < second_max))
    return fail("the box of the two parameters must have min < max");
  if (!(max_period > 0)) return fail("max_period must be positive");
  if (!(newton_tolerance > 0) || !(newton_tolerance < 1))
    return fail("newton_tolerance must be in (0, 1)");
  if (newton_max_iterations < 1 || newton_max_iterations > 100)
    return fail("newton_max_iterations must be in [1, 100]");
  if (!(locate_tolerance > 0) || !(locate_tolerance < 1))
    return fail("locate_tolerance must be in (0, 1)");
  if (!(multiplier_tolerance > 0) || !(multiplier_tolerance < 1))
    return fail("multiplier_tolerance must be in (0, 1)");
  for (double v : second_values)
    if (!std::isfinite(v)) return fail("second_values must be finite");
  return true;
}

namespace {

// Deterministic, irregular node values: a border row that no tangent is
// orthogonal to except by accident.
Eigen::MatrixXd IrregularNodes(int rows, int cols) {
  Eigen::MatrixXd r(rows, cols);
  for (int c = 0; c < cols; ++c)
    for (int q = 0; q < rows; ++q) r(q, c) = std::sin(1.7 * c + 2.9 * q + 0.3);
  return r;
}

CycleCurveState Zero(const CycleCurveState& like) {
  CycleCurveState z = like;
  z.orbit.nodes.setZero();
  z.orbit.period = 0.0;
  z.first = z.second = z.theta = 0.0;
  return z;
}

class Solver {
 public:
  Solver(const CycleCurveSystem& system, const CycleCurveOptions& options)
      : system_(system), options_(options) {}

  // Newton from *y on Dot(direction, y - reference) = ds; false when it does
  // not converge. `iterations` the count it took.
  bool Correct(CycleCurveState* y, const CycleCurveState& reference,
               const CycleCurveState& direction, double ds, int* iterations) {
    const int e = system_.scalar_count();
    Eigen::MatrixXd collocation, nodes;
    Eigen::VectorXd boundary, integrals, extra;
    const double base = system_.Dot(direction, reference);
    for (int it = 1; it <= options_.newton_max_iterations; ++it) {
      if (!system_.Residual(*y, reference, &collocation, &boundary, &integrals)) return false;
      if (!system_.Factor(*y, reference, direction, &solver_)) return false;
      Eigen::VectorXd border(e);
      border.head(e - 1) = -integrals;
      border[e - 1] = -(system_.Dot(direction, *y) - base - ds);
      if (!solver_.Solve(-collocation, -boundary, border, &nodes, &extra)) return false;
      y->orbit.nodes += nodes;
      Eigen::VectorXd scalars = system_.Scalars(*y);
      scalars += extra;
      system_.SetScalars(scalars, y);
      const double node_change =
          nodes.cwiseAbs().maxCoeff() / (1.0 + y->orbit.nodes.cwiseAbs().maxCoeff());
      const double scalar_change =
          extra.cwiseAbs().maxCoeff() / (1.0 + scalars.cwiseAbs().maxCoeff());
      if (!std::isfinite(node_change) || !std::isfinite(scalar_change)) return false;
      if (node_change < options_.newton_tolerance && scalar_change < options_.newton_tolerance) {
        *iterations = it;
        return true;
      }
    }
    return false;
  }

  // The unit tangent at y (Jacobian bordered by `orientation`), with a
  // positive product with it. nullopt when singular.
  std::optional<CycleCurveState> Tangent(const CycleCurveState& y, const CycleCurveState& reference,
                                         const CycleCurveState& orientation) {
    const int e = system_.scalar_count();
    if (!system_.Factor(y, reference, orientation, &solver_)) return std::nullopt;
    const int S = system_.stacked_dimension(), m = y.orbit.ncol, N = y.orbit.ntst();
    Eigen::VectorXd border = Eigen::VectorXd::Zero(e);
    border[e - 1] = 1.0;
    Eigen::MatrixXd nodes;
    Eigen::VectorXd extra;
    if (!solver_.Solve(Eigen::MatrixXd::Zero(m * S, N), Eigen::VectorXd::Zero(S), border, &nodes,
                       &extra))
      return std::nullopt;
    CycleCurveState t = y;
    t.orbit.nodes = nodes;
    system_.SetScalars(extra, &t);
    const double norm = std::sqrt(system_.Dot(t, t));
    if (!(norm > 0) || !std::isfinite(norm)) return std::nullopt;
    t = Combine(Zero(t), 1.0 / norm, t);
    if (system_.Dot(t, orientation) < 0) t = Combine(Zero(t), -1.0, t);
    return t;
  }

 private:
  const CycleCurveSystem& system_;
  const CycleCurveOptions& options_;
  CondensedSolver solver_;
};

// Indices (into `mu`) of the critical multipliers of a curve's kind.
std::vector<int> CriticalMultipliers(CycleBifurcationKind kind, const Eigen::VectorXcd& mu,
                                     double theta) {
  auto nearest = [&](std::complex<double> target, int skip) {
    int best = -1;
    for (int i = 0; i < mu.size(); ++i) {
      if (i == skip) continue;
      if (best < 0 || std::abs(mu[i] - target) < std::abs(mu[best] - target)) best = i;
    }
    return best;
  };
  std::vector<int> out;
  switch (kind) {
    case CycleBifurcationKind::kFold:
      out.push_back(nearest(1.0, -1));
      break;
    case CycleBifurcationKind::kPeriodDoubling:
      out.push_back(nearest(-1.0, -1));
      break;
    case CycleBifurcationKind::kNeimarkSacker: {
      const int a = nearest(std::polar(1.0, theta), -1);
      out.push_back(a);
      out.push_back(nearest(std::polar(1.0, -theta), a));
      break;
    }
  }
  out.erase(std::remove(out.begin(), out.end(), -1), out.end());
  return out;
}

Eigen::VectorXcd Remaining(const Eigen::VectorXcd& mu, const std::vector<int>& critical) {
  Eigen::VectorXcd rest(mu.size() - static_cast<int>(critical.size()));
  int k = 0;
  for (int i = 0; i < mu.size(); ++i)
    if (std::find(critical.begin(), critical.end(), i) == critical.end()) rest[k++] = mu[i];
  return rest;
}

// The codimension-two type each test function marks (a sign change of
// test 0 of an NS curve is R1 or R2, by the sign of cos theta there).
std::vector<CycleCodimTwoType> TestTypes(CycleBifurcationKind kind) {
  using T = CycleCodimTwoType;
  switch (kind) {
    case CycleBifurcationKind::kFold:
      return {T::kFoldFlip, T::kFoldNeimarkSacker, T::kResonance11, T::kCuspOfCycles};
    case CycleBifurcationKind::kPeriodDoubling:
      return {T::kResonance12, T::kFoldFlip, T::kFlipNeimarkSacker, T::kGeneralisedPeriodDoubling};
    case CycleBifurcationKind::kNeimarkSacker:
      return {T::kResonance11,       T::kResonance13,       T::kResonance14,
              T::kFoldNeimarkSacker, T::kFlipNeimarkSacker, T::kDoubleNeimarkSacker,
              T::kChenciner};
  }
  return {};
}

std::vector<double> TestValues(CycleBifurcationKind kind, const FloquetMultipliers& m, double theta,
                               const CycleCurvePoint& point) {
  const Eigen::VectorXcd mu = m.Nontrivial();
  const Eigen::VectorXcd rest = Remaining(mu, CriticalMultipliers(kind, mu, theta));
  switch (kind) {
    case CycleBifurcationKind::kFold:
      return {PeriodDoublingTest(rest), NeimarkSackerTest(rest), BranchPointTest(rest),
              point.fold_of_cycles ? point.fold_of_cycles->b : std::nan("")};
    case CycleBifurcationKind::kPeriodDoubling:
      return {PeriodDoublingTest(rest), BranchPointTest(rest), NeimarkSackerTest(rest),
              point.period_doubling ? point.period_doubling->c : std::nan("")};
    case CycleBifurcationKind::kNeimarkSacker:
      return {std::sin(theta),
              std::cos(theta) + 0.5,
              std::cos(theta),
              BranchPointTest(rest),
              PeriodDoublingTest(rest),
              NeimarkSackerTest(rest),
              point.neimark_sacker ? point.neimark_sacker->d.real() : std::nan("")};
  }
  return {};
}

// Whether test `index` is a product over pairs (NeimarkSackerTest), which
// also vanishes at neutral saddles (real mu_i mu_j = 1): its zero marks a
// point only with a pair on the unit circle among the remaining multipliers.
bool IsPairTest(CycleBifurcationKind kind, size_t index) {
  switch (kind) {
    case CycleBifurcationKind::kFold:
      return index == 1;
    case CycleBifurcationKind::kPeriodDoubling:
      return index == 2;
    case CycleBifurcationKind::kNeimarkSacker:
      return index == 5;
  }
  return false;
}

struct Accepted {
  CycleCurveState y, t;
  CycleCurvePoint point;
};

class OneWay {
 public:
  OneWay(const CycleCurveSystem& system, const CycleCurveOptions& options)
      : system_(system), options_(options), solver_(system, options) {}

  CycleCurvePoint Measure(const CycleCurveState& y, double arclength, int step) {
    const int n = system_.state_count();
    CycleCurvePoint p;
    p.first = y.first;
    p.second = y.second;
    p.period = y.orbit.period;
    p.theta = y.theta;
    p.arclength = arclength;
    p.step = step;
    const PeriodicOrbit u = OrbitPart(y, n);
    p.measures = MeasureOrbit(u);
    OperatingPoint base = system_.At(u.nodes.col(0), y);
    const ModelPtr model(ModelPtr(), &system_.model());
    const CollocationSystem orbit_system(model, base, system_.parameters().first, u.ncol);
    if (orbit_system.FactorJacobian(CycleState{u, y.first}, &orbit_solver_)) {
      const Eigen::VectorXd f0 = Rhs(system_.model(), base);
      p.multipliers =
          ComputeFloquetMultipliers(orbit_solver_.monodromy_left(), orbit_solver_.monodromy_right(),
                                    options_.multiplier_tolerance, &f0);
      try {
        if (system_.kind() == CycleBifurcationKind::kFold)
          p.fold_of_cycles = ComputeFoldOfCyclesNormalForm(system_.model(), base, u);
        if (system_.kind() == CycleBifurcationKind::kPeriodDoubling)
          p.period_doubling = ComputePeriodDoublingNormalForm(system_.model(), base, u);
        if (system_.kind() == CycleBifurcationKind::kNeimarkSacker)
          p.neimark_sacker = ComputeNeimarkSackerNormalForm(system_.model(), base, u);
      } catch (const NumericalError&) {
        // No coefficient here (e.g. at a strong resonance): the GPD or CH
        // test is undefined (NaN) at this point.
      }
      p.tests = TestValues(system_.kind(), p.multipliers, y.theta, p);
    }
    return p;
  }

  // Continue from `start` along `tangent`; the points after the start.
  void Run(const Accepted& start, CycleCurve* curve, std::vector<Accepted>* points,
           std::vector<CycleCodimTwoPoint>* events,
           std::pair<CycleCurveTermination, std::string>* end) {
    Accepted current = start;
    double ds = options_.initial_step;
    const std::vector<CycleCodimTwoType> types = TestTypes(system_.kind());
    const double size0 =
        1.0 + start.y.orbit.nodes.topRows(system_.state_count()).cwiseAbs().maxCoeff();
    for (int step = 1;; ++step) {
      if (step > options_.max_steps) {
        *end = {CycleCurveTermination::kMaxSteps,
                fmt::format("{} steps taken (max_steps)", options_.max_steps)};
        return;
      }
      CycleCurveState y;
      int iterations = 0;
      for (;;) {
        y = Combine(current.y, ds, current.t);
        if (solver_.Correct(&y, current.y, current.t, ds, &iterations)) break;
        ds *= 0.5;
        if (ds < options_.min_step) {
          *end = {CycleCurveTermination::kStepTooSmall,
                  fmt::format("the corrector failed with the minimum step at ({:.10g}, {:.10g})",
                              current.y.first, current.y.second)};
          return;
        }
      }
      std::optional<CycleCurveState> t = solver_.Tangent(y, current.y, current.t);
      if (!t) {
        *end = {CycleCurveTermination::kStepTooSmall,
                fmt::format("no tangent at ({:.10g}, {:.10g}): the Jacobian is singular", y.first,
                            y.second)};
        return;
      }
      // Through zero amplitude the collocation solution goes on as the
      // same orbits shifted by half a period (u - mean changes sign): the
      // curve has reached the equilibrium, at a generalised Hopf point for
      // a curve of folds of cycles, and would retrace itself.
      if (Deviation(y, current.y) < 0) {
        *end = {CycleCurveTermination::kEquilibrium,
                fmt::format("the orbits shrank to the equilibrium between ({:.10g}, {:.10g}) and "
                            "({:.10g}, {:.10g}) (amplitude {:.3g} at the last point): the curve "
                            "ends there{}",
                            current.y.first, current.y.second, y.first, y.second,
                            LargestAmplitude(current.point),
                            system_.kind() == CycleBifurcationKind::kFold
                                ? ", at a generalised Hopf point of the Hopf curve"
                                : "")};
        return;
      }
      Accepted next{y, *t, Measure(y, current.point.arclength + ds, step)};

      // Leaving the box: the crossing of the face, located.
      const double bound = BoxCrossing(next.y);
      if (bound < 0) {
        auto crossing = Locate(current, ds, [&](const CycleCurveState& s, const CycleCurvePoint&) {
          return -BoxCrossing(s);
        });
        Accepted last = crossing ? *crossing : next;
        if (last.point.tests.empty()) last.point.tests = current.point.tests;
        InsertBetween(current, last, last.point.arclength - current.point.arclength, types, points,
                      events);
        points->push_back(last);
        *end = {CycleCurveTermination::kBound,
                fmt::format("left the box of ({}, {}) at ({:.10g}, {:.10g}){}", curve->first_name,
                            curve->second_name, last.y.first, last.y.second,
                            crossing ? ""
                                     : " (the crossing of the face was not located: this last "
                                       "point lies outside the box)")};
        return;
      }
      InsertBetween(current, next, ds, types, points, events);
      points->push_back(next);
      current = next;
      if (iterations <= 3) ds = std::min(1.5 * ds, options_.max_step);

      if (options_.adapt_every > 0 && step % options_.adapt_every == 0) {
        const Eigen::VectorXd mesh = EquidistributedMesh(current.y.orbit, current.y.orbit.ntst());
        current.y = RemeshState(current.y, mesh);
        current.t = RemeshState(current.t, mesh);
      }
      if (current.y.orbit.period > options_.max_period) {
        *end = {CycleCurveTermination::kPeriodBound,
                fmt::format("the period {:.8g} exceeds max_period", current.y.orbit.period)};
        return;
      }
      if (LargestAmplitude(current.point) < 1e-6 * size0) {
        *end = {CycleCurveTermination::kEquilibrium,
                fmt::format("the orbit shrank to a point at ({:.10g}, {:.10g})", current.y.first,
                            current.y.second)};
        return;
      }
      if (step >= 4 &&
          std::hypot(current.y.first - start.y.first, current.y.second - start.y.second) <
              0.5 * ds &&
          std::abs(current.y.orbit.period - start.y.orbit.period) <
              1e-4 * (1.0 + start.y.orbit.period) &&
          SameOrbit(current.point.measures, start.point.measures)) {
        *end = {CycleCurveTermination::kClosed, "the curve came back to its first point"};
        return;
      }
    }
  }

 private:
  static double LargestAmplitude(const CycleCurvePoint& p) {
    double amplitude = 0.0;
    for (int k = 0; k < p.measures.maximum.size(); ++k)
      amplitude = std::max(amplitude, p.measures.Amplitude(k));
    return amplitude;
  }

  // int (u_a - mean u_a).(u_b - mean u_b) over the orbit rows (a, b on the
  // same mesh): negative when one is the other shifted by half a period
  // through zero amplitude.
  double Deviation(const CycleCurveState& a, const CycleCurveState& b) const {
    const int n = system_.state_count();
    PeriodicOrbit da = OrbitPart(a, n), db = OrbitPart(b, n);
    const CollocationSystem& q = system_.orbit_system();
    for (int k = 0; k < n; ++k) {
      PeriodicOrbit ra = da, rb = db;
      ra.nodes = da.nodes.row(k);
      rb.nodes = db.nodes.row(k);
      PeriodicOrbit unit = ra;
      unit.nodes.setOnes();
      da.nodes.row(k).array() -= q.InnerProduct(ra, unit);
      db.nodes.row(k).array() -= q.InnerProduct(rb, unit);
    }
    return q.InnerProduct(da, db);
  }

  // Negative when y is outside the box: the signed distance to the
  // nearest face, in the parameters' own units (positive inside).
  double BoxCrossing(const CycleCurveState& y) const {
    return std::min({y.first - options_.first_min, options_.first_max - y.first,
                     y.second - options_.second_min, options_.second_max - y.second});
  }

  // The zero of g between `from` (sigma = 0) and the step ds, by the
  // Illinois variant of regula falsi on the arclength sigma.
  template <class G>
  std::optional<Accepted> Locate(const Accepted& from, double ds, G g) {
    double a = 0.0, b = ds;
    double ga = g(from.y, from.point);
    CycleCurveState yb = Combine(from.y, ds, from.t);
    int iterations = 0;
    if (!solver_.Correct(&yb, from.y, from.t, ds, &iterations)) return std::nullopt;
    CycleCurvePoint pb = Measure(yb, from.point.arclength + ds, from.point.step + 1);
    double gb = g(yb, pb);
    if (!(ga * gb < 0)) return std::nullopt;
    Accepted best{yb, from.t, pb};
    int side = 0;
    for (int k = 0; k < 40 && std::abs(b - a) > options_.locate_tolerance * ds; ++k) {
      // The bracket is [min(a, b), max(a, b)]: after a swap a lies beyond b.
      double sigma = b - gb * (b - a) / (gb - ga);
      if (!(sigma > std::min(a, b) && sigma < std::max(a, b))) sigma = 0.5 * (a + b);
      CycleCurveState y = Combine(from.y, sigma, from.t);
      if (!solver_.Correct(&y, from.y, from.t, sigma, &iterations)) {
        sigma = 0.5 * (a + b);
        y = Combine(from.y, sigma, from.t);
        if (!solver_.Correct(&y, from.y, from.t, sigma, &iterations)) return std::nullopt;
      }
      CycleCurvePoint p = Measure(y, from.point.arclength + sigma, from.point.step + 1);
      const double gs = g(y, p);
      // A test function undefined inside the bracket (multipliers not
      // computed) locates nothing.
      if (!std::isfinite(gs)) return std::nullopt;
      best = {y, from.t, p};
      if (gs == 0.0) break;
      if (gs * gb < 0) {
        a = b, ga = gb;
        b = sigma, gb = gs;
        side = 0;
      } else {
        b = sigma, gb = gs;
        if (side == -1) ga *= 0.5;
        side = -1;
      }
    }
    std::optional<CycleCurveState> t = solver_.Tangent(best.y, from.y, from.t);
    if (t) best.t = *t;
    return best;
  }

  using Found =
      std::vector<std::pair<double, std::pair<Accepted, std::optional<CycleCodimTwoType>>>>;
  // Sign changes whose zero the corrector could not reach: marked at the
  // end of the step, not located.
  std::vector<CycleCodimTwoPoint> unlocated_;

  // The located codimension-two points and user values between two points,
  // in the order of the curve.
  void InsertBetween(const Accepted& from, const Accepted& to, double ds,
                     const std::vector<CycleCodimTwoType>& types, std::vector<Accepted>* points,
                     std::vector<CycleCodimTwoPoint>* events) {
    Found found;
    DetectEvents(from, to, ds, types, &found);
    LocateUserValues(from, to, ds, &found);
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [sigma, item] : found) {
      if (item.second)
        events->push_back({*item.second, static_cast<int>(points->size()), true, ""});
      points->push_back(item.first);
    }
    // The caller appends `to` next.
    for (CycleCodimTwoPoint& c : unlocated_) {
      c.index = static_cast<int>(points->size());
      events->push_back(c);
    }
    unlocated_.clear();
  }

  // The points where the second parameter crosses a requested value.
  void LocateUserValues(const Accepted& from, const Accepted& to, double ds, Found* found) {
    for (double v : options_.second_values) {
      if (!((from.y.second - v) * (to.y.second - v) < 0)) continue;
      auto located = Locate(
          from, ds, [&](const CycleCurveState& s, const CycleCurvePoint&) { return s.second - v; });
      if (!located) continue;
      located->point.user_value = true;
      found->push_back({located->point.arclength, {*located, std::nullopt}});
    }
  }

  // The same orbit whatever its phase: every state's range agrees (the
  // other orbits through the same parameters, e.g. after a fold of the
  // orbits, have other ranges).
  static bool SameOrbit(const OrbitMeasures& a, const OrbitMeasures& b) {
    if (a.minimum.size() != b.minimum.size()) return false;
    for (int k = 0; k < a.minimum.size(); ++k) {
      const double tolerance = 1e-4 * (1.0 + std::abs(b.minimum[k]) + std::abs(b.maximum[k]));
      if (std::abs(a.minimum[k] - b.minimum[k]) > tolerance ||
          std::abs(a.maximum[k] - b.maximum[k]) > tolerance)
        return false;
    }
    return true;
  }

  template <class NormalForm>
  static bool Degenerate(const std::optional<NormalForm>& nf) {
    return !nf || nf->degenerate();
  }

  void DetectEvents(const Accepted& from, const Accepted& to, double ds,
                    const std::vector<CycleCodimTwoType>& types, Found* found) {
    if (!options_.detect_codim2) return;
    const auto& t0 = from.point.tests;
    const auto& t1 = to.point.tests;
    if (t0.size() != types.size() || t1.size() != types.size()) return;
    for (size_t i = 0; i < types.size(); ++i) {
      if (!(t0[i] * t1[i] < 0)) continue;
      // A normal-form coefficient that is zero within rounding at both ends
      // (identically zero, as on a linear transverse dynamics) changes sign
      // by noise: no GPD, CH or CPC point.
      if (types[i] == CycleCodimTwoType::kGeneralisedPeriodDoubling &&
          Degenerate(from.point.period_doubling) && Degenerate(to.point.period_doubling))
        continue;
      if (types[i] == CycleCodimTwoType::kChenciner && Degenerate(from.point.neimark_sacker) &&
          Degenerate(to.point.neimark_sacker))
        continue;
      if (types[i] == CycleCodimTwoType::kCuspOfCycles && Degenerate(from.point.fold_of_cycles) &&
          Degenerate(to.point.fold_of_cycles))
        continue;
      auto located = Locate(from, ds, [&](const CycleCurveState&, const CycleCurvePoint& p) {
        return p.tests.size() == types.size() ? p.tests[i] : std::nan("");
      });
      if (!located) {
        CycleCodimTwoType type = types[i];
        if (system_.kind() == CycleBifurcationKind::kNeimarkSacker && i == 0)
          type = std::cos(to.y.theta) > 0 ? CycleCodimTwoType::kResonance11
                                          : CycleCodimTwoType::kResonance12;
        unlocated_.push_back(
            {type, 0, false,
             fmt::format("bracketed between ({:.8g}, {:.8g}) and ({:.8g}, {:.8g}); the corrector "
                         "failed inside the bracket (the defining system is singular there?)",
                         from.y.first, from.y.second, to.y.first, to.y.second)});
        continue;
      }
      // A sign change through a pole is no zero (c of the PD normal form at a
      // 1:2 resonance, where v* becomes orthogonal to v).
      const double g_located =
          located->point.tests.size() == types.size() ? located->point.tests[i] : std::nan("");
      if (!(std::abs(g_located) <= 1e-6 * (std::abs(t0[i]) + std::abs(t1[i])))) continue;
      CycleCodimTwoType type = types[i];
      if (system_.kind() == CycleBifurcationKind::kNeimarkSacker && i == 0)
        type = std::cos(located->y.theta) > 0 ? CycleCodimTwoType::kResonance11
                                              : CycleCodimTwoType::kResonance12;
      if (IsPairTest(system_.kind(), i)) {
        const Eigen::VectorXcd mu = located->point.multipliers.Nontrivial();
        const Eigen::VectorXcd rest =
            Remaining(mu, CriticalMultipliers(system_.kind(), mu, located->y.theta));
        bool pair = false;
        for (int k = 0; k < rest.size(); ++k)
          pair = pair || (rest[k].imag() > 1e-6 && std::abs(std::abs(rest[k]) - 1.0) < 1e-4);
        if (!pair) continue;  // a neutral saddle, not a bifurcation
      }
      found->push_back({located->point.arclength, {*located, type}});
    }
  }

  const CycleCurveSystem& system_;
  const CycleCurveOptions& options_;
  Solver solver_;
  CondensedSolver orbit_solver_;
};

}  // namespace

CycleCurveState StartCycleCurve(const CycleCurveSystem& system, const CycleBranch& branch,
                                int index, const CycleCurveOptions& options) {
  if (index < 0 || index >= static_cast<int>(branch.points.size()))
    throw InputError("the point the cycle-bifurcation curve starts from is out of range");
  const CyclePoint& point = branch.points[index];
  const CycleBifurcationKind kind = system.kind();
  const CyclePointType expected = kind == CycleBifurcationKind::kFold ? CyclePointType::kFold
                                  : kind == CycleBifurcationKind::kPeriodDoubling
                                      ? CyclePointType::kPeriodDoubling
                                      : CyclePointType::kNeimarkSacker;
  if (point.type != expected)
    throw InputError(
        fmt::format("point {} of the branch is not a {} point", index + 1, ToString(kind)));
  if (point.orbit.nodes.size() == 0)
    throw InputError("the point the curve starts from has no orbit");
  const int n = system.state_count();
  PeriodicOrbit u = point.orbit;
  const int ncol = options.ncol > 0 ? options.ncol : u.ncol;
  if (ncol != u.ncol) u = Remesh(u, u.mesh, ncol);
  if (options.ntst > 0 && options.ntst != u.ntst())
    u = Remesh(u, EquidistributedMesh(u, options.ntst));

  CycleCurveState y;
  y.first = point.parameter;
  y.second = branch.base.p[system.parameters().second];
  const OperatingPoint base = system.At(u.nodes.col(0), y);
  const ModelPtr model(ModelPtr(), &system.model());
  const CollocationSystem orbit_system(model, base, system.parameters().first, ncol);
  CondensedSolver solver;
  if (!orbit_system.FactorJacobian(CycleState{u, point.parameter}, &solver))
    throw NumericalError("the Jacobian of the orbit problem is singular at the starting point");
  const int rows = system.stacked_dimension();
  y.orbit = u;
  y.orbit.nodes = Eigen::MatrixXd::Zero(rows, u.node_count());
  y.orbit.nodes.topRows(n) = u.nodes;

  const Eigen::MatrixXd E = solver.monodromy_left(), F = solver.monodromy_right();
  const Eigen::VectorXd f0 = Rhs(system.model(), base);
  const FloquetMultipliers m = ComputeFloquetMultipliers(E, F, options.multiplier_tolerance, &f0);
  const Eigen::VectorXcd mu = m.Nontrivial();
  switch (kind) {
    case CycleBifurcationKind::kFold: {
      // The tangent of the branch through the bordered system of the orbit
      // problem (unknowns u, T, mu; last row irregular): at the fold its mu
      // component vanishes and (u, T) is the null vector of [L_u L_T;
      // phase]. Off a fold by the location's accuracy, Newton on the
      // extended system corrects it.
      std::vector<Eigen::MatrixXd> borders = {orbit_system.PhaseRow(u),
                                              IrregularNodes(n, u.node_count())};
      Eigen::MatrixXd extra = Eigen::MatrixXd::Zero(2, 2);
      extra(1, 0) = 1.0;
      if (!solver.SetBorders(borders, extra))
        throw NumericalError("the bordered Jacobian at the fold of cycles is singular");
      Eigen::MatrixXd nodes;
      Eigen::VectorXd scalars, last = Eigen::VectorXd::Zero(2);
      last[1] = 1.0;
      if (!solver.Solve(Eigen::MatrixXd::Zero(ncol * n, u.ntst()), Eigen::VectorXd::Zero(n), last,
                        &nodes, &scalars))
        throw NumericalError("no null vector at the fold of cycles");
      PeriodicOrbit v = u;
      v.nodes = nodes;
      const double norm = std::sqrt(orbit_system.InnerProduct(v, v) + scalars[0] * scalars[0]);
      y.orbit.nodes.bottomRows(n) = nodes / norm;
      y.theta = scalars[0] / norm;
      break;
    }
    case CycleBifurcationKind::kPeriodDoubling: {
      int best = -1;
      for (int i = 0; i < mu.size(); ++i)
        if (best < 0 || std::abs(mu[i] + 1.0) < std::abs(mu[best] + 1.0)) best = i;
      if (best < 0 || std::abs(mu[best] + 1.0) > 1e-2)
        throw NumericalError("no Floquet multiplier near -1 at the starting point");
      const double multiplier = mu[best].real();
      const Eigen::VectorXd x0 = FloquetVector(E, F, multiplier);
      PeriodicOrbit v = u;
      v.nodes = solver.HomogeneousSolution(x0, multiplier * x0);
      const double norm = std::sqrt(orbit_system.InnerProduct(v, v));
      y.orbit.nodes.bottomRows(n) = v.nodes / norm;
      break;
    }
    case CycleBifurcationKind::kNeimarkSacker: {
      int best = -1;
      for (int i = 0; i < mu.size(); ++i) {
        if (mu[i].imag() <= 0) continue;
        if (best < 0 || std::abs(std::abs(mu[i]) - 1.0) < std::abs(std::abs(mu[best]) - 1.0))
          best = i;
      }
      if (best < 0 || std::abs(std::abs(mu[best]) - 1.0) > 1e-2)
        throw NumericalError(
            "no complex Floquet multiplier on the unit circle at the starting point");
      const std::complex<double> multiplier = mu[best] / std::abs(mu[best]);
      // (E + mu F) x = 0: the null vector of the complex matrix.
      const Eigen::MatrixXcd pencil =
          E.cast<std::complex<double>>() + multiplier * F.cast<std::complex<double>>();
      Eigen::JacobiSVD<Eigen::MatrixXcd> svd(pencil, Eigen::ComputeFullV);
      const Eigen::VectorXcd x0 = svd.matrixV().col(pencil.cols() - 1);
      const Eigen::VectorXcd x1 = multiplier * x0;
      PeriodicOrbit re = u, im = u;
      re.nodes = solver.HomogeneousSolution(x0.real(), x1.real());
      im.nodes = solver.HomogeneousSolution(x0.imag(), x1.imag());
      const double norm =
          std::sqrt(orbit_system.InnerProduct(re, re) + orbit_system.InnerProduct(im, im));
      y.orbit.nodes.middleRows(n, n) = re.nodes / norm;
      y.orbit.nodes.bottomRows(n) = im.nodes / norm;
      y.theta = std::arg(multiplier);
      break;
    }
  }
  // Newton at the branch's value of the second parameter.
  Solver corrector(system, options);
  CycleCurveState along = Zero(y);
  along.second = 1.0;
  int iterations = 0;
  CycleCurveState corrected = y;
  if (!corrector.Correct(&corrected, y, along, 0.0, &iterations))
    throw NumericalError(
        fmt::format("the {} system did not converge at the starting point", ToString(kind)));
  return corrected;
}

CycleCurve ContinueCycleCurve(ModelPtr model, const CycleBranch& branch, int index,
                              int second_parameter, const CycleCurveOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("cycle-curve options: " + why);
  if (index < 0 || index >= static_cast<int>(branch.points.size()))
    throw InputError("the point the cycle-bifurcation curve starts from is out of range");
  const CyclePointType type = branch.points[index].type;
  const CycleBifurcationKind kind = type == CyclePointType::kFold ? CycleBifurcationKind::kFold
                                    : type == CyclePointType::kPeriodDoubling
                                        ? CycleBifurcationKind::kPeriodDoubling
                                        : CycleBifurcationKind::kNeimarkSacker;
  if (type != CyclePointType::kFold && type != CyclePointType::kPeriodDoubling &&
      type != CyclePointType::kNeimarkSacker)
    throw InputError(fmt::format("point {} of the branch is {}: a curve starts from LPC, PD or NS",
                                 index + 1, ToString(type).empty() ? "regular" : ToString(type)));
  const ParameterPair pair{branch.parameter, second_parameter};
  const int ncol = options.ncol > 0 ? options.ncol : branch.points[index].orbit.ncol;
  CycleCurveSystem system(model, branch.base, pair, kind, ncol);
  const CycleCurveState start = StartCycleCurve(system, branch, index, options);

  CycleCurve curve;
  curve.kind = kind;
  curve.parameters = pair;
  curve.first_name = model->info().parameters[pair.first].name;
  curve.second_name = model->info().parameters[pair.second].name;
  curve.base = branch.base;
  curve.origin = fmt::format("{} at {} = {:.10g}, {} = {:.10g} (period {:.8g})", ToString(kind),
                             curve.first_name, start.first, curve.second_name, start.second,
                             start.orbit.period);

  OneWay way(system, options);
  Solver solver(system, options);
  CycleCurveState along = Zero(start);
  along.second = 1.0;
  std::optional<CycleCurveState> t0 = solver.Tangent(start, start, along);
  if (!t0) {
    along.second = 0.0;
    along.first = 1.0;
    t0 = solver.Tangent(start, start, along);
  }
  if (!t0) throw NumericalError("no tangent to the curve at its starting point");
  Accepted first{start, *t0, way.Measure(start, 0.0, 0)};
  first.point.orbit = OrbitPart(start, system.state_count());

  // Forward, then backward; the backward points reversed in front.
  std::vector<Accepted> forward, backward;
  std::vector<CycleCodimTwoPoint> forward_events, backward_events;
  std::pair<CycleCurveTermination, std::string> forward_end, backward_end;
  way.Run(first, &curve, &forward, &forward_events, &forward_end);
  if (forward_end.first != CycleCurveTermination::kClosed) {
    Accepted reversed = first;
    reversed.t = Combine(Zero(first.t), -1.0, first.t);
    OneWay back(system, options);
    back.Run(reversed, &curve, &backward, &backward_events, &backward_end);
  }
  const int nb = static_cast<int>(backward.size());
  auto keep = [&](Accepted& a, bool orbit) {
    if (orbit) a.point.orbit = OrbitPart(a.y, system.state_count());
    return a.point;
  };
  std::vector<bool> special_backward(nb, false), special_forward(forward.size(), false);
  for (auto& e : backward_events) special_backward[e.index] = true;
  for (auto& e : forward_events) special_forward[e.index] = true;
  for (int k = 0; k < nb; ++k)
    special_backward[k] = special_backward[k] || backward[k].point.user_value;
  for (size_t k = 0; k < forward.size(); ++k)
    special_forward[k] = special_forward[k] || forward[k].point.user_value;
  for (int k = nb - 1; k >= 0; --k) {
    CycleCurvePoint p = keep(backward[k], special_backward[k] || k == nb - 1);
    p.arclength = -p.arclength;
    curve.points.push_back(std::move(p));
  }
  curve.points.push_back(first.point);
  for (size_t k = 0; k < forward.size(); ++k)
    curve.points.push_back(keep(forward[k], special_forward[k] || k + 1 == forward.size()));
  for (CycleCodimTwoPoint e : backward_events) {
    e.index = nb - 1 - e.index;
    curve.codim2.push_back(e);
  }
  for (CycleCodimTwoPoint e : forward_events) {
    e.index = nb + 1 + e.index;
    curve.codim2.push_back(e);
  }
  std::stable_sort(curve.codim2.begin(), curve.codim2.end(),
                   [](const auto& a, const auto& b) { return a.index < b.index; });
  if (nb > 0 || backward_end.first != CycleCurveTermination::kRunning)
    curve.ends.push_back(backward_end);
  curve.ends.push_back(forward_end);
  return curve;
}

}  // namespace bifctl
