// Human-readable summaries for the terminal.
#pragma once

#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/sensitivity.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

std::string FormatModel(const Model& model);
std::string FormatEquilibrium(const ModelInfo& info, const EquilibriumResult& e);
// Every `every`-th point plus all special points and the ends (every <= 0:
// choose so that about 30 rows are shown).
std::string FormatBranch(const ModelInfo& info, const Branch& branch, int every = 0);
std::string FormatHopf(const ModelInfo& info, const HopfNormalForm& h, const std::string& label);
std::string FormatFold(const ModelInfo& info, const FoldNormalForm& f, const std::string& label);
std::string FormatBranchPoint(const ModelInfo& info, const BranchPointNormalForm& b,
                              const std::string& label);
std::string FormatSensitivity(const HopfNormalForm& h, const std::vector<HopfSensitivity>& rows);
// "a+bi" with a sensible precision.
std::string FormatComplex(std::complex<double> z, int digits = 6);

}  // namespace bifctl
