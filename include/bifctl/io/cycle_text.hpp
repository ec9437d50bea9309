// Terminal summary of a branch of periodic orbits.
#pragma once

#include <string>

#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Every `every`-th point plus the special points and the ends (every <= 0:
// about 30 rows), then the special points with their multipliers.
// The nontrivial Floquet multipliers, "mu1, mu2, a+bi, ..." (an imaginary
// part below 1e-12 of the modulus dropped).
std::string FormatNontrivialMultipliers(const FloquetMultipliers& m);

std::string FormatCycleBranch(const ModelInfo& info, const CycleBranch& branch, int every = 0);

}  // namespace bifctl
