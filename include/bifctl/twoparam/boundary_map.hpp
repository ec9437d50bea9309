// The stability boundary in two parameters: every fold and Hopf curve through
// a box, found from one-parameter sweeps in each parameter at a few values of
// the other and then continued (and, at a Bogdanov-Takens point, the curve of
// the other kind started there), and each Hopf curve split into stretches
// where the loss of stability is safe (supercritical: small stable orbits) or
// dangerous (subcritical), at its generalised Hopf points. A curve that none
// of the sweeps crosses (a small closed curve between them) is missed: more
// sweeps find it.
#pragma once

#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {

enum class BoundaryKind {
  kSafe,           // a Hopf point, supercritical, the equilibrium stable on one side
  kDangerous,      // a Hopf point, subcritical, the equilibrium stable on one side
  kDegenerate,     // a Hopf point whose criticality the cubic terms cannot tell
  kFold,           // a fold with every other eigenvalue stable: the equilibrium disappears
  kNotBoundary,    // other eigenvalues unstable on both sides: not where stability is lost
  kNeutralSaddle,  // the continuation of a Hopf curve past a Bogdanov-Takens point
};
// "safe", "dangerous", "degenerate", "fold", "not_a_boundary", "neutral_saddle"
std::string ToString(BoundaryKind k);

// A stretch of consecutive points of one curve of one kind.
struct BoundaryStretch {
  BoundaryKind kind = BoundaryKind::kSafe;
  int begin = 0, end = 0;  // point indices, inclusive
  double first_min = 0, first_max = 0, second_min = 0, second_max = 0;
};
std::vector<BoundaryStretch> Stretches(const TwoParameterCurve& curve);

struct BoundaryMapOptions {
  TwoParameterOptions curves;   // the box and the curve steps
  int sweeps = 5;               // sweeps in each parameter, at evenly spaced values of the other
  ContinuationOptions sweep;    // their steps (the range is the box's)
  int normalise_component = 0;  // r_k = 1 in the Hopf eigenvectors (beta2)
  bool IsValid(std::string* why) const;
};

struct BoundaryMap {
  std::vector<TwoParameterCurve> curves;
  std::vector<std::vector<BoundaryStretch>> stretches;  // per curve
  // The one-parameter sweeps (first those in the first parameter).
  std::vector<Branch> sweeps;
  std::vector<std::string> notes;
};

// `start` holds the states' guess and the other parameters.
BoundaryMap ComputeBoundaryMap(ModelPtr model, const OperatingPoint& start,
                               ParameterPair parameters, const BoundaryMapOptions& options);

}  // namespace bifctl
