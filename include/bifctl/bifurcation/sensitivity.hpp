// How a Hopf point moves with every model parameter: d mu_c / dp exactly
// (implicit function theorem on Re lambda = 0, exact eigenvalue derivative),
// and d beta2 / dp by Richardson-extrapolated central differences of beta2,
// each beta2 itself computed exactly at a re-located Hopf point.
#pragma once

#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"

namespace bifctl {

struct HopfSensitivity {
  std::string parameter;
  double value = 0.0;
  double dmu_c = 0.0;    // d mu_c / dp
  double dbeta2 = 0.0;   // d beta2 / dp (NaN if the Hopf point is lost)
  double d2beta2 = 0.0;  // second derivative: ~0 when beta2 is affine in p
};

std::vector<HopfSensitivity> ComputeHopfSensitivities(const Model& model,
                                                      const HopfNormalForm& hopf,
                                                      const HopfOptions& options = {});

}  // namespace bifctl
