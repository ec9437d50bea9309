#include "bifctl/aircraft/table.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>

#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(Interpolation interpolation) {
  return interpolation == Interpolation::kLinear ? "linear" : "cubic";
}

std::optional<Interpolation> InterpolationFromString(const std::string& text) {
  if (text == "linear") return Interpolation::kLinear;
  if (text == "cubic" || text == "spline" || text == "cubic_spline") {
    return Interpolation::kCubicSpline;
  }
  return std::nullopt;
}

namespace {

// Slopes of the natural cubic spline through (b, y) at the nodes: m = D y.
// From the second derivatives M (M_0 = M_n-1 = 0) of the tridiagonal system
// h_i-1 M_i-1 + 2 (h_i-1 + h_i) M_i + h_i M_i+1 = 6 (s_i - s_i-1), s_i the
// secant slopes; then m_i = s_i - h_i (2 M_i + M_i+1) / 6.
std::vector<double> NaturalSplineSlopeMatrix(const std::vector<double>& b) {
  const int n = static_cast<int>(b.size());
  std::vector<double> d(n * n, 0.0);
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = b[i + 1] - b[i];
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a(0, 0) = a(n - 1, n - 1) = 1.0;
  for (int i = 1; i + 1 < n; ++i) {
    a(i, i - 1) = h[i - 1];
    a(i, i) = 2.0 * (h[i - 1] + h[i]);
    a(i, i + 1) = h[i];
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd y = Eigen::VectorXd::Unit(n, k);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (int i = 1; i + 1 < n; ++i) {
      rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    const Eigen::VectorXd m2 = lu.solve(rhs);
    for (int i = 0; i + 1 < n; ++i) {
      d[i * n + k] = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * m2[i] + m2[i + 1]) / 6.0;
    }
    d[(n - 1) * n + k] =
        (y[n - 1] - y[n - 2]) / h[n - 2] + h[n - 2] * (m2[n - 2] + 2.0 * m2[n - 1]) / 6.0;
  }
  return d;
}

}  // namespace

GriddedTable::GriddedTable(std::string name, std::string unit, std::vector<TableAxis> axes,
                           std::vector<double> values, Interpolation interpolation)
    : name_(std::move(name)),
      unit_(std::move(unit)),
      axes_(std::move(axes)),
      values_(std::move(values)),
      interpolation_(interpolation) {
  if (axes_.empty() || rank() > kMaxAxes) {
    throw InputError(fmt::format("table {}: {} axes (1 to {} supported)", name_, rank(), kMaxAxes));
  }
  size_t count = 1;
  for (const TableAxis& a : axes_) {
    const auto& b = a.breakpoints;
    if (b.size() < 2 || b.size() > static_cast<size_t>(kMaxBreakpoints)) {
      throw InputError(fmt::format("table {}: axis {} has {} breakpoints (2 to {} supported)",
                                   name_, a.name, b.size(), kMaxBreakpoints));
    }
    for (size_t i = 0; i + 1 < b.size(); ++i) {
      if (!(b[i + 1] > b[i])) {
        throw InputError(
            fmt::format("table {}: breakpoints of axis {} must increase strictly ({} then {})",
                        name_, a.name, b[i], b[i + 1]));
      }
    }
    count *= b.size();
  }
  if (values_.size() != count) {
    throw InputError(
        fmt::format("table {}: {} values for a grid of {}", name_, values_.size(), count));
  }
  for (double v : values_) {
    if (!std::isfinite(v)) throw InputError(fmt::format("table {}: non-finite value", name_));
  }
  if (interpolation_ == Interpolation::kCubicSpline) {
    for (const TableAxis& a : axes_)
      slope_matrix_.push_back(NaturalSplineSlopeMatrix(a.breakpoints));
  }
}

GriddedTable GriddedTable::WithInterpolation(Interpolation interpolation) const {
  return GriddedTable(name_, unit_, axes_, values_, interpolation);
}

std::optional<std::string> GriddedTable::NonSmoothAt(const double* coords, double tolerance) const {
  if (interpolation_ != Interpolation::kLinear) return std::nullopt;
  for (int k = 0; k < rank(); ++k) {
    const auto& b = axes_[k].breakpoints;
    for (size_t i = 1; i + 1 < b.size(); ++i) {
      if (std::abs(coords[k] - b[i]) <= tolerance) {
        return fmt::format(
            "table {}: derivative in {} undefined at the breakpoint {} = {} {} (linear "
            "interpolation has a kink there; use the cubic interpolant)",
            name_, axes_[k].name, axes_[k].name, b[i], axes_[k].unit);
      }
    }
  }
  return std::nullopt;
}

}  // namespace bifctl
