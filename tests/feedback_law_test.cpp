#include "bifctl/control/feedback_law.hpp"

#include <gtest/gtest.h>

namespace bifctl {
namespace {

FeedbackLaw TwoStateLaw() {
  FeedbackLaw law;
  law.inputs = {1};
  law.input_names = {"dCn"};
  law.reference = Eigen::Vector2d(0.0, 0.5);
  law.measurements = {{"beta", "beta", Eigen::Vector2d(1, 0)},
                      {"p", "p - 0.5", Eigen::Vector2d(0, 1)}};
  law.monomials = AllMonomials(1, 2, {2, 3});
  law.gains = Eigen::VectorXd::Zero(law.monomials.size());
  return law;
}

TEST(FeedbackLaw, MonomialsOfEachDegree) {
  // 2 measurements: 3 quadratic (b^2, b p, p^2) and 4 cubic monomials.
  EXPECT_EQ(AllMonomials(1, 2, {2, 3}).size(), 7u);
  // 4 measurements, 2 inputs: (10 + 20) * 2.
  EXPECT_EQ(AllMonomials(2, 4, {2, 3}).size(), 60u);
}

TEST(FeedbackLaw, TextAndEvaluationAgree) {
  FeedbackLaw law = TwoStateLaw();
  law.gains[0] = 2.0;   // beta^2
  law.gains[4] = -0.5;  // beta^2 * p
  EXPECT_EQ(law.MonomialText(4), "beta^2*(p - 0.5)");
  EXPECT_EQ(law.GainName(4), "K_dCn_beta2_p");
  EXPECT_EQ(law.Formula(0), "2*beta^2 - 0.5*beta^2*(p - 0.5)");
  EXPECT_EQ(law.LatexFormula(0), "dCn = 2\\,\\beta^{2} - 0.5\\,\\beta^{2}p");
  const double x[2] = {0.3, 0.9};
  double u[2] = {0.0, 0.1};
  law.AddTo(x, u);
  EXPECT_DOUBLE_EQ(u[0], 0.0);  // other inputs untouched
  EXPECT_NEAR(u[1], 0.1 + 2 * 0.09 - 0.5 * 0.09 * 0.4, 1e-15);
}

}  // namespace
}  // namespace bifctl
