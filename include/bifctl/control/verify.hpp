// Verification of a design on the closed loop, analysed from scratch as any
// other model: the closed-loop model file is parsed, its equilibrium branch
// continued, its Hopf point located and its normal form computed.
#pragma once

#include <string>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/control/design.hpp"

namespace bifctl {

struct DesignVerification {
  HopfNormalForm closed_loop;    // from the closed-loop model file
  double mu_c_shift = 0.0;       // closed - open
  double beta2_error = 0.0;      // closed - target
  bool mu_c_unchanged = false;   // within 1e-8 (relative)
  bool beta2_on_target = false;  // within 1e-6 (relative)
  bool passed() const { return mu_c_unchanged && beta2_on_target; }
};

// Continues the closed loop in the design parameter over [from, to] (which
// must contain the Hopf point) and analyses the Hopf point nearest to the
// open-loop one. NumericalError when none is found.
DesignVerification VerifyDesign(const HopfDesign& design, const std::string& closed_loop_toml,
                                double from, double to);

}  // namespace bifctl
