// Whether a feedback law does its job over a whole parameter range, not
// only at the critical point: along the branch of orbits born at the Hopf
// point (cycle_continuation.hpp), from the Hopf point towards the end of
// the range on the orbits' side, the first place where
//   * the orbits are no longer stable (a multiplier outside the unit circle),
//   * a bifurcation of cycles is met (LPC, PD, NS, BP),
//   * the amplitude of a chosen state exceeds a bound, or
//   * the equilibria bifurcate again (an LP, BP or another HB on any of the
//     equilibrium branches, between the Hopf point and there).
// Where none is met before the end of the range, the check passes; where
// the orbits cannot be followed to the end, it does not (it is unsettled).
// Used on the closed loop of a design and, for comparison, on the open loop.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"

namespace bifctl {

struct RangeCheckOptions {
  // Bound on the amplitude (max - min) / 2 of state `amplitude_state`.
  double max_amplitude = std::numeric_limits<double>::infinity();
  int amplitude_state = 0;
};

enum class RangeCheckEnd {
  kWholeRange,              // the orbits reached the end of the range, stable and small
  kUnstableOrbit,           // a multiplier left the unit circle
  kCycleBifurcation,        // LPC, PD, NS or BP of cycles
  kAmplitudeBound,          // the amplitude exceeded RangeCheckOptions::max_amplitude
  kEquilibriumBifurcation,  // LP, BP or another HB of the equilibria
  kUnsettled,               // the orbit branch stopped before the end of the range
};
// "whole_range", "unstable_orbit", "cycle_bifurcation", "amplitude_bound",
// "equilibrium_bifurcation", "unsettled"
std::string ToString(RangeCheckEnd end);

struct RangeCheck {
  bool passed = false;
  double mu_c = 0.0;         // the Hopf point the orbits start from
  double verified_to = 0.0;  // the law does its job between mu_c and here
  RangeCheckEnd end = RangeCheckEnd::kUnsettled;
  std::string reason;  // in words, with the parameter value
  // Largest amplitude of the chosen state over the verified stretch.
  double largest_amplitude = 0.0;
};

// `orbits` starts at the Hopf point at `mu_c`; `equilibria` are the
// equilibrium branches over the same range.
RangeCheck CheckOrbitsOverRange(const CycleBranch& orbits, const std::vector<Branch>& equilibria,
                                double mu_c, const RangeCheckOptions& options);

}  // namespace bifctl
