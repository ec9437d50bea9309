#include "bifctl/twoparam/generalised_hopf_cycles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

bool FoldOfCyclesOptions::IsValid(std::string* why) const {
  if (!std::isfinite(offset) || offset < 0) {
    if (why) *why = "the offset from the GH point must be finite and >= 0";
    return false;
  }
  return true;
}

namespace {

double Coefficient(const CodimTwoPoint& p, const std::string& name) {
  for (const auto& [key, value] : p.coefficients)
    if (key == name) return value;
  throw NumericalError(fmt::format("the GH point has no coefficient {}", name));
}

// The first point on either side of the GH point, at least `offset` from it
// in the second parameter, whose l1 has the sign opposite to l2.
int ChooseHopfPoint(const TwoParameterCurve& curve, const CodimTwoPoint& gh, double l2,
                    double offset) {
  const int n = static_cast<int>(curve.points.size());
  const double second_gh = curve.points[gh.index].second;
  for (int direction : {+1, -1}) {
    for (int k = gh.index + direction; k >= 0 && k < n; k += direction) {
      const CurveSample& s = curve.points[k];
      if (!s.hopf || s.hopf->l1 * l2 >= 0) break;  // this side has none
      if (std::abs(s.second - second_gh) >= offset) return k;
    }
  }
  return -1;
}

}  // namespace

FoldOfCyclesNearGH FindFoldOfCyclesNearGeneralisedHopf(ModelPtr model,
                                                       const TwoParameterCurve& curve,
                                                       const CodimTwoPoint& gh,
                                                       const FoldOfCyclesOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("fold of cycles: " + why);
  if (gh.type != CodimTwoType::kGeneralisedHopf || !gh.located)
    throw NumericalError("a fold of cycles starts at a located generalised Hopf point");
  const double l2 = Coefficient(gh, "l2");
  if (!(l2 != 0) || !std::isfinite(l2))
    throw NumericalError("l2 = 0 at the GH point: no fold of cycles is predicted");
  double offset = options.offset;
  if (offset == 0) {
    double low = curve.points.front().second, high = low;
    for (const CurveSample& s : curve.points) {
      low = std::min(low, s.second);
      high = std::max(high, s.second);
    }
    offset = 0.02 * (high - low);
  }
  FoldOfCyclesNearGH r;
  r.hopf_index = ChooseHopfPoint(curve, gh, l2, offset);
  if (r.hopf_index < 0)
    throw NumericalError(fmt::format(
        "no Hopf point of the curve {:.6g} or more from the GH point with l1 of the sign "
        "opposite to l2 = {:.6g}",
        offset, l2));
  const CurveSample& sample = curve.points[r.hopf_index];
  const HopfNormalForm& h = *sample.hopf;
  r.second = sample.second;
  r.mu_c = h.mu_c;
  r.predicted = h.mu_c + h.omega * h.l1 * h.l1 / (4 * l2 * h.transversality);

  // The orbits go out from the Hopf point to the fold and back: a range a
  // few times the predicted distance on both sides, stopped at the fold.
  const double distance = std::abs(r.predicted - h.mu_c);
  const double reach = std::max(10 * distance, 1e-8 * (1 + std::abs(h.mu_c)));
  CycleOptions cycles = options.cycles;
  cycles.parameter_min = h.mu_c - reach;
  cycles.parameter_max = h.mu_c + reach;
  // The radius of the orbit at the fold, rho^2 = -l1 / (2 l2), sets the
  // steps: about twenty to reach it.
  const double rho = std::sqrt(std::max(0.0, -h.l1 / (2 * l2)));
  if (rho > 0) {
    cycles.max_step = std::min(cycles.max_step, rho / 10);
    cycles.initial_step = std::min(cycles.initial_step, rho / 20);
    cycles.min_step = std::min(cycles.min_step, cycles.initial_step * 1e-3);
  }
  const CycleStart start = StartFromHopf(*model, h, cycles);
  CycleContinuation continuation(model, h.point, h.parameter, start, cycles);
  auto has_fold = [&] {
    for (int k : continuation.branch().special)
      if (continuation.branch().points[k].type == CyclePointType::kFold) return true;
    return false;
  };
  while (!continuation.done() && !has_fold()) continuation.Step();
  r.branch = continuation.TakeBranch();
  for (int k : r.branch.special) {
    const CyclePoint& p = r.branch.points[k];
    if (p.type != CyclePointType::kFold) continue;
    r.found = true;
    r.first = p.parameter;
    r.period = p.period();
    break;
  }
  if (!r.found)
    r.note = fmt::format("the orbits from the Hopf point at {} = {:.10g} found no fold: {}",
                         curve.second_name, r.second, r.branch.message);
  return r;
}

}  // namespace bifctl
