// JSON and CSV forms of periodic-orbit branches (cycle_continuation.hpp),
// in the conventions of json.hpp: complex numbers {"re", "im"}, vectors of
// states keyed by state name.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Every point with its measures and multipliers; `with_orbits` adds the
// orbit on its mesh (node times, NCOL, the states at the nodes).
nlohmann::json ToJson(const ModelInfo& info, const CycleBranch& branch, bool with_orbits = true);
nlohmann::json ToJson(const ModelInfo& info, const PeriodicOrbit& orbit);

// One row per point of every branch: branch, index, type, parameter,
// period, L2 norm, amplitude (max - min)/2, min and max of every state,
// stability, and the multipliers (re, im), for plotting amplitude against
// the parameter.
std::string CycleBranchesToCsv(const ModelInfo& info, const std::vector<CycleBranch>& branches);

}  // namespace bifctl
