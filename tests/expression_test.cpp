#include "bifctl/model/expression.hpp"

#include <gtest/gtest.h>

#include "bifctl/model/tape.hpp"

namespace bifctl {
namespace {

// Evaluates an expression with symbols x (state 0) and y (state 1).
double Eval(const std::string& text, double x = 0.5, double y = -1.25) {
  auto e = ParseExpression(text);
  TapeBuilder builder;
  const int slot = builder.Compile(*e, [](const Expression& s) {
    if (s.name == "x") return SymbolRef{SymbolRef::Kind::kState, 0};
    if (s.name == "y") return SymbolRef{SymbolRef::Kind::kState, 1};
    throw ExpressionError(s.offset, s.length, "unknown symbol " + s.name);
  });
  builder.AddResult(slot);
  const Tape tape = builder.Finish();
  const double state[2] = {x, y};
  std::vector<double> scratch(tape.code().size());
  tape.Run<double>(state, nullptr, nullptr, scratch.data());
  return scratch[tape.results()[0]];
}

TEST(Expression, PrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(Eval("1 + 2*3"), 7.0);
  EXPECT_DOUBLE_EQ(Eval("-2^2"), -4.0);    // ^ binds tighter than unary minus
  EXPECT_DOUBLE_EQ(Eval("2^3^2"), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(Eval("2**3"), 8.0);
  EXPECT_DOUBLE_EQ(Eval("8/4/2"), 1.0);  // left-associative
  EXPECT_DOUBLE_EQ(Eval("10 - 4 - 3"), 3.0);
  EXPECT_DOUBLE_EQ(Eval("2^-1"), 0.5);
  EXPECT_DOUBLE_EQ(Eval("-(x + 1)*2"), -3.0);
  EXPECT_DOUBLE_EQ(Eval("x^2 - y"), 0.25 + 1.25);
  EXPECT_DOUBLE_EQ(Eval("+x"), 0.5);
}

TEST(Expression, NumbersInCNotation) {
  EXPECT_DOUBLE_EQ(Eval("1e-3"), 1e-3);
  EXPECT_DOUBLE_EQ(Eval(".5"), 0.5);
  EXPECT_DOUBLE_EQ(Eval("5."), 5.0);
  EXPECT_DOUBLE_EQ(Eval("1.5E+2"), 150.0);
  EXPECT_DOUBLE_EQ(Eval("0x10"), 16.0);
  EXPECT_DOUBLE_EQ(Eval("0x1.8p1"), 3.0);
  EXPECT_DOUBLE_EQ(Eval("2.5f"), 2.5);
  EXPECT_NEAR(Eval("pi"), M_PI, 1e-15);
}

TEST(Expression, Functions) {
  const double x = 0.5, y = -1.25;
  EXPECT_DOUBLE_EQ(Eval("sin(x) + cos(x) + tan(x)"), std::sin(x) + std::cos(x) + std::tan(x));
  EXPECT_DOUBLE_EQ(Eval("asin(x) + acos(x) + atan(y)"), std::asin(x) + std::acos(x) + std::atan(y));
  EXPECT_DOUBLE_EQ(Eval("atan2(y, x)"), std::atan2(y, x));
  EXPECT_DOUBLE_EQ(Eval("sinh(x) * cosh(y) - tanh(x)"), std::sinh(x) * std::cosh(y) - std::tanh(x));
  EXPECT_DOUBLE_EQ(Eval("exp(y) + log(x) + sqrt(x)"), std::exp(y) + std::log(x) + std::sqrt(x));
  EXPECT_DOUBLE_EQ(Eval("abs(y) + min(x, y) + max(x, y)"), 1.25 + y + x);
  EXPECT_DOUBLE_EQ(Eval("x^0.5"), std::sqrt(x));
  EXPECT_DOUBLE_EQ(Eval("x^y"), std::pow(x, y));
}

TEST(Expression, SharedSubexpressionsAreComputedOnce) {
  auto e = ParseExpression("sin(x)*sin(x) + sin(x)");
  TapeBuilder builder;
  builder.AddResult(builder.Compile(*e, [](const Expression&) {
    return SymbolRef{SymbolRef::Kind::kState, 0};
  }));
  const Tape tape = builder.Finish();
  int sines = 0;
  for (const auto& in : tape.code()) sines += in.op == OpCode::kSin;
  EXPECT_EQ(sines, 1);
}

TEST(Expression, ConstantsAreFolded) {
  auto e = ParseExpression("2*pi*3 + x");
  TapeBuilder builder;
  builder.AddResult(builder.Compile(*e, [](const Expression&) {
    return SymbolRef{SymbolRef::Kind::kState, 0};
  }));
  const Tape tape = builder.Finish();
  EXPECT_EQ(tape.code().size(), 3u);  // constant, state, add
}

struct BadExpression {
  const char* text;
  int offset;
  const char* message_part;
};

class ExpressionErrors : public ::testing::TestWithParam<BadExpression> {};

TEST_P(ExpressionErrors, PointAtTheOffendingText) {
  const BadExpression& bad = GetParam();
  try {
    ParseExpression(bad.text);
    FAIL() << "no error for " << bad.text;
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.offset, bad.offset) << bad.text;
    EXPECT_NE(std::string(e.what()).find(bad.message_part), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Syntax, ExpressionErrors,
                         ::testing::Values(BadExpression{"", 0, "empty"},
                                           BadExpression{"1 +", 3, "operand"},
                                           BadExpression{"(x + 1", 0, "never closed"},
                                           BadExpression{"x + * 2", 4, "unexpected '*'"},
                                           BadExpression{"sin(x, y)", 0, "takes 1 argument"},
                                           BadExpression{"atan2(x)", 0, "takes 2 arguments"},
                                           BadExpression{"foo(x)", 0, "unknown function 'foo'"},
                                           BadExpression{"x y", 2, "unexpected 'y'"},
                                           BadExpression{"2 + 3abc", 4, "malformed number"},
                                           BadExpression{"x $ 2", 2, "unexpected '$'"}),
                         [](const ::testing::TestParamInfo<BadExpression>& info) {
                           return "case_" + std::to_string(info.index);
                         });

TEST(Expression, ToStringRoundTrips) {
  for (const char* text :
       {"-x^2", "(a - b)*c", "a - (b - c)", "2^3^2", "(2^3)^2", "sin(x + y)/(1 + x)"}) {
    auto e = ParseExpression(text);
    auto again = ParseExpression(ToString(*e));
    EXPECT_EQ(ToString(*again), ToString(*e)) << text;
  }
  EXPECT_EQ(ToString(*ParseExpression("a - (b - c)")), "a - (b - c)");
  EXPECT_EQ(ToString(*ParseExpression("(2^3)^2")), "(2^3)^2");
}

}  // namespace
}  // namespace bifctl
