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
  OperatingPoint guess = start;
  for (int k = 0; k < options.sweeps; ++k) {
    OperatingPoint at = guess;
    at.p[parameters.second] = box.second_min + (k + 0.5) * second_span / options.sweeps;
    at.p[parameters.first] = box.first_min;
    ContinuationOptions o = options.sweep;
    o.parameter_min = box.first_min;
    o.parameter_max = box.first_max;
    o.direction = +1;
    try {
      map.sweeps.push_back(Continue(model, at, parameters.first, o));
      guess.x = map.sweeps.back().points.front().x;
    } catch (const NumericalError& e) {
      map.notes.push_back(
          fmt::format("sweep at {} = {:.6g}: {}", second_name, at.p[parameters.second], e.what()));
      continue;
    }
    const Branch& branch = map.sweeps.back();
    for (int index : branch.special) {
      const BranchPoint& p = branch.points[index];
      if (p.type != PointType::kFold && p.type != PointType::kHopf) continue;
      if (!p.located) continue;
      const CodimOneKind kind =
          p.type == PointType::kFold ? CodimOneKind::kFold : CodimOneKind::kHopf;
      const double second = at.p[parameters.second];
      const bool known = std::any_of(map.curves.begin(), map.curves.end(), [&](const auto& c) {
        return OnCurve(c, kind, p.parameter, second, first_span, second_span);
      });
      if (known) continue;
      try {
        if (kind == CodimOneKind::kHopf) {
          const HopfNormalForm h =
              ComputeHopfNormalForm(*model, branch.At(index), parameters.first);
          map.curves.push_back(ContinueHopfCurve(model, h, parameters, box));
        } else {
          map.curves.push_back(ContinueFoldCurve(model, branch.At(index), parameters, box));
        }
      } catch (const std::exception& e) {
        map.notes.push_back(fmt::format("the {} at {} = {:.10g}, {} = {:.6g} started no curve: {}",
                                        ToString(p.type), first_name, p.parameter, second_name,
                                        second, e.what()));
      }
    }
  }
  for (const TwoParameterCurve& c : map.curves) map.stretches.push_back(Stretches(c));
  return map;
}

}  // namespace bifctl
