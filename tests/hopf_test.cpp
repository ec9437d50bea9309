#include "bifctl/bifurcation/hopf.hpp"

#include <gtest/gtest.h>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/builtin.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;
using testing::ModelFromText;

// The check table of the math notes.
TEST(HopfNormalForm, UnitFrequencyCheckCase) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.01), 0);
  EXPECT_NEAR(h.mu_c, 0.0, 1e-14);
  EXPECT_NEAR(h.omega, 1.0, 1e-14);
  EXPECT_NEAR(h.beta2, -2.0, 1e-12);
  EXPECT_NEAR(h.l1, -2.0, 1e-12);
  EXPECT_NEAR(h.mu2, 1.0, 1e-12);
  EXPECT_NEAR(h.transversality, 1.0, 1e-12);
  EXPECT_TRUE(h.supercritical());
  EXPECT_EQ(h.side(), +1);
  // Exact orbit: radius sqrt(mu), period 2 pi.
  EXPECT_NEAR(h.PredictedAmplitude(0.04, 0), 0.2, 1e-12);
  EXPECT_NEAR(h.PredictedPeriod(0.04), 2 * M_PI, 1e-12);
  EXPECT_NEAR(std::abs(h.r[0] - 1.0), 0.0, 1e-14);
  EXPECT_NEAR(std::abs((h.l.transpose() * h.r)(0, 0) - 1.0), 0.0, 1e-14);
}

TEST(HopfNormalForm, FrequencyTwoCheckCase) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - 2*y - 0.5*x*(x^2 + y^2)"
y = "2*x + mu*y - 0.5*y*(x^2 + y^2)"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", -0.02), 0);
  EXPECT_NEAR(h.omega, 2.0, 1e-13);
  EXPECT_NEAR(h.beta2, -1.0, 1e-12);
  EXPECT_NEAR(h.l1, -0.5, 1e-12);
  EXPECT_NEAR(h.mu2, 0.5, 1e-12);
}

// z' = (mu + i) z + (-1 + i b)|z|^2 z, rotated frequency 1 + b mu exactly
// on the orbit (radius sqrt(mu)): checks Im c1 and the period coefficient.
TEST(HopfNormalForm, PeriodCorrectionFromImaginaryPartOfC1) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
b = 0.7
[equations]
x = "mu*x - y - x*(x^2 + y^2) - b*y*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2) + b*x*(x^2 + y^2)"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0);
  EXPECT_NEAR(h.c1.real(), -1.0, 1e-12);
  EXPECT_NEAR(h.c1.imag(), 0.7, 1e-12);
  EXPECT_NEAR(h.tau2, -0.7, 1e-12);
  // T = 2 pi / (1 + 0.7 mu) = 2 pi (1 - 0.7 mu + ...).
  const double mu = 1e-4;
  EXPECT_NEAR(h.PredictedPeriod(mu), 2 * M_PI / (1 + 0.7 * mu), 1e-7);
}

// Quadratic terms: the classical example with a = -(1/2) L0^-1 Q0 etc.
// beta2 is checked against Kuznetsov's l1 through the normalisation factor
// beta2 = (|r|^2 omega / 2) l1, which holds for any model.
TEST(HopfNormalForm, Beta2AndL1AgreeThroughNormalisation) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - 1.5*y + 0.3*x^2 - 0.8*x*y + 0.2*z^2 - x^3"
y = "1.5*x + mu*y + 0.5*x*z + 0.4*y^2 - 0.3*y*x^2"
z = "-0.7*z + 0.6*x*y - 0.2*x^2"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0);
  EXPECT_NEAR(h.omega, 1.5, 1e-13);
  EXPECT_NEAR(h.beta2, 0.5 * h.r.squaredNorm() * h.omega * h.l1, 1e-12 * std::abs(h.beta2));
  ASSERT_EQ(h.noncritical_eigenvalues.size(), 1);
  EXPECT_NEAR(h.noncritical_eigenvalues[0].real(), -0.7, 1e-13);
}

TEST(HopfNormalForm, BrusselatorClosedForm) {
  // Hopf at b = 1 + a^2 with omega = a; the equilibrium (a, b/a) moves.
  auto model = LoadModel("brusselator");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p << 1.3, 2.6;
  at.x << 1.3, 2.0;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 1);
  EXPECT_NEAR(h.mu_c, 1 + 1.3 * 1.3, 1e-12);
  EXPECT_NEAR(h.omega, 1.3, 1e-12);
  EXPECT_NEAR(h.transversality, 0.5, 1e-12);  // trace/2 = (b - 1 - a^2)/2
  EXPECT_LT(h.beta2, 0.0);
}

TEST(HopfNormalForm, LorenzClosedFormLocation) {
  auto model = LoadModel("lorenz");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  const double sigma = 10, beta = 8.0 / 3.0;
  const double rho_h = sigma * (sigma + beta + 3) / (sigma - beta - 1);
  at.p[1] = rho_h + 0.5;
  const double c = std::sqrt(beta * (at.p[1] - 1));
  at.x << c, c, at.p[1] - 1;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 1);
  EXPECT_NEAR(h.mu_c, rho_h, 1e-10);
  // omega^2 = beta (sigma + rho) at the Hopf point.
  EXPECT_NEAR(h.omega, std::sqrt(beta * (sigma + rho_h)), 1e-10);
  EXPECT_GT(h.beta2, 0.0);  // subcritical, the classical result
}

}  // namespace
}  // namespace bifctl
