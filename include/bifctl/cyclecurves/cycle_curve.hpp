// Curves of folds of cycles (LPC), period doublings (PD) and Neimark-Sacker
// points (NS) in two parameters, continued by pseudo-arclength on the
// extended systems of cycle_curve_system.hpp, with the condensed
// collocation solver (full Newton), adaptive steps, mesh adaptation and the
// codimension-two points located on them, as AUTO-07p and MatCont report:
//
//   on LPC curves  LPPD  (fold-flip: a further multiplier at -1)
//                  LPNS  (fold-Neimark-Sacker: a pair on the unit circle)
//                  R1    (1:1 resonance: a further multiplier at +1)
//                  CPC   (cusp of cycles: the normal-form coefficient b of
//                        cycle_normal_forms.hpp vanishes)
//   on PD curves   R2    (1:2 resonance: a further multiplier at -1)
//                  LPPD  (a further multiplier at +1)
//                  PDNS  (a pair on the unit circle)
//                  GPD   (generalised period doubling: the normal-form
//                        coefficient c of cycle_normal_forms.hpp vanishes)
//   on NS curves   R1, R2, R3, R4 (theta = 0, pi, 2 pi / 3, pi / 2)
//                  LPNS, PDNS, NSNS (a further multiplier at +1, at -1, or a
//                  further pair on the unit circle)
//                  CH    (Chenciner: Re d of the normal form vanishes)
//
// The test functions are those of cycle_events.hpp on the nontrivial
// multipliers that remain once the critical one (LPC: nearest +1; PD:
// nearest -1; NS: the pair nearest e^(+-i theta)) is set aside, and
// sin theta, cos theta + 1/2 and cos theta for the resonances of NS curves.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/cyclecurves/cycle_curve_system.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_normal_forms.hpp"
#include "bifctl/cycles/floquet.hpp"

namespace bifctl {

struct CycleCurveOptions {
  int ntst = 0;  // 0: that of the orbit the curve starts from
  int ncol = 0;  // 0: likewise
  int adapt_every = 3;
  double initial_step = 0.01;  // in the arclength of (u, v, mu1, mu2, theta)
  double min_step = 1e-6;
  double max_step = 0.1;
  int max_steps = 300;  // each way
  double first_min = -std::numeric_limits<double>::infinity();
  double first_max = std::numeric_limits<double>::infinity();
  double second_min = -std::numeric_limits<double>::infinity();
  double second_max = std::numeric_limits<double>::infinity();
  double max_period = std::numeric_limits<double>::infinity();
  double newton_tolerance = 1e-9;
  int newton_max_iterations = 10;
  bool detect_codim2 = true;
  double locate_tolerance = 1e-7;  // fraction of the step
  double multiplier_tolerance = 1e-6;
  // Points located where the second parameter takes these values (type
  // UZ, as AUTO-07p's UZR).
  std::vector<double> second_values;
  bool IsValid(std::string* why) const;
};

enum class CycleCurveTermination {
  kRunning,
  kBound,  // left the box of the two parameters
  kMaxSteps,
  kStepTooSmall,  // the corrector failed with the minimum step
  kPeriodBound,   // the period grew beyond max_period
  kEquilibrium,   // the orbit shrank to a point (a generalised Hopf point)
  kClosed,        // came back to its first point
};
// "running", "bound", "max_steps", "step_too_small", "period_bound",
// "reached_equilibrium", "closed"
std::string ToString(CycleCurveTermination t);

enum class CycleCodimTwoType {
  kFoldFlip,                   // LPPD
  kFoldNeimarkSacker,          // LPNS
  kResonance11,                // R1
  kResonance12,                // R2
  kResonance13,                // R3
  kResonance14,                // R4
  kFlipNeimarkSacker,          // PDNS
  kDoubleNeimarkSacker,        // NSNS
  kGeneralisedPeriodDoubling,  // GPD
  kChenciner,                  // CH
  kCuspOfCycles,               // CPC
};
// "LPPD", "LPNS", "R1", "R2", "R3", "R4", "PDNS", "NSNS", "GPD", "CH", "CPC"
std::string ToString(CycleCodimTwoType t);

struct CycleCurvePoint {
  double first = 0.0, second = 0.0;
  double period = 0.0;
  double theta = 0.0;  // as in CycleCurveState
  OrbitMeasures measures;
  FloquetMultipliers multipliers;  // of the orbit u
  double arclength = 0.0;
  int step = 0;
  std::vector<double> tests;
  // On LPC curves: the normal form of the fold of cycles (nullopt where it
  // could not be computed).
  std::optional<FoldOfCyclesNormalForm> fold_of_cycles;
  // On PD curves: the normal form of the period doubling (nullopt where it
  // could not be computed).
  std::optional<PeriodDoublingNormalForm> period_doubling;
  // On NS curves: the normal form of the Neimark-Sacker point.
  std::optional<NeimarkSackerNormalForm> neimark_sacker;
  bool user_value = false;  // located at one of CycleCurveOptions::second_values
  // The orbit u: kept at the start, the ends, the codimension-two points and
  // the user values.
  std::optional<PeriodicOrbit> orbit;
};

struct CycleCodimTwoPoint {
  CycleCodimTwoType type = CycleCodimTwoType::kFoldFlip;
  int index = 0;  // into the curve's points
  bool located = true;
  std::string note;
};

struct CycleCurve {
  CycleBifurcationKind kind = CycleBifurcationKind::kFold;
  ParameterPair parameters;
  std::string first_name, second_name;
  OperatingPoint base;  // the other parameters and the inputs
  std::string origin;
  std::vector<CycleCurvePoint> points;
  std::vector<CycleCodimTwoPoint> codim2;
  // How each end came about (one entry for a closed curve).
  std::vector<std::pair<CycleCurveTermination, std::string>> ends;
  int CountOf(CycleCodimTwoType type) const;
};

// The extended system's solution at special point `index` of `branch` (an
// LPC, PD or NS point, with its orbit), with `second` the other parameter:
// the eigenfunction from the branch's Jacobian there (LPC: its null vector
// in (u, T); PD and NS: the Floquet eigenfunctions), corrected by Newton at
// the branch's value of `second`. InputError when the point is not of such
// a type or has no orbit; NumericalError when Newton fails.
CycleCurveState StartCycleCurve(const CycleCurveSystem& system, const CycleBranch& branch,
                                int index, const CycleCurveOptions& options);

// The curve through special point `index` of `branch`, both ways.
CycleCurve ContinueCycleCurve(ModelPtr model, const CycleBranch& branch, int index,
                              int second_parameter, const CycleCurveOptions& options);

}  // namespace bifctl
