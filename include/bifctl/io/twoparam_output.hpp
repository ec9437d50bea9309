// Two-parameter curves and stability-boundary maps as text, JSON and CSV.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/boundary_map.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {

// A curve: its origin, every `every`-th point (about 30 rows by default) and
// every codimension-two point, its codimension-two points with their
// coefficients, its safe and dangerous stretches, and how it ended.
std::string FormatTwoParameterCurve(const ModelInfo& info, const TwoParameterCurve& curve,
                                    const std::string& label, int every = 0);

// Labels: "HB curve 1", "LP curve 2", and codimension-two points "GH1", "BT1"
// numbered over all curves in order.
nlohmann::json ToJson(const ModelInfo& info, const TwoParameterCurve& curve,
                      const std::string& label);
nlohmann::json ToJson(const BoundaryStretch& stretch, const TwoParameterCurve& curve);

// One row per point of every curve: curve, kind, both parameters, the
// states, kappa (Hopf) and omega, beta2, l1, criticality, the fold's l Q0(r,r),
// the unstable count, and the codimension-two type at located points.
std::string TwoParameterCurvesToCsv(const ModelInfo& info,
                                    const std::vector<TwoParameterCurve>& curves,
                                    const std::vector<std::string>& labels);

}  // namespace bifctl
