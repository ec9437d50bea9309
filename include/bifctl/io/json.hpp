// JSON forms of the results (nlohmann::json). Complex numbers are
// {"re": ..., "im": ...}; vectors of states are objects keyed by state name.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/sensitivity.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// NaN and Inf are not JSON: they become null (the writers avoid them; this
// is the last guard).
nlohmann::json JsonNumber(double v);
nlohmann::json JsonComplex(std::complex<double> z);
nlohmann::json JsonComplexList(const Eigen::VectorXcd& v);
// {"name": value, ...} for the states or parameters.
nlohmann::json JsonByName(const std::vector<Symbol>& symbols, const Eigen::VectorXd& v);

nlohmann::json ToJson(const ModelInfo& info);
nlohmann::json ToJson(const ModelInfo& info, const EquilibriumResult& e);
nlohmann::json ToJson(const ModelInfo& info, const Branch& branch);
nlohmann::json ToJson(const ModelInfo& info, const HopfNormalForm& h);
nlohmann::json ToJson(const ModelInfo& info, const FoldNormalForm& f);
nlohmann::json ToJson(const ModelInfo& info, const BranchPointNormalForm& b);
nlohmann::json ToJson(const std::vector<HopfSensitivity>& rows);

// One CSV row per branch point: index, type, parameter, states, |x|,
// unstable count, stability, eigenvalues (re, im).
std::string BranchToCsv(const ModelInfo& info, const Branch& branch);

}  // namespace bifctl
