// A designed law in the forms people use it: text and LaTeX formulas, a
// self-contained C function, and JSON with gains, monomials, units and the
// operating point.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bifctl/control/design.hpp"

namespace bifctl {

// What the exports say of a law: the law, the model it acts on, where it
// was designed and for which coefficient. From a Hopf design (beta2) or a
// stationary one (beta2 at a pitchfork, beta1 at a transcritical point).
struct DesignedLaw {
  const FeedbackLaw* law = nullptr;
  const ModelInfo* info = nullptr;  // the model the law acts on (washout included)
  std::vector<int> washout_states;
  double washout_d = 0.0;
  std::string point;  // "Hopf point", "pitchfork point", "transcritical point"
  std::string parameter_name;
  double mu_c = 0.0;
  Eigen::VectorXd state;  // the equilibrium there
  std::string coefficient = "beta2";
  double open_loop = 0.0, target = 0.0, closed_loop = 0.0;
};
DesignedLaw Describe(const HopfDesign& design);
DesignedLaw Describe(const StationaryDesign& design, const ModelInfo& info,
                     const std::string& parameter_name, const OperatingPoint& at);

// One line per input: "dCn = -11.9*beta^3".
std::string LawText(const DesignedLaw& law);
std::string LawLatex(const DesignedLaw& law);
std::string LawCFunction(const DesignedLaw& law, const std::string& name);
nlohmann::json LawJson(const DesignedLaw& law);

// The same for a Hopf design.
std::string LawText(const HopfDesign& design);
std::string LawLatex(const HopfDesign& design);
// C99 source: `void NAME_feedback(const double x[N], double u[M])` (and the
// washout filter when used), no dependencies.
std::string LawCFunction(const HopfDesign& design, const std::string& name);
nlohmann::json LawJson(const HopfDesign& design);

}  // namespace bifctl
