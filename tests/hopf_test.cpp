#include "bifctl/bifurcation/hopf.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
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

// The Bautin normal form z' = (mu + i) z + c |z|^2 z + |z|^4 z (x = Re z,
// y = Im z): beta2 = 2 c exactly, with the normalisation r_x = 1.
std::shared_ptr<TextModel> Bautin(double c) {
  return ModelFromText(fmt::format(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
c = {:.17g}
[definitions]
rho2 = "x^2 + y^2"
g = "c*rho2 + rho2^2"
[equations]
x = "mu*x - y + g*x"
y = "x + mu*y + g*y"
)toml",
                                   c));
}

TEST(HopfNormalForm, Beta2ZeroIsDegenerateAndPredictsNothing) {
  auto model = Bautin(0.0);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0);
  EXPECT_EQ(h.beta2, 0.0);
  EXPECT_EQ(h.criticality(), HopfCriticality::kDegenerate);
  EXPECT_FALSE(h.supercritical());
  EXPECT_FALSE(h.predicts_orbits());
  EXPECT_EQ(h.orbit_stability(), OrbitStability::kUnknown);
  EXPECT_TRUE(std::isnan(h.Epsilon(0.01)));
  EXPECT_NE(h.Verdict().find("degenerate: beta2 = 0 within rounding"), std::string::npos);
  EXPECT_EQ(h.ShortVerdict(), "degenerate");
  // Small cubic terms without cancellation: beta2 is small but exact, and
  // its sign is what the cubic normal form says.
  auto weak = Bautin(1e-12);
  const HopfNormalForm w = ComputeHopfNormalForm(*weak, DefaultsWith(*weak, "mu", 0.0), 0);
  EXPECT_NEAR(w.beta2, 2e-12, 1e-24);
  EXPECT_EQ(w.criticality(), HopfCriticality::kSubcritical);
}

// HP115's beta2 is affine in n3 (docs/hp115.md): it vanishes at n3* by
// cancellation of its terms. There it is zero within rounding; a relative
// 1e-6 away in n3 it is nearly zero.
TEST(HopfNormalForm, Beta2VanishingByCancellationIsDegenerateThenNearlyDegenerate) {
  auto model = LoadModel("hp115");
  const int alpha = model->info().ParameterIndex("alpha");
  const int n3 = model->info().ParameterIndex("n3");
  auto at_n3 = [&](double value) {
    OperatingPoint at = DefaultsWith(*model, "alpha", 0.275);
    at.p[n3] = value;
    return ComputeHopfNormalForm(*model, at, alpha);
  };
  const HopfNormalForm a = at_n3(0.0), b = at_n3(-10.0);
  const double zero = a.beta2 * 10.0 / (b.beta2 - a.beta2);  // a + (b - a) n3/(-10) = 0
  EXPECT_NEAR(zero, -1.349, 1e-3);                           // docs/hp115.md
  const HopfNormalForm at_zero = at_n3(zero);
  EXPECT_LT(std::abs(at_zero.beta2), 1e-8 * at_zero.beta2_scale);
  EXPECT_EQ(at_zero.criticality(), HopfCriticality::kDegenerate);
  EXPECT_FALSE(at_zero.predicts_orbits());
  for (double relative : {1e-6, -1e-6}) {
    const HopfNormalForm near = at_n3(zero * (1 + relative));
    EXPECT_TRUE(near.nearly_degenerate()) << relative << " " << near.beta2;
    EXPECT_NE(near.Verdict().find("nearly degenerate"), std::string::npos);
  }
  EXPECT_FALSE(a.nearly_degenerate());
  EXPECT_EQ(a.criticality(), HopfCriticality::kSupercritical);
}

// A supercritical Hopf point of an equilibrium that already has an unstable
// eigenvalue (+0.348): the orbits are unstable whatever beta2 says.
TEST(HopfNormalForm, VerdictAccountsForTheOtherEigenvalues) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
z = "0.348*z + x*y"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0);
  EXPECT_NEAR(h.beta2, -2.0, 1e-12);
  EXPECT_EQ(h.criticality(), HopfCriticality::kSupercritical);
  EXPECT_EQ(h.other_unstable_count, 1);
  EXPECT_EQ(h.orbit_stability(), OrbitStability::kUnstable);
  EXPECT_EQ(h.ShortVerdict(), "supercritical, orbits unstable");
  EXPECT_EQ(h.Verdict(),
            "supercritical in the centre manifold, but the orbits are unstable: the equilibrium "
            "has 1 other unstable eigenvalue (largest real part 0.348); orbits exist for mu > 0");
  EXPECT_EQ(h.Verdict().find("'safe'"), std::string::npos);
}

TEST(HopfNormalForm, NormalisesOnTheLargestComponentWhenTheRequestedOneIsZero) {
  // z does not take part in the oscillation: r_z = 0.
  auto model = ModelFromText(R"toml(
[states]
z = 0.0
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
z = "-z + x^2"
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
)toml");
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0);
  EXPECT_EQ(h.requested_component, 0);
  EXPECT_EQ(h.normalise_component, 1);
  EXPECT_NEAR(std::abs(h.r[1] - 1.0), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(h.r[0]), 0.0, 1e-14);
  // z does not act back on (x, y): the planar system's beta2, normalised on x.
  EXPECT_NEAR(h.beta2, -2.0, 1e-12);
  HopfOptions on_x;
  on_x.normalise_component = 1;
  const HopfNormalForm hx = ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0, on_x);
  EXPECT_DOUBLE_EQ(h.beta2, hx.beta2);
  EXPECT_EQ(hx.requested_component, 1);
}

TEST(HopfNormalForm, NotTransversalWhenTheEigenvaluesOnlyTouchTheAxis) {
  auto model = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu^2*x - y - x*(x^2 + y^2)"
y = "x + mu^2*y - y*(x^2 + y^2)"
)toml");
  HopfOptions no_refine;
  no_refine.refine = false;
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, DefaultsWith(*model, "mu", 0.0), 0, no_refine);
  EXPECT_FALSE(h.transversal());
  EXPECT_FALSE(h.predicts_orbits());
  EXPECT_EQ(h.ShortVerdict(), "not transversal");
  EXPECT_TRUE(std::isnan(h.PredictedPeriod(0.1)));
}

TEST(HopfNormalForm, RepeatedPairAndZeroHopfAreNotSimpleHopfPoints) {
  auto repeated = ModelFromText(R"toml(
[states]
x1 = 0.0
y1 = 0.0
x2 = 0.0
y2 = 0.0
[parameters]
mu = 0.0
[equations]
x1 = "mu*x1 - y1 - x1^3"
y1 = "x1 + mu*y1 - y1^3"
x2 = "mu*x2 - y2 - x2^3"
y2 = "x2 + mu*y2 - y2^3"
)toml");
  HopfOptions no_refine;
  no_refine.refine = false;
  try {
    ComputeHopfNormalForm(*repeated, DefaultsWith(*repeated, "mu", 0.0), 0, no_refine);
    FAIL() << "a repeated pair must not get a simple normal form";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("is repeated (2 pairs"), std::string::npos) << e.what();
  }
  auto zero_hopf = ModelFromText(R"toml(
[states]
x = 0.0
y = 0.0
z = 0.0
[parameters]
mu = 0.0
[equations]
x = "mu*x - y - x^3"
y = "x + mu*y - y^3"
z = "mu*z - z^3 + x*y"
)toml");
  try {
    ComputeHopfNormalForm(*zero_hopf, DefaultsWith(*zero_hopf, "mu", 0.0), 0, no_refine);
    FAIL() << "a zero-Hopf point must not get a simple normal form";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("zero-Hopf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bifctl
