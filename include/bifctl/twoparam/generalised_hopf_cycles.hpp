// From a generalised Hopf (Bautin) point of a Hopf curve, the fold of
// cycles (LPC) born there: predicted by the Bautin normal form and found by
// the cycles module, continuing the orbits of a nearby Hopf point of the
// curve in the first parameter until they turn.
//
// With rho' = rho (beta1 + l1 rho^2 + l2 rho^4) and beta1 = alpha' (mu -
// mu_c) / omega (alpha' = d Re(lambda)/d mu), the orbits fold where
// l1 + 2 l2 rho^2 = 0, at
//   mu_LPC - mu_c = omega l1^2 / (4 l2 alpha'),
// on the side of the GH point where l1 and l2 have opposite signs (Kuznetsov,
// Elements of Applied Bifurcation Theory, sec. 8.3; l1, l2 as in codim2.hpp).
#pragma once

#include <string>

#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {

struct FoldOfCyclesOptions {
  // How far from the GH point, in the second parameter, the Hopf point is
  // taken; 0: 2% of the curve's extent in the second parameter.
  double offset = 0.0;
  CycleOptions cycles;  // mesh, steps and tolerances (the range is set here)
  bool IsValid(std::string* why) const;
};

struct FoldOfCyclesNearGH {
  int hopf_index = -1;     // the curve point whose orbits were continued
  double second = 0.0;     // its value of the second parameter
  double mu_c = 0.0;       // its Hopf point in the first parameter
  double predicted = 0.0;  // mu_LPC by the normal form
  bool found = false;
  double first = 0.0;   // mu_LPC found by the cycles module
  double period = 0.0;  // of the orbit at the fold
  CycleBranch branch;   // the orbits, from the Hopf point to the fold
  std::string note;     // why it was not found
};

// `gh` is a located GH point of `curve` (with its "l2"). NumericalError when
// the curve has no Hopf point with l1 l2 < 0 beside it.
FoldOfCyclesNearGH FindFoldOfCyclesNearGeneralisedHopf(ModelPtr model,
                                                       const TwoParameterCurve& curve,
                                                       const CodimTwoPoint& gh,
                                                       const FoldOfCyclesOptions& options);

}  // namespace bifctl
