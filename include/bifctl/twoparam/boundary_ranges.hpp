// Over which values of the second parameter a stability-boundary map is safe
// or dangerous: the stretches of its Hopf curves projected on the second
// parameter and merged. For a design, "the law keeps the boundary safe for
// n3 in [a, b]" is the safe-only set of the closed loop's map.
#pragma once

#include <vector>

#include "bifctl/twoparam/boundary_map.hpp"

namespace bifctl {

struct ParameterInterval {
  double low = 0.0, high = 0.0;
};

// The values of the second parameter covered by the stretches of `kind`
// (each extended to a codimension-two point next to it, where it ends),
// merged and sorted.
std::vector<ParameterInterval> SecondParameterCover(const BoundaryMap& map, BoundaryKind kind);

// The values in `a` and in no interval of `b`; pieces of zero length are
// dropped (a safe and a dangerous stretch that meet at a GH point leave the
// safe one whole).
std::vector<ParameterInterval> Subtract(const std::vector<ParameterInterval>& a,
                                        const std::vector<ParameterInterval>& b);

struct BoundaryRanges {
  std::vector<ParameterInterval> safe, dangerous;
  // Safe and not dangerous: where every Hopf point of the map at that value
  // of the second parameter is supercritical.
  std::vector<ParameterInterval> safe_only;
};
BoundaryRanges SecondParameterRanges(const BoundaryMap& map);

}  // namespace bifctl
