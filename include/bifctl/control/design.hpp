// Bifurcation control design (the paper's Section 3, math notes "Bifurcation
// control by state feedback"): purely nonlinear feedback on chosen inputs,
// in monomials of measured states, whose closed-loop stability coefficient
// reaches a goal with the smallest gains.
//
// Closed-loop beta2 is exactly a polynomial of degree <= 2 in the gains
// (cubic gains enter linearly, quadratic ones through a, b and L1). Its
// coefficients are recovered exactly from the closed loop's normal form at
// unit gain vectors (each normal form by automatic differentiation through
// the law), and the smallest weighted-norm gains on the target are found by
// SolveMinNorm.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/control/feedback_law.hpp"
#include "bifctl/control/min_norm.hpp"
#include "bifctl/control/series.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

enum class TermKind { kLinear, kQuadratic, kCubic };
std::string ToString(TermKind t);
std::optional<TermKind> TermKindFromString(const std::string& s);

enum class DesignGoalKind { kBeta2, kAmplitude };

struct DesignGoal {
  DesignGoalKind kind = DesignGoalKind::kBeta2;
  double beta2 = 0.0;      // kBeta2: the closed-loop beta2 (or stationary coefficient)
  double amplitude = 0.0;  // kAmplitude: of the normalising state ...
  double distance = 0.0;   // ... at mu - mu_c = distance
};

struct DesignOptions {
  std::vector<std::string> inputs;    // at least one
  std::vector<std::string> measured;  // states the law may use; empty: all
  std::vector<TermKind> terms = {TermKind::kQuadratic, TermKind::kCubic};
  DesignGoal goal;
  // Weight of a gain in the norm, by gain name (K_dCn_beta3) or monomial
  // (dCn:beta^3); default 1.
  std::vector<std::pair<std::string, double>> weights;
  std::optional<double> washout;  // filter constant d > 0
  int normalise_component = 0;
  bool IsValid(std::string* why) const;
};

enum class DesignStatus { kSolved, kUnreachable };

struct HopfDesign {
  ModelPtr design_model;  // the model the law acts on (augmented with washout)
  HopfNormalForm open_loop;
  CriticalSeries series;
  FeedbackLaw law;  // with the designed gains
  QuadraticPolynomial beta2_of_gains;
  double target_beta2 = 0.0;
  double predicted_beta2 = 0.0;    // the polynomial at the gains
  double closed_loop_beta2 = 0.0;  // normal form of the closed loop at the gains
  DesignStatus status = DesignStatus::kSolved;
  std::string message;
  std::vector<int> washout_states;  // open-loop state indices filtered
  double washout_d = 0.0;
};

// `hopf_guess` is near a Hopf point of `model` in `parameter` (refined
// first). Throws InputError for invalid options, NumericalError when there
// is no Hopf point; an unreachable goal is a result with status kUnreachable
// and the reason.
HopfDesign DesignHopfControl(ModelPtr model, const OperatingPoint& hopf_guess, int parameter,
                             const DesignOptions& options);

// The gains as functions of a second parameter: the Hopf point is followed
// in `parameter` while `scheduled` takes each of `values`, and designed at
// each.
struct ScheduledDesign {
  std::string scheduled_parameter;
  std::vector<double> values;
  std::vector<HopfDesign> designs;
};
ScheduledDesign DesignHopfSchedule(ModelPtr model, const OperatingPoint& hopf_guess, int parameter,
                                   int scheduled, const std::vector<double>& values,
                                   const DesignOptions& options);

// The analogous design at a pitchfork (target beta2) or transcritical
// (target beta1) point of an equilibrium branch.
struct StationaryDesign {
  BranchPointKind kind = BranchPointKind::kPitchfork;
  double open_loop_coefficient = 0.0;
  FeedbackLaw law;
  QuadraticPolynomial coefficient_of_gains;
  double target = 0.0;
  double closed_loop_coefficient = 0.0;
  DesignStatus status = DesignStatus::kSolved;
  std::string message;
};
StationaryDesign DesignStationaryControl(ModelPtr model, const OperatingPoint& at,
                                         const DesignOptions& options);

}  // namespace bifctl
