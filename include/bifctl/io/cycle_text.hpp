// Terminal summary of a branch of periodic orbits.
#pragma once

#include <string>

#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Every `every`-th point plus the special points and the ends (every <= 0:
// about 30 rows), then the special points with their multipliers.
std::string FormatCycleBranch(const ModelInfo& info, const CycleBranch& branch, int every = 0);

}  // namespace bifctl
