#include "bifctl/model/jet.hpp"

#include <gtest/gtest.h>

namespace bifctl {
namespace {

// Third derivative of g at x0 along one direction: coefficient of e1 e2 e3
// with all three seeds equal to 1.
template <class F>
std::array<double, 4> Derivatives(F g, double x0) {
  Jet<double, 3> x(x0);
  x[1] = x[2] = x[4] = 1.0;
  const Jet<double, 3> y = g(x);
  return {y[0], y[1], y[3], y[7]};
}

TEST(Jet, ElementaryFunctionsMatchClosedFormDerivatives) {
  const double x0 = 0.37;
  auto d = Derivatives([](auto x) { return sin(x); }, x0);
  EXPECT_NEAR(d[1], std::cos(x0), 1e-15);
  EXPECT_NEAR(d[2], -std::sin(x0), 1e-15);
  EXPECT_NEAR(d[3], -std::cos(x0), 1e-15);
  d = Derivatives([](auto x) { return tan(x); }, x0);
  const double t = std::tan(x0);
  EXPECT_NEAR(d[3], (1 + t * t) * (2 + 6 * t * t), 1e-13);
  d = Derivatives([](auto x) { return log(x); }, x0);
  EXPECT_NEAR(d[3], 2.0 / (x0 * x0 * x0), 1e-12);
  d = Derivatives([](auto x) { return sqrt(x); }, x0);
  EXPECT_NEAR(d[3], 0.375 * std::pow(x0, -2.5), 1e-12);
  d = Derivatives([](auto x) { return ipow(x, 3); }, 0.0);
  EXPECT_DOUBLE_EQ(d[3], 6.0);
  d = Derivatives([](auto x) { return reciprocal(x); }, x0);
  EXPECT_NEAR(d[3], -6.0 / std::pow(x0, 4), 1e-10);
}

TEST(Jet, MixedDerivativeOfProduct) {
  // f = x*y*z: D3f[e_x, e_y, e_z] = 1.
  Jet<double, 3> x(2.0), y(3.0), z(5.0);
  x[1] = 1;
  y[2] = 1;
  z[4] = 1;
  const auto f = x * y * z;
  EXPECT_DOUBLE_EQ(f[0], 30.0);
  EXPECT_DOUBLE_EQ(f[1], 15.0);
  EXPECT_DOUBLE_EQ(f[3], 5.0);
  EXPECT_DOUBLE_EQ(f[7], 1.0);
}

TEST(Jet, Atan2MatchesBothQuadrants) {
  for (double angle : {0.3, 2.0, -2.5, -0.7, 1.5707963}) {
    Jet<double, 1> y(std::sin(angle)), x(std::cos(angle));
    y[1] = 1.0;  // d/dy atan2(y, x) = x / (x^2 + y^2)
    const auto a = atan2(y, x);
    EXPECT_NEAR(a[0], angle, 1e-12);
    EXPECT_NEAR(a[1], std::cos(angle), 1e-12);
  }
}

// Five directions, all equal to 1: the top coefficient is the fifth
// derivative. tan's in closed form: (1 + t^2)(16 + 120 t^2 + 120 t^4).
Jet<double, 5> Seeded(double x0) {
  Jet<double, 5> x(x0);
  for (int k = 0; k < 5; ++k) x[1 << k] = 1.0;
  return x;
}

TEST(Jet, FifthDerivativesOfTheSeriesFunctions) {
  const double x0 = 0.3, t = std::tan(x0);
  EXPECT_NEAR(tan(Seeded(x0)).top(), (1 + t * t) * (16 + 120 * t * t + 120 * t * t * t * t), 1e-12);
  // Identities through functions computed by different means: every
  // derivative of the composition is exact to rounding.
  const auto x = Seeded(x0);
  const Jet<double, 5> checks[] = {sin(asin(x)) - x,
                                   cos(acos(x)) - x,
                                   tan(atan(x)) - x,
                                   sqrt(x) * sqrt(x) - x,
                                   tanh(x) * cosh(x) - sinh(x),
                                   tan(x) * cos(x) - sin(x)};
  for (const auto& c : checks)
    for (int m = 0; m < 32; ++m) EXPECT_NEAR(c[m], 0.0, 1e-12) << m;
  // Up to three directions the closed forms of before are used: equal to
  // the bit to the fifth-order jet's lower coefficients? Not required; to
  // rounding, yes.
  Jet<double, 3> y(x0);
  for (int k = 0; k < 3; ++k) y[1 << k] = 1.0;
  EXPECT_NEAR(asin(y).top(), asin(x)[7], 1e-13);
  EXPECT_NEAR(atan(y).top(), atan(x)[7], 1e-13);
}

}  // namespace
}  // namespace bifctl
