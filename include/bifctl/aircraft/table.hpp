// Gridded tables with 1 to 4 axes (rectilinear breakpoints), evaluated on any
// model scalar type so that derivatives are exact.
//
// Interpolation, per axis (tensor product):
//   kLinear       piecewise linear; outside the breakpoints the end interval
//                 is extrapolated linearly (the F-16 book's rule). Only C0:
//                 the derivative jumps at every interior breakpoint.
//   kCubicSpline  natural cubic spline through the values, C2; outside the
//                 breakpoints linear extrapolation with the end slope (still
//                 C2, since a natural spline has zero curvature at its ends).
// Both interpolants are linear in the table values, so a tensor-product
// evaluation is a weighted sum of the values with per-axis weights.
#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/aircraft/scalar.hpp"

namespace bifctl {

enum class Interpolation { kLinear, kCubicSpline };
std::string ToString(Interpolation interpolation);  // "linear", "cubic"
std::optional<Interpolation> InterpolationFromString(const std::string& text);

struct TableAxis {
  std::string name;                 // e.g. "alpha_deg"
  std::string unit;                 // e.g. "deg"
  std::vector<double> breakpoints;  // strictly increasing, at least 2
};

class GriddedTable {
 public:
  static constexpr int kMaxAxes = 4;
  static constexpr int kMaxBreakpoints = 64;

  GriddedTable() = default;
  // `values` row-major: the last axis varies fastest. InputError when the
  // axes or the value count are inconsistent.
  GriddedTable(std::string name, std::string unit, std::vector<TableAxis> axes,
               std::vector<double> values, Interpolation interpolation);

  const std::string& name() const { return name_; }
  const std::string& unit() const { return unit_; }
  int rank() const { return static_cast<int>(axes_.size()); }
  const TableAxis& axis(int k) const { return axes_[k]; }
  const std::vector<double>& values() const { return values_; }
  Interpolation interpolation() const { return interpolation_; }
  // The same data with another interpolant.
  GriddedTable WithInterpolation(Interpolation interpolation) const;

  // The interpolated value at coords[0..rank-1], in the axes' units.
  template <class T>
  T Evaluate(const T* coords) const;
  template <class T>
  T operator()(const T& x0) const {
    return Evaluate(&x0);
  }
  template <class T>
  T operator()(const T& x0, const T& x1) const {
    const T c[2] = {x0, x1};
    return Evaluate(c);
  }

  // With linear interpolation, the derivative is undefined on interior
  // breakpoints: the first such (axis, breakpoint) within `tolerance` (in
  // axis units) of coords, described in words; nullopt otherwise (and
  // always for the smooth interpolant).
  std::optional<std::string> NonSmoothAt(const double* coords, double tolerance = 1e-9) const;

 private:
  template <class T>
  struct AxisWeights {
    int first = 0;
    int count = 0;
    std::array<T, kMaxBreakpoints> w;
  };
  template <class T>
  void Weights(int k, const T& x, AxisWeights<T>* out) const;
  template <class T>
  T Contract(int k, int offset, const AxisWeights<T>* weights) const;
  int Interval(int k, double x) const;

  std::string name_, unit_;
  std::vector<TableAxis> axes_;
  std::vector<double> values_;
  Interpolation interpolation_ = Interpolation::kLinear;
  // Per axis, the n x n matrix D (row-major) with node slopes m = D y of the
  // natural spline through y (spline interpolation only).
  std::vector<std::vector<double>> slope_matrix_;
};

// ---- implementation -------------------------------------------------------

inline int GriddedTable::Interval(int k, double x) const {
  const std::vector<double>& b = axes_[k].breakpoints;
  const int n = static_cast<int>(b.size());
  const int i = static_cast<int>(std::upper_bound(b.begin(), b.end(), x) - b.begin()) - 1;
  return std::clamp(i, 0, n - 2);
}

template <class T>
void GriddedTable::Weights(int k, const T& x, AxisWeights<T>* out) const {
  const std::vector<double>& b = axes_[k].breakpoints;
  const int n = static_cast<int>(b.size());
  const double x0 = BaseValue(x);
  const int i = Interval(k, x0);
  const double h = b[i + 1] - b[i];
  const T t = (x - b[i]) * (1.0 / h);
  if (interpolation_ == Interpolation::kLinear) {
    out->first = i;
    out->count = 2;
    out->w[0] = 1.0 - t;
    out->w[1] = t;
    return;
  }
  const std::vector<double>& d = slope_matrix_[k];
  out->first = 0;
  out->count = n;
  if (x0 < b[0] || x0 > b[n - 1]) {
    // Linear extrapolation with the end slope.
    const int end = x0 < b[0] ? 0 : n - 1;
    const T dx = x - b[end];
    for (int j = 0; j < n; ++j) out->w[j] = dx * d[end * n + j];
    out->w[end] = out->w[end] + 1.0;
    return;
  }
  // Cubic Hermite on [b_i, b_i+1] with the spline's node slopes.
  const T t2 = t * t, t3 = t2 * t;
  const T h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t;
  const T h01 = 3.0 * t2 - 2.0 * t3, h11 = t3 - t2;
  const T s0 = h10 * h, s1 = h11 * h;
  for (int j = 0; j < n; ++j) out->w[j] = s0 * d[i * n + j] + s1 * d[(i + 1) * n + j];
  out->w[i] = out->w[i] + h00;
  out->w[i + 1] = out->w[i + 1] + h01;
}

template <class T>
T GriddedTable::Contract(int k, int offset, const AxisWeights<T>* weights) const {
  const AxisWeights<T>& wk = weights[k];
  const int n_next = k + 1 < rank() ? static_cast<int>(axes_[k + 1].breakpoints.size()) : 1;
  T sum(0.0);
  for (int j = 0; j < wk.count; ++j) {
    const int index = offset + wk.first + j;
    // (The kMaxAxes bound is implied by rank(); stated, the compiler sees
    // that the recursion ends.)
    if (k + 1 >= rank() || k + 1 >= kMaxAxes) {
      sum = sum + wk.w[j] * values_[index];
    } else {
      sum = sum + wk.w[j] * Contract(k + 1, index * n_next, weights);
    }
  }
  return sum;
}

template <class T>
T GriddedTable::Evaluate(const T* coords) const {
  std::array<AxisWeights<T>, kMaxAxes> weights;
  for (int k = 0; k < rank(); ++k) Weights(k, coords[k], &weights[k]);
  return Contract(0, 0, weights.data());
}

}  // namespace bifctl
