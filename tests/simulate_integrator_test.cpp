// Integrator options: methods by name and the validity of tolerances.
#include <gtest/gtest.h>

#include "bifctl/simulate/integrator.hpp"

namespace bifctl {
namespace {

TEST(IntegratorOptions, MethodNamesRoundTrip) {
  for (auto m : {IntegrationMethod::kDormandPrince, IntegrationMethod::kRosenbrock,
                 IntegrationMethod::kRungeKutta4})
    EXPECT_EQ(IntegrationMethodFromString(ToString(m)), m);
  EXPECT_FALSE(IntegrationMethodFromString("euler").has_value());
}

TEST(IntegratorOptions, ImpossibleTolerancesAreInvalid) {
  std::string why;
  IntegratorOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.relative_tolerance = 1e-20;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("below what double precision"), std::string::npos);
  o.relative_tolerance = -1e-6;
  EXPECT_FALSE(o.IsValid(&why));
  o.relative_tolerance = 0;
  o.absolute_tolerance = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("cannot both be zero"), std::string::npos);
  o = IntegratorOptions();
  o.relative_tolerance = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o = IntegratorOptions();
  o.method = IntegrationMethod::kRungeKutta4;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--dt"), std::string::npos);
  o.fixed_step = 0.01;
  EXPECT_TRUE(o.IsValid(&why));
}

}  // namespace
}  // namespace bifctl
