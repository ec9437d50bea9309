#include "bifctl/model/derivatives.hpp"

#include <gtest/gtest.h>

#include <random>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using Complex = std::complex<double>;

class DerivativesTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    const std::string& name = GetParam();
    model_ = name == "every_function"
                 ? ModelPtr(testing::ModelFromText(testing::kEveryFunctionModel))
                 : LoadModel(name);
  }
  OperatingPoint RandomPoint(std::mt19937& rng) const {
    std::uniform_real_distribution<double> d(-0.3, 0.3);
    OperatingPoint at = OperatingPoint::Defaults(*model_);
    for (int i = 0; i < at.x.size(); ++i) at.x[i] += d(rng);
    for (int i = 0; i < at.p.size(); ++i) at.p[i] *= 1 + 0.1 * d(rng);
    for (int i = 0; i < at.u.size(); ++i) at.u[i] = 0.1 * d(rng);
    return at;
  }
  // Central difference of the exact Jacobian along v, applied to w: D2f[w, v].
  Eigen::VectorXd SecondByDifferences(const OperatingPoint& at, const Eigen::VectorXd& w,
                                      const Eigen::VectorXd& v) const {
    const double h = 1e-5;
    OperatingPoint plus = at, minus = at;
    plus.x += h * v;
    minus.x -= h * v;
    return (StateJacobian(*model_, plus) - StateJacobian(*model_, minus)) * w / (2 * h);
  }
  ModelPtr model_;
};

TEST_P(DerivativesTest, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const OperatingPoint at = RandomPoint(rng);
    const Eigen::MatrixXd J = StateJacobian(*model_, at);
    const Eigen::VectorXd f0 = Rhs(*model_, at);
    const double h = 1e-6;
    for (int j = 0; j < at.x.size(); ++j) {
      OperatingPoint plus = at, minus = at;
      plus.x[j] += h;
      minus.x[j] -= h;
      const Eigen::VectorXd column = (Rhs(*model_, plus) - Rhs(*model_, minus)) / (2 * h);
      EXPECT_LT((J.col(j) - column).norm(), 1e-6 * (1 + column.norm())) << "state " << j;
    }
    for (int j = 0; j < at.p.size(); ++j) {
      const double hp = h * std::max(1.0, std::abs(at.p[j]));
      OperatingPoint plus = at, minus = at;
      plus.p[j] += hp;
      minus.p[j] -= hp;
      const Eigen::VectorXd column = (Rhs(*model_, plus) - Rhs(*model_, minus)) / (2 * hp);
      const Eigen::VectorXd exact = ParameterDerivative(*model_, at, j);
      EXPECT_LT((exact - column).norm(), 1e-6 * (1 + column.norm())) << "parameter " << j;
      const Eigen::MatrixXd extended = ExtendedJacobian(*model_, at, j);
      EXPECT_EQ((extended.col(at.x.size()) - exact).norm(), 0.0);
    }
    const Eigen::MatrixXd G = InputJacobian(*model_, at);
    for (int j = 0; j < at.u.size(); ++j) {
      OperatingPoint plus = at, minus = at;
      plus.u[j] += h;
      minus.u[j] -= h;
      const Eigen::VectorXd column = (Rhs(*model_, plus) - Rhs(*model_, minus)) / (2 * h);
      EXPECT_LT((G.col(j) - column).norm(), 1e-6 * (1 + column.norm()));
    }
    EXPECT_LT((f0 - Rhs(*model_, at)).norm(), 1e-15);
  }
}

TEST_P(DerivativesTest, ComplexQ0AndC0MatchFiniteDifferences) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const int n = model_->info().state_count();
  for (int trial = 0; trial < 3; ++trial) {
    const OperatingPoint at = RandomPoint(rng);
    Eigen::VectorXcd a(n), b(n), c(n);
    for (int i = 0; i < n; ++i) {
      a[i] = Complex(g(rng), g(rng));
      b[i] = Complex(g(rng), g(rng));
      c[i] = Complex(g(rng), g(rng));
    }
    // Complex bilinear: split into real parts.
    const Eigen::VectorXd ar = a.real(), ai = a.imag(), br = b.real(), bi = b.imag();
    const Eigen::VectorXcd expected_q =
        0.5 * (SecondByDifferences(at, ar, br) - SecondByDifferences(at, ai, bi)).cast<Complex>() +
        Complex(0, 0.5) *
            (SecondByDifferences(at, ar, bi) + SecondByDifferences(at, ai, br)).cast<Complex>();
    const Eigen::VectorXcd q = Q0(*model_, at, a, b);
    EXPECT_LT((q - expected_q).norm(), 1e-6 * (1 + q.norm()));
    // C0(a,b,c) = (1/6) d/dh D2f(x + h c)[a,b]: central difference of the
    // (verified) exact second derivative, along a real and imaginary c.
    const double h = 1e-5;
    auto shifted_q = [&](const Eigen::VectorXd& direction, double step) {
      OperatingPoint s = at;
      s.x += step * direction;
      return Q0(*model_, s, a, b);
    };
    const Eigen::VectorXcd dq_real = (shifted_q(c.real(), h) - shifted_q(c.real(), -h)) / (2 * h);
    const Eigen::VectorXcd dq_imag = (shifted_q(c.imag(), h) - shifted_q(c.imag(), -h)) / (2 * h);
    const Eigen::VectorXcd expected_c = (dq_real + Complex(0, 1) * dq_imag) * 2.0 / 6.0;
    const Eigen::VectorXcd cubic = C0(*model_, at, a, b, c);
    EXPECT_LT((cubic - expected_c).norm(), 1e-6 * (1 + cubic.norm()));
    // Symmetry of the multilinear forms.
    EXPECT_LT((Q0(*model_, at, b, a) - q).norm(), 1e-13 * (1 + q.norm()));
    EXPECT_LT((C0(*model_, at, c, a, b) - cubic).norm(), 1e-12 * (1 + cubic.norm()));
  }
}

TEST_P(DerivativesTest, JacobianDerivativeAlongBranchDirection) {
  std::mt19937 rng(3);
  const OperatingPoint at = RandomPoint(rng);
  const int n = static_cast<int>(at.x.size());
  Eigen::VectorXd tx = Eigen::VectorXd::Random(n), tp = Eigen::VectorXd::Zero(at.p.size());
  tp[0] = 0.3;
  const double h = 1e-6;
  OperatingPoint plus = at, minus = at;
  plus.x += h * tx;
  plus.p += h * tp;
  minus.x -= h * tx;
  minus.p -= h * tp;
  const Eigen::MatrixXd expected =
      (StateJacobian(*model_, plus) - StateJacobian(*model_, minus)) / (2 * h);
  const Eigen::MatrixXd exact = JacobianDerivative(*model_, at, tx, tp);
  EXPECT_LT((exact - expected).norm(), 1e-6 * (1 + exact.norm()));
}

INSTANTIATE_TEST_SUITE_P(Models, DerivativesTest,
                         ::testing::Values("every_function", "hp115", "lorenz", "brusselator"));

TEST(Derivatives, NonFiniteModelIsNamed) {
  auto model = testing::ModelFromText(R"toml(
[states]
x = 0
y = 1
[equations]
x = "1"
y = "log(x)"
)toml");
  try {
    RequireFinite(*model, OperatingPoint::Defaults(*model), "at the starting point");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("equation for 'y' evaluates to -Inf"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace bifctl
