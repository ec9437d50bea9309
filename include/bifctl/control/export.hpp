// A designed law in the forms people use it: text and LaTeX formulas, a
// self-contained C function, and JSON with gains, monomials, units and the
// operating point.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bifctl/control/design.hpp"

namespace bifctl {

// One line per input: "dCn = -11.9*beta^3".
std::string LawText(const HopfDesign& design);
std::string LawLatex(const HopfDesign& design);
// C99 source: `void NAME_feedback(const double x[N], double u[M])` (and the
// washout filter when used), no dependencies.
std::string LawCFunction(const HopfDesign& design, const std::string& name);
nlohmann::json LawJson(const HopfDesign& design);

}  // namespace bifctl
