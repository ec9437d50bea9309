// The kinds of point on an equilibrium branch.
#pragma once

#include <optional>
#include <string>

namespace bifctl {

enum class PointType { kRegular, kStart, kEnd, kFold, kHopf, kBranchPoint };
// "", "start", "end", "LP", "HB", "BP"
std::string ToString(PointType t);
std::optional<PointType> PointTypeFromString(const std::string& s);

}  // namespace bifctl
