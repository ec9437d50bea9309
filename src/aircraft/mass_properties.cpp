#include "bifctl/aircraft/mass_properties.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace bifctl {

InertiaCheck CheckInertia(double ixx, double iyy, double izz, double ixy, double ixz, double iyz,
                          const std::string& unit) {
  InertiaCheck check;
  const std::array<double, 3> diagonal = {ixx, iyy, izz};
  const char* const names[3] = {"Ixx", "Iyy", "Izz"};
  for (int k = 0; k < 3; ++k) {
    if (!(diagonal[k] > 0)) {
      check.ok = false;
      check.culprit = k;
      check.why = fmt::format("{} = {} {}: a moment of inertia must be positive", names[k],
                              diagonal[k], unit);
      return check;
    }
  }
  Eigen::Matrix3d j;
  j << ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(j, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d moments = solver.eigenvalues();  // increasing
  const std::array<double, 3> products = {std::abs(ixy), std::abs(ixz), std::abs(iyz)};
  const int largest_product =
      static_cast<int>(std::max_element(products.begin(), products.end()) - products.begin());
  if (solver.info() != Eigen::Success || !(moments[0] > 0)) {
    check.ok = false;
    check.culprit = 3 + largest_product;
    check.why = fmt::format(
        "the inertia tensor is not positive definite (principal moments {:.6g}, {:.6g}, {:.6g} "
        "{}): "
        "the products of inertia are too large for the moments",
        moments[0], moments[1], moments[2], unit);
    return check;
  }
  const double trace = moments.sum();
  if (moments[2] - (moments[0] + moments[1]) > 1e-6 * trace) {
    check.ok = false;
    // The largest diagonal entry stands for the largest principal moment.
    check.culprit =
        static_cast<int>(std::max_element(diagonal.begin(), diagonal.end()) - diagonal.begin());
    check.why = fmt::format(
        "no rigid body has these moments of inertia: the principal moments {:.6g}, {:.6g}, "
        "{:.6g} {} violate the triangle inequality ({:.6g} > {:.6g} + {:.6g})",
        moments[0], moments[1], moments[2], unit, moments[2], moments[0], moments[1]);
  }
  return check;
}

}  // namespace bifctl
