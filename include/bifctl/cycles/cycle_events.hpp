// Special points on a branch of periodic orbits and the test functions that
// find them. Folds of cycles (LPC) are sign changes of the parameter
// component of the tangent; the other test functions work on the n - 1
// nontrivial Floquet multipliers mu_i, each factor scaled to stay bounded:
//   branch point (BP):       prod (mu_i - 1) / (1 + |mu_i|)
//   period doubling (PD):    prod (mu_i + 1) / (1 + |mu_i|)
//   Neimark-Sacker (NS):     prod_{i<j} (mu_i mu_j - 1) / (1 + |mu_i mu_j|)
// Each is real and changes sign only when a real multiplier crosses +1
// (BP, and LPC where the branch also turns), -1 (PD), or a product pair
// crosses 1 (NS: a complex pair crossing the unit circle, or a neutral saddle
// mu_i mu_j = 1 of real multipliers, which the location step rejects).
#pragma once

#include <optional>
#include <string>

#include "bifctl/cycles/floquet.hpp"

namespace bifctl {

enum class CyclePointType {
  kRegular,
  kStart,
  kEnd,
  kFold,            // LPC
  kPeriodDoubling,  // PD
  kNeimarkSacker,   // NS
  kBranchPoint,     // BP
  kUserValue,       // UZ: a requested parameter value
};
// "", "start", "end", "LPC", "PD", "NS", "BP", "UZ"
std::string ToString(CyclePointType t);
std::optional<CyclePointType> CyclePointTypeFromString(const std::string& s);

double BranchPointTest(const FloquetMultipliers& m);
double PeriodDoublingTest(const FloquetMultipliers& m);
double NeimarkSackerTest(const FloquetMultipliers& m);
// The same on a given set of multipliers (on curves of cycle bifurcations:
// those left once the curve's critical ones are set aside).
double BranchPointTest(const Eigen::VectorXcd& multipliers);
double PeriodDoublingTest(const Eigen::VectorXcd& multipliers);
double NeimarkSackerTest(const Eigen::VectorXcd& multipliers);

// True when a nontrivial complex pair lies within `tolerance` of the unit
// circle (Im mu > tolerance): a genuine Neimark-Sacker point.
bool HasUnitCirclePair(const FloquetMultipliers& m, double tolerance);

}  // namespace bifctl
