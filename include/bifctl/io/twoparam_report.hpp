// The two-parameter diagram of the HTML reports: every fold and Hopf curve
// in the plane of the two parameters, each stretch drawn by its kind (safe
// Hopf stretches solid, dangerous ones dashed, folds, stretches that are no
// stability boundary thin), and the codimension-two points marked with their
// coefficients on hover.
//
// Trace layout, per map (`names` prefix the legend entries: "open loop",
// "closed loop"): one line trace per stretch of every curve, in curve order,
// then one line trace per curve of cycle bifurcations (LPC, PD, NS), then
// one marker trace of the map's codimension-two points (when there are
// any).
#pragma once

#include <string>
#include <vector>

#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl {

struct TwoParameterPicture {
  std::string name;  // legend prefix ("" for one map)
  std::vector<TwoParameterCurve> curves;
  // Curves of folds of cycles, period doublings and Neimark-Sacker points
  // in the same two parameters (drawn after the fold and Hopf curves).
  std::vector<CycleCurve> cycle_curves;
};

ReportPlot TwoParameterDiagramPlot(const std::vector<TwoParameterPicture>& pictures,
                                   const std::string& id);

// One row per codimension-two point: label, type, both parameters and the
// coefficients.
ReportTable CodimTwoTable(const TwoParameterPicture& picture);

}  // namespace bifctl
