#include "bifctl/twoparam/boundary_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::kSafe:
      return "safe";
    case BoundaryKind::kDangerous:
      return "dangerous";
    case BoundaryKind::kDegenerate:
      return "degenerate";
    case BoundaryKind::kFold:
      return "fold";
    case BoundaryKind::kNotBoundary:
      return "not_a_boundary";
    case BoundaryKind::kNeutralSaddle:
      return "neutral_saddle";
  }
  return "";
}

bool BoundaryMapOptions::IsValid(std::string* why) const {
  if (sweeps < 1 || sweeps > 1000) {
    *why = fmt::format("the number of sweeps must lie in 1 .. 1000 (given {})", sweeps);
    return false;
  }
  return curves.IsValid(why);
}

namespace {

BoundaryKind KindOf(const TwoParameterCurve& curve, const CurveSample& p) {
  if (curve.kind == CodimOneKind::kFold) {
    const Eigen::VectorXcd others = OtherEigenvaluesOfFold(p.eigenvalues);
    const double zero = 1e-9 * (1.0 + p.eigenvalues.cwiseAbs().maxCoeff());
    for (int k = 0; k < others.size(); ++k)
      if (others[k].real() > zero) return BoundaryKind::kNotBoundary;
    return BoundaryKind::kFold;
  }
  if (p.kappa <= 0) return BoundaryKind::kNeutralSaddle;
  if (!p.hopf) return BoundaryKind::kDegenerate;
  if (p.hopf->other_unstable_count > 0) return BoundaryKind::kNotBoundary;
  switch (p.hopf->criticality()) {
    case HopfCriticality::kSupercritical:
      return BoundaryKind::kSafe;
    case HopfCriticality::kSubcritical:
      return BoundaryKind::kDangerous;
    case HopfCriticality::kDegenerate:
      break;
  }
  return BoundaryKind::kDegenerate;
}

// Whether (first, second) lies on `curve` (within a thousandth of the box).
bool OnCurve(const TwoParameterCurve& curve, CodimOneKind kind, double first, double second,
             double first_span, double second_span) {
  if (curve.kind != kind) return false;
  for (size_t i = 0; i + 1 < curve.points.size(); ++i) {
    const double ax = curve.points[i].first / first_span, ay = curve.points[i].second / second_span;
    const double bx = curve.points[i + 1].first / first_span,
                 by = curve.points[i + 1].second / second_span;
    const double px = first / first_span, py = second / second_span;
    const double dx = bx - ax, dy = by - ay;
    const double length2 = dx * dx + dy * dy;
    const double s =
        length2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0) : 0.0;
    if (std::hypot(ax + s * dx - px, ay + s * dy - py) < 1e-3) return true;
  }
  return curve.points.size() == 1 &&
         std::hypot((curve.points[0].first - first) / first_span,
                    (curve.points[0].second - second) / second_span) < 1e-3;
}

}  // namespace

std::vector<BoundaryStretch> Stretches(const TwoParameterCurve& curve) {
  std::vector<BoundaryStretch> out;
  for (int i = 0; i < static_cast<int>(curve.points.size()); ++i) {
    const CurveSample& p = curve.points[i];
    const BoundaryKind kind = KindOf(curve, p);
    if (out.empty() || out.back().kind != kind) {
      BoundaryStretch s;
      s.kind = kind;
      s.begin = s.end = i;
      s.first_min = s.first_max = p.first;
      s.second_min = s.second_max = p.second;
      out.push_back(s);
      continue;
    }
    BoundaryStretch& s = out.back();
    s.end = i;
    s.first_min = std::min(s.first_min, p.first);
    s.first_max = std::max(s.first_max, p.first);
    s.second_min = std::min(s.second_min, p.second);
    s.second_max = std::max(s.second_max, p.second);
  }
  return out;
}

BoundaryMap ComputeBoundaryMap(ModelPtr model, const OperatingPoint& start,
                               ParameterPair parameters, const BoundaryMapOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("stability-boundary map: " + why);
  const TwoParameterOptions& box = options.curves;
  if (!std::isfinite(box.first_min) || !std::isfinite(box.first_max) ||
      !std::isfinite(box.second_min) || !std::isfinite(box.second_max))
    throw InputError("a stability-boundary map needs finite ranges of both parameters");
  const ModelInfo& info = model->info();
  const std::string& first_name = info.parameters.at(parameters.first).name;
  const std::string& second_name = info.parameters.at(parameters.second).name;
  const double first_span = box.first_max - box.first_min;
  const double second_span = box.second_max - box.second_min;
  BoundaryMap map;
  HopfOptions hopf_options;
  hopf_options.normalise_component = options.normalise_component;
  auto known = [&](CodimOneKind kind, double first, double second) {
    return std::any_of(map.curves.begin(), map.curves.end(), [&](const TwoParameterCurve& c) {
      return OnCurve(c, kind, first, second, first_span, second_span);
    });
  };
  auto add_curve = [&](const std::string& what, auto&& compute) {
    try {
      map.curves.push_back(compute());
    } catch (const std::exception& e) {
      map.notes.push_back(fmt::format("{} started no curve: {}", what, e.what()));
    }
  };
  // Sweeps in each parameter at evenly spaced values of the other: a curve
  // along one axis is crossed by the sweeps in the other.
  for (const bool along_first : {true, false}) {
    const int swept = along_first ? parameters.first : parameters.second;
    const int held = along_first ? parameters.second : parameters.first;
    const double lo = along_first ? box.first_min : box.second_min;
    const double hi = along_first ? box.first_max : box.second_max;
    const double held_lo = along_first ? box.second_min : box.first_min;
    const double held_span = along_first ? second_span : first_span;
    OperatingPoint guess = start;
    for (int k = 0; k < options.sweeps; ++k) {
      OperatingPoint at = guess;
      at.p[held] = held_lo + (k + 0.5) * held_span / options.sweeps;
      at.p[swept] = lo;
      ContinuationOptions o = options.sweep;
      o.parameter_min = lo;
      o.parameter_max = hi;
      o.direction = +1;
      try {
        map.sweeps.push_back(Continue(model, at, swept, o));
        guess.x = map.sweeps.back().points.front().x;
      } catch (const NumericalError& e) {
        map.notes.push_back(fmt::format("sweep in {} at {} = {:.6g}: {}",
                                        info.parameters[swept].name, info.parameters[held].name,
                                        at.p[held], e.what()));
        continue;
      }
      const Branch& branch = map.sweeps.back();
      for (int index : branch.special) {
        const BranchPoint& p = branch.points[index];
        if ((p.type != PointType::kFold && p.type != PointType::kHopf) || !p.located) continue;
        const CodimOneKind kind =
            p.type == PointType::kFold ? CodimOneKind::kFold : CodimOneKind::kHopf;
        const OperatingPoint point = branch.At(index);
        const double first = point.p[parameters.first], second = point.p[parameters.second];
        if (known(kind, first, second)) continue;
        const std::string what =
            fmt::format("the {} at {} = {:.10g}, {} = {:.6g}", ToString(p.type), first_name, first,
                        second_name, second);
        add_curve(what, [&] {
          return kind == CodimOneKind::kHopf
                     ? ContinueHopfCurve(
                           model,
                           ComputeHopfNormalForm(*model, point, parameters.first, hopf_options),
                           parameters, box)
                     : ContinueFoldCurve(model, point, parameters, box);
        });
      }
    }
  }
  // At a Bogdanov-Takens point a fold curve and a Hopf curve meet: start
  // whichever is not there yet (new curves may bring new such points).
  for (size_t c = 0; c < map.curves.size() && map.curves.size() < 200; ++c) {
    for (const CodimTwoPoint& p : map.curves[c].codim2) {
      if (p.type != CodimTwoType::kBogdanovTakens || !p.located) continue;
      const CurveSample at = map.curves[c].points[p.index];
      const CodimOneKind other =
          map.curves[c].kind == CodimOneKind::kFold ? CodimOneKind::kHopf : CodimOneKind::kFold;
      if (known(other, at.first, at.second)) continue;
      const std::string what =
          fmt::format("the Bogdanov-Takens point at {} = {:.10g}, {} = {:.10g}", first_name,
                      at.first, second_name, at.second);
      add_curve(what, [&] {
        return other == CodimOneKind::kHopf
                   ? ContinueHopfCurveFromBogdanovTakens(model, at.point, parameters, box)
                   : ContinueFoldCurve(model, at.point, parameters, box);
      });
    }
  }
  for (const TwoParameterCurve& c : map.curves) map.stretches.push_back(Stretches(c));
  return map;
}

}  // namespace bifctl
