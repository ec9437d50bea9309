// The zero-Hopf and double-Hopf normal forms against systems built from
// them: on the critical normal form written out in real coordinates every
// coefficient is the one put in; after a nonlinear change of coordinates
// (shears with linear and quadratic terms, which change every coefficient
// that depends on the coordinates) the invariants stay what they were; on
// the curves of folds and Hopf points the located points carry them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <map>
#include <vector>

#include "bifctl/model/errors.hpp"
#include "bifctl/twoparam/hopf_interactions.hpp"
#include "bifctl/twoparam/two_parameter.hpp"
#include "test_support.hpp"
#include "twoparam_test_support.hpp"

namespace bifctl {
namespace {

using Complex = std::complex<double>;
using testing::Coefficient;
using testing::ModelFromText;
using testing::OfType;

// One shear: coordinate `target` += sum linear[j] u_j + sum quadratic[(i,j)]
// u_i u_j over the other coordinates (0-based).
struct Shear {
  int target;
  std::map<int, double> linear;
  std::map<std::pair<int, int>, double> quadratic;
};

// A model file whose states X = S_k(...S_1(x)) are the coordinates after the
// shears, for x' = f(x) with f given by equations in the names {x0}, {x1},
// ...: the definitions undo the shears (each is explicitly invertible), f is
// evaluated at x, and the chain rule carries x' through the shears forward.
std::string Sheared(int n, const std::vector<std::string>& f, const std::vector<Shear>& shears,
                    const std::string& parameters) {
  std::string states, definitions, equations;
  std::vector<std::string> name(n);  // coordinate j at the current stage
  for (int j = 0; j < n; ++j) {
    name[j] = fmt::format("X{}", j);
    states += fmt::format("X{} = 0.0\n", j);
  }
  auto g = [&](const Shear& s, const std::vector<std::string>& u) {
    std::string e = "0";
    for (const auto& [j, l] : s.linear) e += fmt::format(" + ({})*{}", l, u[j]);
    for (const auto& [ij, k] : s.quadratic)
      e += fmt::format(" + ({})*{}*{}", k, u[ij.first], u[ij.second]);
    return e;
  };
  // Backwards through the shears: the original coordinates.
  std::vector<std::vector<std::string>> stage(shears.size() + 1);
  stage[shears.size()] = name;
  for (int s = static_cast<int>(shears.size()) - 1; s >= 0; --s) {
    std::vector<std::string> u = stage[s + 1];
    const std::string before = fmt::format("u{}_{}", s, shears[s].target);
    definitions +=
        fmt::format("{} = \"{} - ({})\"\n", before, u[shears[s].target], g(shears[s], u));
    u[shears[s].target] = before;
    stage[s] = u;
  }
  // f at the original coordinates, then forwards with the chain rule.
  std::vector<std::string> rate(n);
  for (int j = 0; j < n; ++j) {
    std::string e = f[j];
    for (int k = 0; k < n; ++k) {
      const std::string key = fmt::format("{{x{}}}", k);
      for (size_t at = e.find(key); at != std::string::npos; at = e.find(key))
        e.replace(at, key.size(), stage[0][k]);
    }
    rate[j] = fmt::format("f{}", j);
    definitions += fmt::format("{} = \"{}\"\n", rate[j], e);
  }
  for (size_t s = 0; s < shears.size(); ++s) {
    const Shear& sh = shears[s];
    const std::vector<std::string>& u = stage[s];
    std::string e = rate[sh.target];
    for (const auto& [j, l] : sh.linear) e += fmt::format(" + ({})*{}", l, rate[j]);
    for (const auto& [ij, k] : sh.quadratic)
      e += fmt::format(" + ({})*({}*{} + {}*{})", k, rate[ij.first], u[ij.second], u[ij.first],
                       rate[ij.second]);
    rate[sh.target] = fmt::format("d{}_{}", s, sh.target);
    definitions += fmt::format("{} = \"{}\"\n", rate[sh.target], e);
  }
  for (int j = 0; j < n; ++j) equations += fmt::format("X{} = \"{}\"\n", j, rate[j]);
  return fmt::format("[states]\n{}[parameters]\n{}[definitions]\n{}[equations]\n{}", states,
                     parameters, definitions, equations);
}

// The shears applied to a point of the original coordinates.
Eigen::VectorXd ApplyShears(Eigen::VectorXd u, const std::vector<Shear>& shears) {
  for (const Shear& s : shears) {
    double g = 0;
    for (const auto& [j, l] : s.linear) g += l * u[j];
    for (const auto& [ij, k] : s.quadratic) g += k * u[ij.first] * u[ij.second];
    u[s.target] += g;
  }
  return u;
}

// ---------------------------------------------------------------- zero-Hopf

struct ZeroHopfCoefficients {
  double omega = 1.3, g200 = 1.5, g011 = -0.8, g300 = 0.6, g111 = 0.9;
  Complex g110{0.4, 0.7}, g210{-0.5, 0.3}, g021{-1.2, 0.4};
};

// The critical normal form with its unfolding (mu1 on w0', mu2 on the real
// part of the pair) in x = w0 and y + i z = sqrt(2) w1, which makes
// q0 = e_x and q1 = (e_y - i e_z)/sqrt(2) of unit length; r2 = y^2 + z^2 =
// 2 |w1|^2.
std::vector<std::string> ZeroHopfEquations(const ZeroHopfCoefficients& k) {
  const std::string r2 = "({x1}^2 + {x2}^2)";
  const std::string x = "{x0}";
  const std::string real =
      fmt::format("(mu2 + ({})*{x} + ({})*{x}^2 + ({})*{r2})", k.g110.real(), k.g210.real() / 2,
                  k.g021.real() / 4, fmt::arg("x", x), fmt::arg("r2", r2));
  const std::string imag =
      fmt::format("({} + ({})*{x} + ({})*{x}^2 + ({})*{r2})", k.omega, k.g110.imag(),
                  k.g210.imag() / 2, k.g021.imag() / 4, fmt::arg("x", x), fmt::arg("r2", r2));
  return {fmt::format("mu1 + ({})*{x}^2 + ({})*{r2} + ({})*{x}^3 + ({})*{x}*{r2}", k.g200 / 2,
                      k.g011 / 2, k.g300 / 6, k.g111 / 2, fmt::arg("x", x), fmt::arg("r2", r2)),
          fmt::format("{re}*{{x1}} - {im}*{{x2}}", fmt::arg("re", real), fmt::arg("im", imag)),
          fmt::format("{im}*{{x1}} + {re}*{{x2}}", fmt::arg("re", real), fmt::arg("im", imag))};
}

// Gavrilov's coefficients from the critical ones (hopf_interactions.hpp).
struct Invariants {
  int s;
  double theta, E;
};
Invariants ZeroHopfInvariants(const ZeroHopfCoefficients& k) {
  const double b = k.g200 / 2, c = k.g011;
  const Complex d = k.g110 - Complex(0, k.omega) * k.g300 / (3 * k.g200);
  const double e =
      (k.g210 / 2.0 +
       k.g110 * (k.g021.real() / (2 * k.g011) - k.g300 / (2 * k.g200) + k.g111 / (2 * k.g011)) -
       k.g021 * k.g200 / (4 * k.g011))
          .real();
  return {b * c > 0 ? 1 : -1, d.real() / b, e / (b * b)};
}

const std::vector<Shear> kShears3 = {
    {0, {{1, 0.4}, {2, -0.3}}, {{{1, 1}, 0.7}, {{1, 2}, -0.5}}},
    {1, {{0, 0.6}, {2, 0.2}}, {{{0, 0}, -0.8}, {{0, 2}, 0.9}}},
    {2, {{0, -0.5}, {1, 0.3}}, {{{0, 1}, 0.6}, {{0, 0}, 0.4}, {{1, 1}, -0.3}}},
};

constexpr const char* kUnfolding = "mu1 = 0.0\nmu2 = 0.0\n";

TEST(ZeroHopfNormalForm, CoefficientsOfTheCriticalNormalForm) {
  const ZeroHopfCoefficients k;
  auto model = ModelFromText(Sheared(3, ZeroHopfEquations(k), {}, kUnfolding));
  const ZeroHopfNormalForm z = ComputeZeroHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_NEAR(z.omega, k.omega, 1e-14);
  EXPECT_NEAR(std::abs(z.q0[0]), 1.0, 1e-14);
  EXPECT_NEAR(z.g200, k.g200, 1e-12);
  EXPECT_NEAR(z.g011, k.g011, 1e-12);
  EXPECT_NEAR(z.g300, k.g300, 1e-12);
  EXPECT_NEAR(z.g111, k.g111, 1e-12);
  EXPECT_NEAR(std::abs(z.g110 - k.g110), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(z.g210 - k.g210), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(z.g021 - k.g021), 0.0, 1e-12);
  const Invariants expected = ZeroHopfInvariants(k);
  EXPECT_EQ(z.s, expected.s);
  EXPECT_NEAR(z.theta, expected.theta, 1e-12);
  EXPECT_NEAR(z.E, expected.E, 1e-12);
}

TEST(ZeroHopfNormalForm, InvariantsSurviveANonlinearChangeOfCoordinates) {
  const ZeroHopfCoefficients k;
  const Invariants expected = ZeroHopfInvariants(k);
  auto model = ModelFromText(Sheared(3, ZeroHopfEquations(k), kShears3, kUnfolding));
  const ZeroHopfNormalForm z = ComputeZeroHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_NEAR(z.omega, k.omega, 1e-13);
  // The coordinates changed the coefficients that depend on them...
  EXPECT_GT(std::abs(z.g200 - k.g200), 1e-2);
  EXPECT_GT(std::abs(z.g300 - k.g300), 1e-2);
  EXPECT_GT(std::abs(z.g021 - k.g021), 1e-2);
  // ...and not the invariants.
  EXPECT_EQ(z.s, expected.s);
  EXPECT_NEAR(z.theta, expected.theta, 1e-11);
  EXPECT_NEAR(z.E, expected.E, 1e-11);
}

// The other signs: s = +1, theta < 0 and the opposite sign of E.
TEST(ZeroHopfNormalForm, InvariantsOfAnotherCase) {
  ZeroHopfCoefficients k;
  k.g011 = 0.5;
  k.g110 = {-0.9, 0.2};
  k.g210 = {2.0, -1.0};
  k.g300 = -1.1;
  k.omega = 0.45;
  const Invariants expected = ZeroHopfInvariants(k);
  ASSERT_EQ(expected.s, 1);
  ASSERT_LT(expected.theta, 0);
  auto model = ModelFromText(Sheared(3, ZeroHopfEquations(k), kShears3, kUnfolding));
  const ZeroHopfNormalForm z = ComputeZeroHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_EQ(z.s, 1);
  EXPECT_NEAR(z.theta, expected.theta, 1e-11);
  EXPECT_NEAR(z.E, expected.E, 1e-11);
}

// G200 = 0 after the change of coordinates: b is rounding (B(q0, q0) is far
// from zero, its projection on p0 is not), so the point is degenerate, with
// no sign and no theta or E made of noise.
TEST(ZeroHopfNormalForm, ADegenerateBIsZeroNotRounding) {
  ZeroHopfCoefficients k;
  k.g200 = 0.0;
  auto model = ModelFromText(Sheared(3, ZeroHopfEquations(k), kShears3, kUnfolding));
  const ZeroHopfNormalForm z = ComputeZeroHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_EQ(z.g200, 0.0);
  EXPECT_EQ(z.s, 0);
  EXPECT_EQ(z.theta, 0.0);
  EXPECT_EQ(z.E, 0.0);
  EXPECT_NE(z.g011, 0.0);
}

// Both unfolding parameters in [-0.5, 0.5].
TwoParameterOptions Box() { return testing::Box(-0.5, 0.5, -0.5, 0.5); }

// The fold curve mu1 = 0 (w0 = 0) meets the Hopf curve at (mu1, mu2) =
// (0, 0): located on both, with the invariants of the normal form.
TEST(ZeroHopfNormalForm, LocatedOnTheFoldAndTheHopfCurveWithItsInvariants) {
  const ZeroHopfCoefficients k;
  const Invariants expected = ZeroHopfInvariants(k);
  auto model = ModelFromText(Sheared(3, ZeroHopfEquations(k), kShears3, "mu1 = 0.0\nmu2 = -0.3\n"));
  const TwoParameterCurve fold =
      ContinueFoldCurve(model, OperatingPoint::Defaults(*model), {0, 1}, Box());
  std::vector<const CodimTwoPoint*> zh = OfType(fold, CodimTwoType::kZeroHopf);
  ASSERT_EQ(zh.size(), 1u);
  EXPECT_NEAR(fold.points[zh[0]->index].first, 0.0, 1e-10);
  EXPECT_NEAR(fold.points[zh[0]->index].second, 0.0, 1e-9);
  EXPECT_NEAR(Coefficient(*zh[0], "omega"), k.omega, 1e-8);
  EXPECT_EQ(Coefficient(*zh[0], "s"), expected.s);
  EXPECT_NEAR(Coefficient(*zh[0], "theta"), expected.theta, 1e-7);
  EXPECT_NEAR(Coefficient(*zh[0], "E"), expected.E, 1e-7);

  // The Hopf curve through it, from its Hopf point at w0 = 0.2: there
  // w0' = 0 gives mu1 and Re(pair) = 0 gives mu2.
  const double w0 = 0.2;
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.x = ApplyShears(Eigen::Vector3d(w0, 0, 0), kShears3);
  at.p << -(k.g200 / 2 * w0 * w0 + k.g300 / 6 * w0 * w0 * w0),
      -(k.g110.real() * w0 + k.g210.real() / 2 * w0 * w0);
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 0);
  EXPECT_NEAR(h.point.p[0], at.p[0], 1e-12);
  const TwoParameterCurve hopf = ContinueHopfCurve(model, h, {0, 1}, Box());
  zh = OfType(hopf, CodimTwoType::kZeroHopf);
  ASSERT_EQ(zh.size(), 1u);
  EXPECT_NEAR(hopf.points[zh[0]->index].first, 0.0, 1e-10);
  EXPECT_NEAR(hopf.points[zh[0]->index].second, 0.0, 1e-9);
  EXPECT_EQ(Coefficient(*zh[0], "s"), expected.s);
  EXPECT_NEAR(Coefficient(*zh[0], "theta"), expected.theta, 1e-7);
  EXPECT_NEAR(Coefficient(*zh[0], "E"), expected.E, 1e-7);
}

// ---------------------------------------------------------------- double Hopf

struct DoubleHopfCoefficients {
  double omega1 = 1.7, omega2 = 1.0;
  Complex g2100{-1.0, 0.5}, g1011{0.6, -0.2}, g1110{-0.9, 0.3}, g0021{-1.4, -0.6};
};

// In y_j + i z_j = sqrt(2) w_j (unit q_j), r_j^2 = 2 |w_j|^2:
//   (y1 + i z1)' = (y1 + i z1)(mu1 + i omega1 + G2100 r1^2/4 + G1011 r2^2/2)
//   (y2 + i z2)' = (y2 + i z2)(mu2 + i omega2 + G1110 r1^2/2 + G0021 r2^2/4)
std::vector<std::string> DoubleHopfEquations(const DoubleHopfCoefficients& k) {
  const std::string r1 = "({x0}^2 + {x1}^2)", r2 = "({x2}^2 + {x3}^2)";
  auto rate = [&](const std::string& mu, double omega, Complex a, Complex b) {
    return std::pair{fmt::format("({} + ({})*{} + ({})*{})", mu, a.real(), r1, b.real(), r2),
                     fmt::format("({} + ({})*{} + ({})*{})", omega, a.imag(), r1, b.imag(), r2)};
  };
  const auto [re1, im1] = rate("mu1", k.omega1, k.g2100 / 4.0, k.g1011 / 2.0);
  const auto [re2, im2] = rate("mu2", k.omega2, k.g1110 / 2.0, k.g0021 / 4.0);
  return {fmt::format("{}*{{x0}} - {}*{{x1}}", re1, im1),
          fmt::format("{}*{{x0}} + {}*{{x1}}", im1, re1),
          fmt::format("{}*{{x2}} - {}*{{x3}}", re2, im2),
          fmt::format("{}*{{x2}} + {}*{{x3}}", im2, re2)};
}

const std::vector<Shear> kShears4 = {
    {0, {{1, 0.3}, {2, -0.4}, {3, 0.2}}, {{{1, 2}, 0.8}, {{3, 3}, -0.6}}},
    {2, {{0, 0.5}, {3, 0.3}}, {{{0, 0}, 0.7}, {{0, 1}, -0.4}, {{1, 3}, 0.5}}},
    {3, {{1, -0.6}, {0, 0.2}}, {{{0, 2}, 0.9}, {{1, 1}, 0.3}}},
    {1, {{2, 0.4}}, {{{2, 3}, -0.7}, {{0, 0}, 0.2}}},
};

TEST(DoubleHopfNormalForm, CoefficientsOfTheCriticalNormalForm) {
  const DoubleHopfCoefficients k;
  auto model = ModelFromText(Sheared(4, DoubleHopfEquations(k), {}, kUnfolding));
  const DoubleHopfNormalForm h =
      ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_NEAR(h.omega1, k.omega1, 1e-14);
  EXPECT_NEAR(h.omega2, k.omega2, 1e-14);
  EXPECT_NEAR(std::abs(h.g2100 - k.g2100), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(h.g1011 - k.g1011), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(h.g1110 - k.g1110), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(h.g0021 - k.g0021), 0.0, 1e-12);
  EXPECT_NEAR(h.p11, -0.5, 1e-12);
  EXPECT_NEAR(h.p12, 0.6, 1e-12);
  EXPECT_NEAR(h.p21, -0.9, 1e-12);
  EXPECT_NEAR(h.p22, -0.7, 1e-12);
  EXPECT_NEAR(h.theta, 0.6 / -0.7, 1e-12);
  EXPECT_NEAR(h.delta, -0.9 / -0.5, 1e-12);
  EXPECT_EQ(h.resonance, 0);
}

TEST(DoubleHopfNormalForm, InvariantsSurviveANonlinearChangeOfCoordinates) {
  const DoubleHopfCoefficients k;
  auto model = ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, kUnfolding));
  const DoubleHopfNormalForm h =
      ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_NEAR(h.omega1, k.omega1, 1e-13);
  EXPECT_NEAR(h.omega2, k.omega2, 1e-13);
  EXPECT_GT(std::abs(h.p11 + 0.5), 1e-2);  // the scaling of q1 changed
  EXPECT_LT(h.p11, 0);
  EXPECT_LT(h.p22, 0);
  EXPECT_NEAR(h.theta, 0.6 / -0.7, 1e-11);
  EXPECT_NEAR(h.delta, -0.9 / -0.5, 1e-11);
}

TEST(DoubleHopfNormalForm, FrequenciesInResonanceAreRefusedOrFlagged) {
  DoubleHopfCoefficients k;
  k.omega1 = 2.0;  // 1:2
  auto model = ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, kUnfolding));
  EXPECT_THROW(ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model)),
               NumericalError);
  k.omega1 = 1.0;  // 1:1
  model = ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, kUnfolding));
  EXPECT_THROW(ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model)),
               NumericalError);
  k.omega1 = 3.0;  // 1:3, computed and flagged
  model = ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, kUnfolding));
  EXPECT_EQ(ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model)).resonance, 3);
}

// Re G0021 = 0 after the change of coordinates: p22 is zero, not rounding,
// and theta (p12 / p22) is not made of noise.
TEST(DoubleHopfNormalForm, ADegenerateP22IsZeroNotRounding) {
  DoubleHopfCoefficients k;
  k.g0021 = {0.0, -0.6};
  auto model = ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, kUnfolding));
  const DoubleHopfNormalForm h =
      ComputeDoubleHopfNormalForm(*model, OperatingPoint::Defaults(*model));
  EXPECT_EQ(h.p22, 0.0);
  EXPECT_EQ(h.theta, 0.0);
  EXPECT_NE(h.p11, 0.0);
  EXPECT_NEAR(h.delta, -0.9 / -0.5, 1e-11);
}

// The Hopf curve of the first pair (mu1 = 0) meets that of the second at
// (0, 0): located, with theta and delta of the normal form.
TEST(DoubleHopfNormalForm, LocatedOnTheHopfCurveWithItsInvariants) {
  const DoubleHopfCoefficients k;
  auto model =
      ModelFromText(Sheared(4, DoubleHopfEquations(k), kShears4, "mu1 = 0.0\nmu2 = -0.3\n"));
  const HopfNormalForm h = ComputeHopfNormalForm(*model, OperatingPoint::Defaults(*model), 0);
  ASSERT_NEAR(h.omega, k.omega1, 1e-12);
  const TwoParameterCurve c = ContinueHopfCurve(model, h, {0, 1}, Box());
  const std::vector<const CodimTwoPoint*> hh = OfType(c, CodimTwoType::kDoubleHopf);
  ASSERT_EQ(hh.size(), 1u);
  EXPECT_NEAR(c.points[hh[0]->index].first, 0.0, 1e-10);
  EXPECT_NEAR(c.points[hh[0]->index].second, 0.0, 1e-9);
  EXPECT_NEAR(Coefficient(*hh[0], "omega1"), k.omega1, 1e-8);
  EXPECT_NEAR(Coefficient(*hh[0], "omega2"), k.omega2, 1e-8);
  EXPECT_NEAR(Coefficient(*hh[0], "theta"), 0.6 / -0.7, 1e-7);
  EXPECT_NEAR(Coefficient(*hh[0], "delta"), -0.9 / -0.5, 1e-7);
}

}  // namespace
}  // namespace bifctl
