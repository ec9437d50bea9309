#include "bifctl/model/gradient.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/jet.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using G3 = Gradient<3>;

// f(x) on three variables, on Gradient<3> and on Dual seeded along one
// variable: the vector-mode partials must equal the one-direction ones to
// the bit, and the values too.
template <class F>
void ExpectSameAsDual(const F& f, double a, double b, double c, const char* what) {
  const G3 g = f(G3::Variable(a, 0), G3::Variable(b, 1), G3::Variable(c, 2));
  for (int direction = 0; direction < 3; ++direction) {
    Dual x(a), y(b), z(c);
    (direction == 0 ? x : direction == 1 ? y : z)[1] = 1.0;
    const Dual d = f(x, y, z);
    EXPECT_EQ(g.value(), d[0]) << what;
    EXPECT_EQ(g.partial(direction), d[1]) << what << ", direction " << direction;
  }
}

TEST(Gradient, EveryOperationAgreesWithDualToTheBit) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-0.9, 0.9);
  for (int trial = 0; trial < 20; ++trial) {
    const double a = d(rng), b = d(rng), c = d(rng);
    auto check = [&](const char* what, auto f) { ExpectSameAsDual(f, a, b, c, what); };
    check("arithmetic",
          [](auto x, auto y, auto z) { return (x * y - z) / (1.5 + y * z) + 2.0 * x; });
    check("negation", [](auto x, auto y, auto) { return -(x * y); });
    check("reciprocal", [](auto x, auto y, auto) { return reciprocal(2.0 + x * y); });
    check("exp log", [](auto x, auto y, auto z) { return exp(x * y) + log(2.0 + z); });
    check("trig", [](auto x, auto y, auto z) { return sin(x * z) * cos(y) + tan(z); });
    check("hyperbolic", [](auto x, auto y, auto z) { return sinh(x) * cosh(y) + tanh(z * x); });
    check("inverse trig",
          [](auto x, auto y, auto z) { return asin(0.5 * x) + acos(0.4 * y) + atan(z); });
    check("sqrt abs", [](auto x, auto y, auto z) { return sqrt(1.0 + x * x) + abs(y - z); });
    check("powers", [](auto x, auto y, auto z) {
      return pow(1.5 + x, 2.5) + ipow(y, 3) + ipow(1.2 + z, -2) + pow(1.5 + x, 0.5 + y);
    });
    check("atan2", [](auto x, auto y, auto z) { return atan2(y + z, x) + atan2(x, 0.1 * y); });
    check("min max", [](auto x, auto y, auto z) { return min(x, y) * max(y, z); });
  }
}

TEST(Gradient, DerivativesOfClosedForms) {
  // d/dx (x^3 / (1 + y)) and d/dy at (2, 1): 3 x^2 / 2 = 6, -x^3 / 4 = -2.
  const auto x = Gradient<2>::Variable(2.0, 0), y = Gradient<2>::Variable(1.0, 1);
  const auto f = ipow(x, 3) / (1.0 + y);
  EXPECT_EQ(f.value(), 4.0);
  EXPECT_EQ(f.partial(0), 6.0);
  EXPECT_EQ(f.partial(1), -2.0);
  // atan2 in the four quadrants: d/dy = x / r^2, d/dx = -y / r^2.
  const std::vector<std::pair<double, double>> quadrants = {
      {1.0, 2.0}, {-1.0, 2.0}, {-3.0, -1.0}, {2.0, -0.5}};
  for (const auto& [x0, y0] : quadrants) {
    const auto r = atan2(Gradient<2>::Variable(y0, 0), Gradient<2>::Variable(x0, 1));
    const double r2 = x0 * x0 + y0 * y0;
    EXPECT_DOUBLE_EQ(r.value(), std::atan2(y0, x0));
    EXPECT_NEAR(r.partial(0), x0 / r2, 1e-15);
    EXPECT_NEAR(r.partial(1), -y0 / r2, 1e-15);
  }
  // x^4 at 0: value and derivative exactly 0 (repeated squaring).
  const auto zero = ipow(Gradient<1>::Variable(0.0, 0), 4);
  EXPECT_EQ(zero.value(), 0.0);
  EXPECT_EQ(zero.partial(0), 0.0);
}

TEST(Gradient, DirectionCountsRoundUpToTheInstantiatedSizes) {
  EXPECT_EQ(JacobianDirections(1), 4);
  EXPECT_EQ(JacobianDirections(4), 4);
  EXPECT_EQ(JacobianDirections(5), 8);
  EXPECT_EQ(JacobianDirections(9), 16);
  EXPECT_EQ(JacobianDirections(16), 16);
  EXPECT_EQ(JacobianDirections(17), 0);
}

// One direction at a time, as JacobianWorkspace does without the
// capability: column j of [f_x | f_p] from a Dual pass seeded along j.
Eigen::MatrixXd DualJacobian(const Model& model, const OperatingPoint& at, int parameter) {
  const int n = static_cast<int>(at.x.size());
  std::vector<Dual> x(at.x.data(), at.x.data() + n), p(at.p.data(), at.p.data() + at.p.size()),
      u(at.u.data(), at.u.data() + at.u.size()), f(n);
  Eigen::MatrixXd J(n, n + 1);
  for (int j = 0; j <= n; ++j) {
    Dual& seeded = j < n ? x[j] : p[parameter];
    seeded[1] = 1.0;
    model.Evaluate(x.data(), p.data(), u.data(), f.data());
    seeded[1] = 0.0;
    for (int i = 0; i < n; ++i) J(i, j) = f[i][1];
  }
  return J;
}

TEST(Gradient, ModelsGiveTheirJacobianInOnePassExactlyAsDirectionByDirection) {
  const std::vector<std::pair<std::string, ModelPtr>> models = {
      {"hp115 (C++)", LoadModel("hp115")},
      {"lorenz (C++)", LoadModel("lorenz")},
      {"every function (text)", testing::ModelFromText(testing::kEveryFunctionModel)},
  };
  for (const auto& [name, model] : models) {
    const OperatingPoint at = OperatingPoint::Defaults(*model);
    const int n = static_cast<int>(at.x.size());
    for (int parameter = 0; parameter < static_cast<int>(at.p.size()); ++parameter) {
      Eigen::VectorXd f(n);
      Eigen::MatrixXd J(n, n + 1);
      ASSERT_TRUE(model->EvaluateJacobian(at.x.data(), at.p.data(), at.u.data(), parameter,
                                          f.data(), J.data()))
          << name;
      EXPECT_EQ(J, DualJacobian(*model, at, parameter)) << name << ", parameter " << parameter;
      EXPECT_EQ(f, Rhs(*model, at)) << name;
      // Without a parameter: the n state columns only.
      Eigen::MatrixXd Jx(n, n);
      ASSERT_TRUE(
          model->EvaluateJacobian(at.x.data(), at.p.data(), at.u.data(), -1, f.data(), Jx.data()));
      EXPECT_EQ(Jx, J.leftCols(n)) << name;
    }
  }
}

TEST(Gradient, LargeModelsFallBackToOneDirectionAtATime) {
  // 20 coupled states: more Jacobian columns than the largest Gradient.
  std::string text = "[states]\n";
  for (int i = 0; i < 20; ++i)
    text += "x" + std::to_string(i) + " = " + std::to_string(0.1 * i) + "\n";
  text += "[parameters]\nk = 0.5\n[equations]\n";
  for (int i = 0; i < 20; ++i)
    text += "x" + std::to_string(i) + " = \"sin(x" + std::to_string((i + 1) % 20) + ") - k*x" +
            std::to_string(i) + "^2\"\n";
  const auto model = testing::ModelFromText(text);
  const OperatingPoint at = OperatingPoint::Defaults(*model);
  Eigen::VectorXd f(20);
  Eigen::MatrixXd J(20, 21);
  EXPECT_FALSE(
      model->EvaluateJacobian(at.x.data(), at.p.data(), at.u.data(), 0, f.data(), J.data()));
  JacobianWorkspace workspace;
  workspace.Evaluate(*model, at.x.data(), at.p.data(), at.u.data(), 0, f.data(), J.data());
  EXPECT_EQ(J, DualJacobian(*model, at, 0));
  // Closed form: d f_i / d x_{i+1} = cos(x_{i+1}), d f_i / d x_i = -2 k x_i, d f_i / dk = -x_i^2.
  EXPECT_DOUBLE_EQ(J(3, 4), std::cos(0.4));
  EXPECT_DOUBLE_EQ(J(3, 3), -2 * 0.5 * 0.3);
  EXPECT_DOUBLE_EQ(J(3, 20), -0.3 * 0.3);
}

}  // namespace
}  // namespace bifctl
