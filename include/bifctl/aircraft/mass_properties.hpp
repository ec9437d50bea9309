// Physical validity of the mass properties of a rigid body, checked when an
// aircraft file is read: a positive mass, and an inertia tensor
//   J = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]
// that some distribution of mass has: positive definite, and its principal
// moments satisfying the triangle inequality (each at most the sum of the
// other two; equal for a flat body), since I1 = B + C, I2 = A + C, I3 = A + B
// with A, B, C >= 0 the second moments of the mass along the principal axes.
#pragma once

#include <array>
#include <string>

namespace bifctl {

struct InertiaCheck {
  bool ok = true;
  std::string why;  // when not ok: what is wrong, with the numbers
  // The entry of {Ixx, Iyy, Izz, Ixy, Ixz, Iyz} a message should point at.
  int culprit = 0;
};

// `unit` is used in the message only. The triangle inequality is allowed a
// relative excess of 1e-6 of the trace (rounded data of a flat body).
InertiaCheck CheckInertia(double ixx, double iyy, double izz, double ixy, double ixz, double iyz,
                          const std::string& unit);

}  // namespace bifctl
