#include "bifctl/twoparam/boundary_ranges.hpp"

#include <algorithm>

namespace bifctl {
namespace {

std::vector<ParameterInterval> Merge(std::vector<ParameterInterval> v) {
  std::sort(v.begin(), v.end(),
            [](const ParameterInterval& a, const ParameterInterval& b) { return a.low < b.low; });
  std::vector<ParameterInterval> out;
  for (const ParameterInterval& i : v) {
    if (!out.empty() && i.low <= out.back().high) {
      out.back().high = std::max(out.back().high, i.high);
    } else {
      out.push_back(i);
    }
  }
  return out;
}

bool IsCodimTwo(const TwoParameterCurve& curve, int index) {
  for (const CodimTwoPoint& c : curve.codim2)
    if (c.index == index) return true;
  return false;
}

}  // namespace

std::vector<ParameterInterval> SecondParameterCover(const BoundaryMap& map, BoundaryKind kind) {
  std::vector<ParameterInterval> pieces;
  for (size_t k = 0; k < map.curves.size() && k < map.stretches.size(); ++k) {
    const TwoParameterCurve& curve = map.curves[k];
    const int n = static_cast<int>(curve.points.size());
    for (const BoundaryStretch& s : map.stretches[k]) {
      if (s.kind != kind) continue;
      ParameterInterval i{s.second_min, s.second_max};
      for (int neighbour : {s.begin - 1, s.end + 1}) {
        if (neighbour < 0 || neighbour >= n || !IsCodimTwo(curve, neighbour)) continue;
        i.low = std::min(i.low, curve.points[neighbour].second);
        i.high = std::max(i.high, curve.points[neighbour].second);
      }
      pieces.push_back(i);
    }
  }
  return Merge(std::move(pieces));
}

std::vector<ParameterInterval> Subtract(const std::vector<ParameterInterval>& a,
                                        const std::vector<ParameterInterval>& b) {
  std::vector<ParameterInterval> out;
  const std::vector<ParameterInterval> holes = Merge(b);
  for (const ParameterInterval& i : Merge(a)) {
    double low = i.low;
    for (const ParameterInterval& h : holes) {
      if (h.high <= low || h.low >= i.high) continue;
      if (h.low > low) out.push_back({low, h.low});
      low = std::max(low, h.high);
    }
    if (low < i.high) out.push_back({low, i.high});
  }
  return out;
}

BoundaryRanges SecondParameterRanges(const BoundaryMap& map) {
  BoundaryRanges r;
  r.safe = SecondParameterCover(map, BoundaryKind::kSafe);
  r.dangerous = SecondParameterCover(map, BoundaryKind::kDangerous);
  r.safe_only = Subtract(r.safe, r.dangerous);
  return r;
}

}  // namespace bifctl
