// The physical validity of an inertia tensor.
#include <gtest/gtest.h>

#include "bifctl/aircraft/mass_properties.hpp"

namespace bifctl {
namespace {

TEST(MassProperties, RealAircraftPass) {
  EXPECT_TRUE(CheckInertia(9496, 55814, 63100, 0, 982, 0, "slug ft^2").ok);  // F-16
  // A flat plate in the x-y plane: Izz = Ixx + Iyy exactly.
  EXPECT_TRUE(CheckInertia(1, 2, 3, 0, 0, 0, "kg m^2").ok);
}

TEST(MassProperties, MomentsMustBePositive) {
  const InertiaCheck zero = CheckInertia(0, 2, 2, 0, 0, 0, "kg m^2");
  EXPECT_FALSE(zero.ok);
  EXPECT_EQ(zero.culprit, 0);
  EXPECT_EQ(zero.why, "Ixx = 0 kg m^2: a moment of inertia must be positive");
  const InertiaCheck negative = CheckInertia(2, 2, -1, 0, 0, 0, "kg m^2");
  EXPECT_EQ(negative.culprit, 2);
}

TEST(MassProperties, TheTriangleInequality) {
  const InertiaCheck c = CheckInertia(9000, 50000, 60000, 0, 0, 0, "slug ft^2");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.culprit, 2);
  EXPECT_EQ(c.why,
            "no rigid body has these moments of inertia: the principal moments 9000, 50000, 60000 "
            "slug ft^2 violate the triangle inequality (60000 > 9000 + 50000)");
  // Products of inertia turn the principal axes: the check is on the
  // principal moments, not the diagonal. With Ixy = 1 the diagonal 2, 2, 3.5
  // has principal moments 1, 3, 3.5 (a body); with Ixy = 1.8 the diagonal
  // 2, 2, 4.1 (which passes on its own) has 0.2, 3.8, 4.1: 4.1 > 0.2 + 3.8.
  EXPECT_TRUE(CheckInertia(2, 2, 3.5, 1, 0, 0, "kg m^2").ok);
  EXPECT_FALSE(CheckInertia(2, 2, 4.1, 1.8, 0, 0, "kg m^2").ok);
}

TEST(MassProperties, PositiveDefinite) {
  const InertiaCheck c = CheckInertia(1, 1, 1.5, 0, 2, 0, "kg m^2");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.culprit, 4);  // Ixz
  EXPECT_NE(c.why.find("the inertia tensor is not positive definite"), std::string::npos);
}

}  // namespace
}  // namespace bifctl
