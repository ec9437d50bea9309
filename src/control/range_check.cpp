#include "bifctl/control/range_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace bifctl {

std::string ToString(RangeCheckEnd end) {
  switch (end) {
    case RangeCheckEnd::kWholeRange:
      return "whole_range";
    case RangeCheckEnd::kUnstableOrbit:
      return "unstable_orbit";
    case RangeCheckEnd::kCycleBifurcation:
      return "cycle_bifurcation";
    case RangeCheckEnd::kAmplitudeBound:
      return "amplitude_bound";
    case RangeCheckEnd::kEquilibriumBifurcation:
      return "equilibrium_bifurcation";
    case RangeCheckEnd::kUnsettled:
      return "unsettled";
  }
  return "";
}

namespace {

// What a bifurcation of cycles is, and what it means for the orbits.
std::pair<std::string, std::string> CycleBifurcationName(CyclePointType type) {
  switch (type) {
    case CyclePointType::kFold:
      return {"a fold of cycles (LPC)", "the orbits turn back unstable"};
    case CyclePointType::kPeriodDoubling:
      return {"a period doubling (PD)", "the orbits lose stability to orbits of twice the period"};
    case CyclePointType::kNeimarkSacker:
      return {"a torus bifurcation (NS)", "the orbits lose stability to a torus"};
    default:
      return {"a branch point of cycles (BP)",
              "the orbits lose stability to others that branch off there"};
  }
}

bool IsCycleBifurcation(CyclePointType t) {
  return t == CyclePointType::kFold || t == CyclePointType::kPeriodDoubling ||
         t == CyclePointType::kNeimarkSacker || t == CyclePointType::kBranchPoint;
}

}  // namespace

RangeCheck CheckOrbitsOverRange(const CycleBranch& orbits, const std::vector<Branch>& equilibria,
                                double mu_c, const RangeCheckOptions& options) {
  RangeCheck c;
  c.mu_c = mu_c;
  c.verified_to = mu_c;
  const std::string& name = orbits.parameter_name;
  bool ended = false;
  for (size_t k = 0; k < orbits.points.size() && !ended; ++k) {
    const CyclePoint& p = orbits.points[k];
    const double amplitude = options.amplitude_state < static_cast<int>(p.measures.maximum.size())
                                 ? p.Amplitude(options.amplitude_state)
                                 : 0.0;
    if (IsCycleBifurcation(p.type)) {
      c.end = RangeCheckEnd::kCycleBifurcation;
      c.verified_to = p.parameter;  // the orbit there is the last one that does the job
      c.largest_amplitude = std::max(c.largest_amplitude, amplitude);
      const auto [what, meaning] = CycleBifurcationName(p.type);
      c.reason = fmt::format("{} at {} = {:.10g}: {}", what, name, p.parameter, meaning);
      ended = true;
    } else if (p.multipliers.stability == Stability::kUnstable) {
      c.end = RangeCheckEnd::kUnstableOrbit;
      c.reason = fmt::format(
          "the orbits are unstable from {} = {:.10g} on (largest multiplier modulus {:.6g})", name,
          p.parameter,
          std::abs(p.multipliers.Nontrivial().size() > 0
                       ? p.multipliers.Nontrivial().cwiseAbs().maxCoeff()
                       : 0.0));
      ended = true;
    } else if (amplitude > options.max_amplitude) {
      c.end = RangeCheckEnd::kAmplitudeBound;
      c.reason = fmt::format("the amplitude {:.6g} exceeds the bound {:.6g} at {} = {:.10g}",
                             amplitude, options.max_amplitude, name, p.parameter);
      ended = true;
    } else {
      c.verified_to = p.parameter;
      c.largest_amplitude = std::max(c.largest_amplitude, amplitude);
    }
  }
  if (!ended) {
    if (orbits.termination == CycleTermination::kParameterBound) {
      c.end = RangeCheckEnd::kWholeRange;
      c.reason = fmt::format("the orbits stay stable up to the end of the range, {} = {:.10g}",
                             name, c.verified_to);
    } else {
      c.end = RangeCheckEnd::kUnsettled;
      c.reason = fmt::format("the orbits could not be followed beyond {} = {:.10g}: {}", name,
                             c.verified_to, orbits.message);
    }
  }
  // A bifurcation of the equilibria between the Hopf point and there comes
  // first.
  const double lo = std::min(mu_c, c.verified_to), hi = std::max(mu_c, c.verified_to);
  const double slack = 1e-7 * std::max(1.0, std::abs(mu_c));
  const BranchPoint* nearest = nullptr;
  for (const Branch& b : equilibria)
    for (int index : b.special) {
      const BranchPoint& p = b.points[index];
      if (p.type == PointType::kHopf && std::abs(p.parameter - mu_c) <= slack) continue;
      if (p.parameter <= lo - slack || p.parameter >= hi + slack) continue;
      if (std::abs(p.parameter - mu_c) <= slack) continue;
      if (!nearest || std::abs(p.parameter - mu_c) < std::abs(nearest->parameter - mu_c))
        nearest = &p;
    }
  if (nearest != nullptr) {
    c.end = RangeCheckEnd::kEquilibriumBifurcation;
    c.verified_to = nearest->parameter;
    c.reason = fmt::format("the equilibria bifurcate again ({}) at {} = {:.10g}",
                           ToString(nearest->type), name, nearest->parameter);
    c.largest_amplitude = 0.0;
    for (const CyclePoint& p : orbits.points) {
      if (std::abs(p.parameter - mu_c) > std::abs(nearest->parameter - mu_c)) break;
      if (options.amplitude_state < static_cast<int>(p.measures.maximum.size()))
        c.largest_amplitude = std::max(c.largest_amplitude, p.Amplitude(options.amplitude_state));
    }
  }
  c.passed = c.end == RangeCheckEnd::kWholeRange;
  return c;
}

}  // namespace bifctl
