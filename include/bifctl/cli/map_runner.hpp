// The stability-boundary maps of `report --map` and `design --map`: the
// branch's parameter over its range against a second parameter over the
// range --map gives, for the open loop and, with a design, the closed loop
// beside it, with the values of the second parameter over which each keeps
// the boundary safe (twoparam/boundary_ranges.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/io/report.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/boundary_map.hpp"
#include "bifctl/twoparam/boundary_ranges.hpp"

namespace bifctl {

struct MapArgs {
  std::string spec;  // "n3=-10:5"
  int sweeps = 5;
};
// --map NAME=LOW:HIGH and --map-sweeps.
void AddMapOptions(CLI::App* cmd, MapArgs* args);

struct MapRequest {
  std::string first, second;  // parameter names (a closed loop has them too)
  double first_min = 0, first_max = 0, second_min = 0, second_max = 0;
  int sweeps = 5;
};
// std::nullopt without --map; InputError for a malformed one, a second
// parameter equal to the first, or an unknown name.
std::optional<MapRequest> ParseMapArgs(const ModelInfo& info, int first, double from, double to,
                                       const MapArgs& args);

struct LoopMap {
  std::string name;  // "open loop", "closed loop"
  ModelInfo info;
  BoundaryMap map;
  BoundaryRanges ranges;
};
// The map of `model` (its parameters found by name), from the states and
// other parameters of `start`.
LoopMap ComputeLoopMap(const std::string& name, const ModelPtr& model, const OperatingPoint& start,
                       const MapRequest& request);

// "open loop: safe for n3 in [a, b]; dangerous for n3 in [c, d]" per map.
std::string FormatLoopMaps(const MapRequest& request, const std::vector<LoopMap>& maps);
nlohmann::json ToJson(const MapRequest& request, const std::vector<LoopMap>& maps);
// The diagram with every map (open and closed loop side by side in one
// plane), the ranges, and the codimension-two points of each.
ReportSection LoopMapsSection(const MapRequest& request, const std::vector<LoopMap>& maps);

}  // namespace bifctl
