#include "bifctl/continuation/branch_events.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bifctl/continuation/eigenvalue_tracking.hpp"

namespace bifctl {

namespace {

using Complex = std::complex<double>;

// Halvings of a step when the ends cannot tell what happened in between.
constexpr int kMaxDepth = 10;

// Real parts within this many multiples of the spectrum's scale of zero are
// rounding (eigenvalues of well-conditioned problems are accurate to a few
// 1e-16 of it).
constexpr double kRounding = 1e-14;

bool Positive(double v) { return v > 0; }

// A tracked pair: its eigenvalue and rate d lambda / d sigma at sigma.
struct PairState {
  double sigma = 0.0;
  Complex lambda, rate;
  Complex Predict(double at) const { return lambda + (at - sigma) * rate; }
};

// A pair whose real part has the same sign at both ends of [a, b] but turns
// back towards zero inside it.
struct TurningCandidate {
  PairState start, end;
};

class Scanner {
 public:
  Scanner(const StepContext& context, EventScan* scan)
      : context_(context), scan_(scan), n_(static_cast<int>(context.start->y.size()) - 1) {}

  void Scan(const BranchSample& pa, double a, const BranchSample& pb, double b, int depth) {
    std::vector<BranchEvent> local;
    if (Positive(pa.t[n_]) != Positive(pb.t[n_]))
      local.push_back(Stationary(PointType::kFold, pa, a, pb, b, pa.t[n_], pb.t[n_]));
    if (Positive(pa.bordered_det) != Positive(pb.bordered_det))
      local.push_back(
          Stationary(PointType::kBranchPoint, pa, a, pb, b, pa.bordered_det, pb.bordered_det));
    std::vector<TurningCandidate> candidates;
    const bool resolved = HopfEvents(pa, a, pb, b, &local, &candidates);
    int explained = 0;
    for (const BranchEvent& e : local) explained += e.type == PointType::kHopf ? 2 : 1;
    const int change = std::abs(pb.spectrum.unstable_count - pa.spectrum.unstable_count);
    if (!resolved || change > explained) {
      if (depth < kMaxDepth) {
        const double m = 0.5 * (a + b);
        if (auto mid = context_.sample_at(m)) {
          Scan(pa, a, *mid, m, depth + 1);
          Scan(*mid, m, pb, b, depth + 1);
          return;
        }
      }
      Warn(pa, pb,
           "the eigenvalues could not be followed unambiguously (bifurcations may be missed "
           "there; a smaller --ds-max helps)");
    }
    for (const TurningCandidate& c : candidates) SearchTurningPoint(c, pa, pb, &local);
    for (BranchEvent& e : local) scan_->events.push_back(std::move(e));
  }

 private:
  BranchEvent Stationary(PointType type, const BranchSample& pa, double a, const BranchSample& pb,
                         double b, double psi_a, double psi_b) const {
    BranchEvent e;
    e.type = type;
    e.a = a;
    e.b = b;
    e.psi_a = psi_a;
    e.psi_b = psi_b;
    e.sample_a = pa;
    e.sample_b = pb;
    return e;
  }

  BranchEvent Hopf(const BranchSample& pa, const PairState& sa, const BranchSample& pb,
                   const PairState& sb) const {
    BranchEvent e;
    e.type = PointType::kHopf;
    e.a = sa.sigma;
    e.b = sb.sigma;
    e.psi_a = sa.lambda.real();
    e.psi_b = sb.lambda.real();
    e.lambda_a = sa.lambda;
    e.lambda_b = sb.lambda;
    e.rate_a = sa.rate;
    e.rate_b = sb.rate;
    e.sample_a = pa;
    e.sample_b = pb;
    return e;
  }

  // Sign changes of the real parts of the pairs followed over [a, b], and the
  // pairs whose real part turns back towards zero inside. Returns false when
  // the ends cannot tell: the matching is ambiguous, or a pair that is complex
  // at one end only changes side (it formed or split inside, perhaps after
  // crossing the axis as a pair next to a fold).
  bool HopfEvents(const BranchSample& pa, double a, const BranchSample& pb, double b,
                  std::vector<BranchEvent>* events,
                  std::vector<TurningCandidate>* candidates) const {
    const Eigen::VectorXd& step_tangent = context_.start->t;
    const Eigen::VectorXcd rate_a = SigmaRates(pa, step_tangent);
    const Eigen::VectorXcd rate_b = SigmaRates(pb, step_tangent);
    const Eigen::VectorXcd& la = pa.spectrum.eigenvalues;
    const Eigen::VectorXcd& lb = pb.spectrum.eigenvalues;
    const EigenvalueMatch match = MatchEigenvalues(la, rate_a, lb, rate_b, b - a);
    bool resolved = !match.ambiguous;
    const double tol_a = FrequencyTolerance(pa.spectrum), tol_b = FrequencyTolerance(pb.spectrum);
    const int n = static_cast<int>(la.size());
    for (int k = 0; k < n; ++k) {
      const int j = match.end_of[k];
      const bool complex_a = std::abs(la[k].imag()) > tol_a;
      const bool complex_b = std::abs(lb[j].imag()) > tol_b;
      if (complex_a != complex_b && Positive(la[k].real()) != Positive(lb[j].real()))
        resolved = false;
    }
    for (int k = 0; k < n; ++k) {
      // Each pair once, by its upper member at a. Right after a pair forms
      // its eigenvalues move fast (like a square root) and the match may be
      // the conjugate at b: the same pair.
      if (!(la[k].imag() > tol_a)) continue;
      const int j = match.end_of[k];
      PairState start{a, la[k], rate_a[k]};
      PairState end{b, lb[j], rate_b[j]};
      if (end.lambda.imag() < 0) {
        end.lambda = std::conj(end.lambda);
        end.rate = std::conj(end.rate);
      }
      if (!(end.lambda.imag() > tol_b)) continue;
      const double v0 = start.lambda.real(), v1 = end.lambda.real();
      // A pair that stays on the axis to within rounding (a conservative
      // system's) crosses nothing.
      if (std::abs(v0) <= kRounding * pa.spectrum.scale &&
          std::abs(v1) <= kRounding * pb.spectrum.scale)
        continue;
      if (Positive(v0) != Positive(v1)) {
        events->push_back(Hopf(pa, start, pb, end));
        continue;
      }
      // Moving towards zero at a and away from it at b: the real part has a
      // turning point inside. Is it near enough to zero to look?
      const double d0 = start.rate.real(), d1 = end.rate.real();
      const bool towards = Positive(v0) ? d0 < 0 : d0 > 0;
      const bool away = Positive(v1) ? d1 > 0 : d1 < 0;
      if (!towards || !away) continue;
      const double extremum = HermiteExtremum(v0, d0 * (b - a), v1, d1 * (b - a));
      if (Positive(extremum) != Positive(v0) ||
          std::abs(extremum) < 0.5 * std::min(std::abs(v0), std::abs(v1)))
        candidates->push_back({start, end});
    }
    return resolved;
  }

  // The extreme value inside [0, 1] of the cubic Hermite interpolant with
  // values v0, v1 and slopes d0, d1 (per unit of s) whose slopes have
  // opposite signs at the ends.
  static double HermiteExtremum(double v0, double d0, double v1, double d1) {
    auto value = [&](double s) {
      const double s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * d0 + (-2 * s3 + 3 * s2) * v1 +
             (s3 - s2) * d1;
    };
    // H'(s) = qa s^2 + qb s + qc changes sign on [0, 1]: bisection is exact
    // enough and has no cancellation.
    const double qa = 6 * v0 + 3 * d0 - 6 * v1 + 3 * d1;
    const double qb = -6 * v0 - 4 * d0 + 6 * v1 - 2 * d1;
    const double qc = d0;
    auto slope = [&](double s) { return (qa * s + qb) * s + qc; };
    double lo = 0.0, hi = 1.0;
    const bool rising_lo = slope(lo) > 0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((slope(mid) > 0) == rising_lo ? lo : hi) = mid;
    }
    return value(0.5 * (lo + hi));
  }

  // The pair's state at a new sample, followed from the nearer reference by
  // prediction; nullopt when the pair is real there.
  std::optional<PairState> Follow(const BranchSample& sample, double sigma, const PairState& lo,
                                  const PairState& hi) const {
    const PairState& ref = std::abs(sigma - lo.sigma) <= std::abs(sigma - hi.sigma) ? lo : hi;
    const int i = TrackPair(sample.spectrum, ref.Predict(sigma));
    if (!(sample.spectrum.eigenvalues[i].imag() > FrequencyTolerance(sample.spectrum)))
      return std::nullopt;
    const Eigen::VectorXcd rates = SigmaRates(sample, context_.start->t);
    return PairState{sigma, sample.spectrum.eigenvalues[i], rates[i]};
  }

  // Locates the turning point of the pair's real part (the zero of its exact
  // slope) on the branch and decides from the value there: two crossings,
  // a tangency within rounding, or none.
  void SearchTurningPoint(const TurningCandidate& candidate, const BranchSample& pa,
                          const BranchSample& pb, std::vector<BranchEvent>* events) const {
    const bool positive = Positive(candidate.start.lambda.real());
    PairState lo = candidate.start, hi = candidate.end;
    double slope_lo = lo.rate.real(), slope_hi = hi.rate.real();
    int side = 0;
    for (int it = 0; it < 60; ++it) {
      double c = slope_lo == slope_hi
                     ? 0.5 * (lo.sigma + hi.sigma)
                     : hi.sigma - slope_hi * (hi.sigma - lo.sigma) / (slope_hi - slope_lo);
      if (!(c > lo.sigma && c < hi.sigma)) c = 0.5 * (lo.sigma + hi.sigma);
      std::optional<BranchSample> sample = context_.sample_at(c);
      if (!sample) {
        c = 0.5 * (lo.sigma + hi.sigma);
        sample = context_.sample_at(c);
      }
      if (!sample) {
        Warn(pa, pb, "the corrector failed while looking for a turning point of a complex pair");
        return;
      }
      const std::optional<PairState> state = Follow(*sample, c, lo, hi);
      if (!state) {
        Warn(pa, pb, "a complex pair became real while its real part turned back towards zero");
        return;
      }
      const double value = state->lambda.real(), slope = state->rate.real();
      // Below rounding the sign of the real part means nothing.
      if (std::abs(value) <= kRounding * sample->spectrum.scale) {
        BranchEvent e = Hopf(*sample, *state, *sample, *state);
        e.tangency = true;
        events->push_back(std::move(e));
        return;
      }
      if (Positive(value) != positive) {
        events->push_back(Hopf(pa, candidate.start, *sample, *state));
        events->push_back(Hopf(*sample, *state, pb, candidate.end));
        return;
      }
      // How much further the real part can fall from here, with the
      // curvature the slopes of the bracket give.
      const double curvature = std::abs((slope_hi - slope_lo) / (hi.sigma - lo.sigma));
      if (curvature > 0 && slope * slope / (2 * curvature) < 0.2 * std::abs(value)) return;
      if ((slope > 0) == (slope_lo > 0)) {
        lo = *state;
        slope_lo = slope;
        if (side == -1) slope_hi *= 0.5;
        side = -1;
      } else {
        hi = *state;
        slope_hi = slope;
        if (side == +1) slope_lo *= 0.5;
        side = +1;
      }
      if (hi.sigma - lo.sigma <= 1e-15 * std::max(1.0, std::abs(candidate.end.sigma))) return;
    }
  }

  void Warn(const BranchSample& pa, const BranchSample& pb, const std::string& what) const {
    scan_->warnings.push_back(fmt::format("{} between {} = {:.10g} and {:.10g}", what,
                                          context_.parameter_name, pa.y[n_], pb.y[n_]));
  }

  const StepContext& context_;
  EventScan* scan_;
  int n_;
};

}  // namespace

Eigen::VectorXcd SigmaRates(const BranchSample& sample, const Eigen::VectorXd& step_tangent) {
  // The tangent turns little over a step; the floor only guards a reversal.
  const double dsigma_ds = std::max(1e-3, step_tangent.dot(sample.t));
  return sample.eigenvalue_rate / dsigma_ds;
}

double FrequencyTolerance(const Spectrum& spectrum) {
  double largest = 1.0;
  for (int k = 0; k < spectrum.eigenvalues.size(); ++k)
    largest = std::max(largest, std::abs(spectrum.eigenvalues[k]));
  return 1e-8 * largest;
}

int TrackPair(const Spectrum& spectrum, std::complex<double> predicted) {
  const Eigen::VectorXcd& values = spectrum.eigenvalues;
  const double min_imag = FrequencyTolerance(spectrum);
  int best = 0;
  double distance = std::numeric_limits<double>::infinity();
  // Among the complex ones first (a tracked pair must not be taken for a
  // real eigenvalue that happens to lie nearer while the pair moves fast),
  // else among the real ones (the pair has become real: the caller sees it).
  for (const double floor : {min_imag, -1.0}) {
    for (int k = 0; k < values.size(); ++k) {
      const Complex v = values[k];
      if (v.imag() < 0 || (floor > 0 && v.imag() <= floor)) continue;
      if (std::abs(v - predicted) < distance) {
        distance = std::abs(v - predicted);
        best = k;
      }
    }
    if (std::isfinite(distance)) break;
  }
  return best;
}

EventScan ScanStep(const StepContext& context, const BranchSample& end, double h) {
  EventScan scan;
  Scanner scanner(context, &scan);
  scanner.Scan(*context.start, 0.0, end, h, 0);
  return scan;
}

LocatedEvent LocateEvent(const StepContext& context, const BranchEvent& e, double tolerance) {
  LocatedEvent out;
  const int n = static_cast<int>(context.start->y.size()) - 1;
  if (e.tangency) {
    out.located = true;
    out.sigma = e.a;
    out.sample = *e.sample_a;
    out.lambda = e.lambda_a;
    return out;
  }
  double a = e.a, b = e.b, fa = e.psi_a, fb = e.psi_b;
  PairState pair_a{a, e.lambda_a, e.rate_a}, pair_b{b, e.lambda_b, e.rate_b};
  // Until an iterate exists, the end nearer to zero stands for the event.
  const bool a_better = std::abs(fa) <= std::abs(fb);
  out.sigma = a_better ? a : b;
  out.sample = a_better ? *e.sample_a : *e.sample_b;
  out.lambda = a_better ? e.lambda_a : e.lambda_b;
  int side = 0;
  for (int it = 0; it < 100; ++it) {
    double c = (fa == fb) ? 0.5 * (a + b) : b - fb * (b - a) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    std::optional<BranchSample> d = context.sample_at(c);
    if (!d) {
      c = 0.5 * (a + b);
      d = context.sample_at(c);
    }
    if (!d) {
      out.reason = fmt::format(
          "the corrector failed inside the bracket (near a singular point of the branch)");
      return out;
    }
    double fc = 0.0;
    PairState pair_c;
    switch (e.type) {
      case PointType::kFold:
        fc = d->t[n];
        break;
      case PointType::kBranchPoint:
        fc = d->bordered_det;
        break;
      case PointType::kHopf: {
        const PairState& ref = std::abs(c - a) <= std::abs(c - b) ? pair_a : pair_b;
        const int i = TrackPair(d->spectrum, ref.Predict(c));
        pair_c = {c, d->spectrum.eigenvalues[i], SigmaRates(*d, context.start->t)[i]};
        fc = pair_c.lambda.real();
        break;
      }
      default:
        break;
    }
    out.sigma = c;
    out.sample = std::move(*d);
    out.lambda = pair_c.lambda;
    if (fc == 0.0) {
      out.located = true;
      return out;
    }
    if (Positive(fc) == Positive(fa)) {
      a = c;
      fa = fc;
      pair_a = pair_c;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = fc;
      pair_b = pair_c;
      if (side == +1) fa *= 0.5;
      side = +1;
    }
    // The bracket is in arclength; the parameter moves at most as fast.
    if (std::abs(b - a) < tolerance) {
      out.located = true;
      return out;
    }
  }
  out.reason = "the bracket did not shrink to the tolerance in 100 iterations";
  return out;
}

}  // namespace bifctl
