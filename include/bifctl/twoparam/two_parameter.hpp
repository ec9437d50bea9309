// Curves of folds and Hopf points in two parameters, started from a point
// of a one-parameter branch and continued both ways within a box of the two
// parameters, with their codimension-two points located and their normal
// forms: the problem (a fold or Hopf point and a parameter pair), the
// options and the result are separate types; the curves are CurveProblems
// (fold_curve.hpp, hopf_curve.hpp) continued by continuation/curve.hpp.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/continuation/curve.hpp"
#include "bifctl/twoparam/codim2.hpp"
#include "bifctl/twoparam/fold_curve.hpp"

namespace bifctl {

enum class CodimOneKind { kFold, kHopf };
std::string ToString(CodimOneKind k);  // "LP", "HB"

struct TwoParameterOptions {
  // Steps and tolerances of the curve (its bounds come from the ranges).
  CurveOptions curve;
  // The box of the two parameters.
  double first_min = -std::numeric_limits<double>::infinity();
  double first_max = std::numeric_limits<double>::infinity();
  double second_min = -std::numeric_limits<double>::infinity();
  double second_max = std::numeric_limits<double>::infinity();
  bool detect_codim2 = true;
  bool IsValid(std::string* why) const;
};

// One point of a two-parameter curve.
struct CurveSample {
  OperatingPoint point;  // the equilibrium, at both parameter values
  double first = 0.0, second = 0.0;
  double arclength = 0.0;  // along the curve, from its first point
  Eigen::VectorXcd eigenvalues;
  int unstable_count = 0;
  // Hopf curves: kappa = omega^2 (negative on a stretch of neutral saddles)
  // and, where kappa > 0, the Hopf normal form with respect to the first
  // parameter (beta2, l1, the verdict); folds: the fold's coefficients.
  double kappa = 0.0;
  std::optional<HopfNormalForm> hopf;
  std::optional<FoldNormalForm> fold;
  std::string note;  // why a normal form is missing
};

struct CodimTwoPoint {
  CodimTwoType type = CodimTwoType::kBogdanovTakens;
  int index = 0;  // into the curve's points
  bool located = true;
  std::string note;
  // The normal-form coefficients (name, value), docs/two-parameter.md.
  std::vector<std::pair<std::string, double>> coefficients;
  // The test functions' values there (the one of `type` is zero).
  std::vector<double> tests;
};

struct TwoParameterCurve {
  CodimOneKind kind = CodimOneKind::kHopf;
  ParameterPair parameters;
  std::string first_name, second_name;
  std::string origin;  // where it started, in words
  std::vector<CurveSample> points;
  std::vector<CodimTwoPoint> codim2;
  // How each end of the curve came about (one entry for a closed curve).
  std::vector<std::pair<CurveTermination, std::string>> ends;
  // Sign changes of test functions that mark no point (through a pole).
  std::vector<std::string> notes;
  bool closed() const;
};

// From a fold `at` (an equilibrium with a simple zero eigenvalue).
TwoParameterCurve ContinueFoldCurve(ModelPtr model, const OperatingPoint& at,
                                    ParameterPair parameters, const TwoParameterOptions& options);
// From a Hopf point (its normal form gives the point, omega and the
// eigenvectors).
TwoParameterCurve ContinueHopfCurve(ModelPtr model, const HopfNormalForm& hopf,
                                    ParameterPair parameters, const TwoParameterOptions& options);
// The Hopf curve born at a Bogdanov-Takens point `at` of a fold curve (and
// its continuation as a curve of neutral saddles on the other side).
TwoParameterCurve ContinueHopfCurveFromBogdanovTakens(ModelPtr model, const OperatingPoint& at,
                                                      ParameterPair parameters,
                                                      const TwoParameterOptions& options);

}  // namespace bifctl
