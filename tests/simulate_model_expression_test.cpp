// Expressions in a model's symbols: values, exact derivatives, messages.
#include <gtest/gtest.h>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/model_expression.hpp"

namespace bifctl {
namespace {

TEST(ModelExpression, EvaluatesOnStatesParametersAndInputs) {
  const ModelInfo info = LoadModel("hp115")->info();
  const ModelExpression e =
      ModelExpression::Compile("abs(phi) - 1.5 + alpha*dCn", info, ExpressionSymbols{}, "--event");
  std::vector<double> x = {0, 0, 0, -2.0}, p = info.DefaultParameters(), u = {0.0, 4.0};
  EXPECT_DOUBLE_EQ(e.Evaluate(x.data(), p.data(), u.data()), 0.5 + 0.25 * 4.0);
  EXPECT_TRUE(e.depends_on_states());
  EXPECT_EQ(e.symbols(), std::vector<std::string>({"phi", "alpha", "dCn"}));
  std::vector<Dual> xd(x.begin(), x.end()), pd(p.begin(), p.end()), ud(u.begin(), u.end());
  xd[3][1] = 1.0;
  EXPECT_DOUBLE_EQ(e.Evaluate(xd.data(), pd.data(), ud.data())[1], -1.0);  // d|phi|/dphi
}

TEST(ModelExpression, DifferenceOfTwoPartsPointsIntoTheWholeText) {
  const ModelInfo info = LoadModel("hp115")->info();
  const std::string text = "beta = p*2";
  const ModelExpression e =
      ModelExpression::CompileDifference(text, 0, 4, 6, text.size(), info, {}, "--event");
  std::vector<double> x = {1, 3, 0, 0}, p = info.DefaultParameters(), u = {0, 0};
  EXPECT_DOUBLE_EQ(e.Evaluate(x.data(), p.data(), u.data()), -5.0);
  try {
    ModelExpression::CompileDifference("beta = q*2", 0, 4, 6, 10, info, {}, "--event");
    FAIL();
  } catch (const InputError& error) {
    // The caret is under 'q', column 7 of the whole text.
    EXPECT_NE(std::string(error.what()).find("    beta = q*2\n           ^"), std::string::npos)
        << error.what();
  }
}

TEST(ModelExpression, RefusesKindsItMayNotUse) {
  const ModelInfo info = LoadModel("hp115")->info();
  EXPECT_THROW(ModelExpression::Compile("dCl", info, ExpressionSymbols{true, true, false}, "law"),
               InputError);
  EXPECT_THROW(ModelExpression::Compile("beta +", info, {}, "law"), InputError);
}

}  // namespace
}  // namespace bifctl
