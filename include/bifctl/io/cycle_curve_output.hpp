// Curves of cycle bifurcations in two parameters (cyclecurves/) as text,
// JSON and CSV.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Its origin, every `every`-th point (about 30 rows by default) and every
// codimension-two point, those points again with their multipliers, and
// how each end came about.
std::string FormatCycleCurve(const ModelInfo& info, const CycleCurve& curve,
                             const std::string& label, int every = 0);

// {"label", "kind", "origin", "parameters", "points": [...], "codim2_points":
// [...], "ends": [...]}; the orbit of each point that keeps one.
nlohmann::json ToJson(const ModelInfo& info, const CycleCurve& curve, const std::string& label);

// One row per point of every curve: curve, kind, index, codim2 type, both
// parameters, period, angle (NS), amplitudes, unstable count, multipliers.
std::string CycleCurvesToCsv(const ModelInfo& info, const std::vector<CycleCurve>& curves,
                             const std::vector<std::string>& labels);

}  // namespace bifctl
