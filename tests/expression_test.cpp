#include "bifctl/model/expression.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "bifctl/model/input_limits.hpp"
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

std::string Repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// The offset of the error for `text`, -1 without one.
int ErrorOffset(const std::string& text, std::string* message = nullptr) {
  try {
    ParseExpression(text);
  } catch (const ExpressionError& e) {
    if (message) *message = e.what();
    return e.offset;
  }
  return -1;
}

TEST(ExpressionLimits, NestingUpToTheLimitAndAClearErrorBeyond) {
  const int n = kMaxExpressionDepth;
  EXPECT_DOUBLE_EQ(Eval(Repeat("(", n) + "x" + Repeat(")", n)), 0.5);
  std::string message;
  EXPECT_EQ(ErrorOffset(Repeat("(", n + 1) + "x" + Repeat(")", n + 1), &message), n);
  EXPECT_EQ(message,
            "the expression nests deeper than 256 levels (parentheses, function calls, unary "
            "minus signs and the exponents of ^ each open one)");
  EXPECT_EQ(ErrorOffset(Repeat("(", 20000) + "x" + Repeat(")", 20000)), n);
  // Unary minus signs: 256 levels; an even number of them is the identity.
  EXPECT_DOUBLE_EQ(Eval(Repeat("-", n) + "x"), 0.5);
  EXPECT_EQ(ErrorOffset(Repeat("-", 1000000) + "x"), n);
  EXPECT_EQ(ErrorOffset(Repeat("- ", n + 1) + "x"), 2 * n);
  // A unary plus changes nothing and opens no level.
  EXPECT_DOUBLE_EQ(Eval(Repeat("+", 500000) + "x"), 0.5);
  // Calls and powers.
  EXPECT_EQ(ErrorOffset(Repeat("sin(", 100000) + "x" + Repeat(")", 100000)), 4 * n);
  std::string tower = "x";
  for (int i = 0; i < 200000; ++i) tower += "^x";
  EXPECT_EQ(ErrorOffset(tower), 2 * n + 1);
  std::string fine = "x";
  for (int i = 0; i < n; ++i) fine += "^1";
  EXPECT_DOUBLE_EQ(Eval(fine), 0.5);
}

TEST(ExpressionLimits, LongExpressionsAreRefused) {
  std::string message;
  EXPECT_EQ(ErrorOffset(std::string(kMaxExpressionBytes + 1, ' ') + "x", &message), 0);
  EXPECT_EQ(message, "the expression is 1048578 bytes long, longer than the limit of 1 MiB");
}

TEST(Expression, FlatSumsAndProductsAreOneNodeEvaluatedLeftToRight) {
  std::string sum = "x", product = "x";
  double expected_sum = 0.5, expected_product = 0.5;
  for (int i = 1; i < 20000; ++i) {
    const double c = 1.0 + i * 1e-7;
    sum += (i % 3 ? " + " : " - ") + fmt::format("{:.17g}", c) + "*y";
    expected_sum = i % 3 ? expected_sum + c * -1.25 : expected_sum - c * -1.25;
    product += "*1.0000001";
    expected_product *= 1.0000001;
  }
  const auto e = ParseExpression(sum);
  EXPECT_EQ(e->kind, Expression::Kind::kSum);
  EXPECT_EQ(e->args.size(), 20000u);
  EXPECT_EQ(e->ops.substr(0, 4), "+++-");
  EXPECT_EQ(Eval(sum), expected_sum);  // bitwise: the same order of operations
  const auto p = ParseExpression(product);
  EXPECT_EQ(p->kind, Expression::Kind::kProduct);
  EXPECT_EQ(p->args.size(), 20000u);
  // Constant factors are folded first ((c*...*c)*x), then times x.
  double constants = 1.0000001;
  for (int i = 2; i < 20000; ++i) constants *= 1.0000001;
  EXPECT_EQ(Eval(product), constants * 0.5);
  (void)expected_product;
}

TEST(Expression, TheWalkersDoNotRecurseOnADeepTreeBuiltByHand) {
  // 1,000,000 nested negations (deeper than the parser allows): collected
  // and freed without recursion.
  auto e = std::make_unique<Expression>();
  e->kind = Expression::Kind::kSymbol;
  e->name = "x";
  for (int i = 0; i < 1000000; ++i) {
    auto negate = std::make_unique<Expression>();
    negate->kind = Expression::Kind::kNegate;
    negate->args.push_back(std::move(e));
    e = std::move(negate);
  }
  std::vector<const Expression*> symbols;
  CollectSymbols(*e, &symbols);
  ASSERT_EQ(symbols.size(), 1u);
  EXPECT_EQ(symbols[0]->name, "x");
  TapeBuilder builder;
  builder.AddResult(builder.Compile(*e, [](const Expression&) {
    return SymbolRef{SymbolRef::Kind::kState, 0};
  }));
  const Tape tape = builder.Finish();
  const double x = 0.25;
  std::vector<double> scratch(tape.code().size());
  tape.Run<double>(&x, nullptr, nullptr, scratch.data());
  EXPECT_EQ(scratch[tape.results()[0]], 0.25);  // an even number of signs
  e.reset();
}

TEST(Expression, SymbolsAreCollectedLeftToRight) {
  const auto e = ParseExpression("a + b*sin(c - d)^e/f");
  std::vector<const Expression*> symbols;
  CollectSymbols(*e, &symbols);
  std::string names;
  for (const Expression* s : symbols) names += s->name;
  EXPECT_EQ(names, "abcdef");
  EXPECT_EQ(symbols[3]->offset, 14);  // d
}

TEST(Expression, NonAsciiAndControlCharactersAreNamedWhole) {
  std::string message;
  EXPECT_EQ(ErrorOffset("x + \xce\xb9", &message), 4);
  EXPECT_EQ(message, "unexpected '\xce\xb9' where an operand was expected");
  EXPECT_EQ(ErrorOffset("x \x07", &message), 2);
  EXPECT_EQ(message, "unexpected U+0007 after a complete expression");
  EXPECT_EQ(ErrorOffset("\xff", &message), 0);
  EXPECT_EQ(message, "unexpected byte 0xFF where an operand was expected");
}

}  // namespace
}  // namespace bifctl
