// Tapes: a product used once is fused into the sum or difference that takes
// it (one instruction, the same value and derivatives, either operand
// order), and a product used twice is left alone.
#include "bifctl/model/tape.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bifctl/model/jet.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

int CountOf(const Tape& tape, OpCode op) {
  return static_cast<int>(std::count_if(tape.code().begin(), tape.code().end(),
                                        [op](const Instruction& in) { return in.op == op; }));
}

TEST(Tape, ProductsUsedOnceAreFusedWithTheSameValuesAndDerivatives) {
  auto model = testing::ModelFromText(R"toml(
[states]
a = 0.0
b = 0.0
c = 0.0
d = 0.0
e = 0.0
[equations]
a = "a - b*c"
b = "d*e - a"
c = "b + c*d"
d = "a*e + b*d"
e = "(a*b)*(a*b) + a*b"
)toml");
  const Tape& tape = model->tape();
  EXPECT_EQ(CountOf(tape, OpCode::kSubMul), 1);  // a - b*c
  EXPECT_EQ(CountOf(tape, OpCode::kMulSub), 1);  // d*e - a
  // b + c*d, a*e + b*d (one product absorbed), and in e the reused a*b is
  // not fused but the square is: a*b*(a*b) + a*b.
  EXPECT_EQ(CountOf(tape, OpCode::kMulAdd), 3);
  EXPECT_EQ(CountOf(tape, OpCode::kAdd) + CountOf(tape, OpCode::kSub), 0);

  const double x[5] = {1.5, -2.0, 0.75, 0.3, -1.25};
  double f[5];
  model->Evaluate(x, nullptr, nullptr, f);
  const double a = x[0], b = x[1], c = x[2], d = x[3], e = x[4];
  EXPECT_EQ(f[0], a - b * c);
  EXPECT_EQ(f[1], d * e - a);
  EXPECT_EQ(f[2], b + c * d);
  EXPECT_EQ(f[3], a * e + b * d);
  EXPECT_EQ(f[4], (a * b) * (a * b) + a * b);

  // d/db along the fused instructions.
  Dual xd[5], fd[5];
  for (int i = 0; i < 5; ++i) xd[i] = Dual(x[i]);
  xd[1][1] = 1.0;
  model->Evaluate(xd, nullptr, nullptr, fd);
  EXPECT_DOUBLE_EQ(fd[0][1], -c);
  EXPECT_DOUBLE_EQ(fd[1][1], 0.0);
  EXPECT_DOUBLE_EQ(fd[2][1], 1.0);
  EXPECT_DOUBLE_EQ(fd[3][1], d);
  EXPECT_DOUBLE_EQ(fd[4][1], 2 * a * b * a + a);
}

TEST(Tape, AnExponentFoldedToAnIntegerIsAnIntegerPower) {
  // x^(1+1) as x^2: repeated multiplication, defined for negative x (a
  // power through exp and log is NaN there).
  auto model = testing::ModelFromText(
      "[states]\nx = -1.5\ny = 2\n[equations]\nx = \"x^(1+1) - 4\"\ny = \"y^(2*1.5) + x^(1/2)\"\n");
  const Tape& tape = model->tape();
  EXPECT_EQ(CountOf(tape, OpCode::kPowInt), 2);    // x^(1+1), y^(2*1.5)
  EXPECT_EQ(CountOf(tape, OpCode::kPowConst), 1);  // x^(1/2) stays a real power
  const double x[2] = {-1.5, 2.0};
  double f[2];
  model->Evaluate(x, nullptr, nullptr, f);
  EXPECT_EQ(f[0], -1.5 * -1.5 - 4);
  Dual xd[2] = {Dual(-1.5), Dual(2.0)}, fd[2];
  xd[0][1] = 1.0;
  model->Evaluate(xd, nullptr, nullptr, fd);
  EXPECT_EQ(fd[0][1], 2 * -1.5);
}

TEST(Tape, DefinitionsCompiledInPlaceWithoutRecursion) {
  // d_i = d_{i+1} + 1 for 5,000 definitions, each given to the compiler as
  // an expression to compile where its symbol is (SymbolRef::kExpression).
  constexpr int kChain = 5000;
  std::vector<std::unique_ptr<Expression>> definitions;
  for (int i = 0; i < kChain; ++i) {
    definitions.push_back(ParseExpression("d" + std::to_string(i + 1) + " + 1"));
  }
  std::vector<int32_t> slot(kChain + 1, -1);
  int compiled = 0;
  SymbolResolver resolve = [&](const Expression& s) -> SymbolRef {
    if (s.name == "x") return {SymbolRef::Kind::kState, 0};
    const int i = std::stoi(s.name.substr(1));
    if (i == kChain) return {SymbolRef::Kind::kState, 0};
    if (slot[i] >= 0) return {SymbolRef::Kind::kSlot, slot[i]};
    return {SymbolRef::Kind::kExpression, 0, definitions[i].get(), &resolve, [&, i](int32_t s) {
              slot[i] = s;
              ++compiled;
            }};
  };
  TapeBuilder builder;
  const auto e = ParseExpression("d0 + d1 - x");
  builder.AddResult(builder.Compile(*e, resolve));
  EXPECT_EQ(compiled, kChain);  // each once: d1 is a slot the second time
  const Tape tape = builder.Finish();
  const double x = 0.5;
  std::vector<double> scratch(tape.code().size());
  tape.Run<double>(&x, nullptr, nullptr, scratch.data());
  EXPECT_EQ(scratch[tape.results()[0]], (x + kChain) + (x + kChain - 1) - x);
}

TEST(Tape, ALongSumRoundsAsTheLoopThatAddsItsTermsLeftToRight) {
  std::string text = "[states]\nx = 0.3\n[parameters]\n", sum;
  std::vector<double> a;
  for (int i = 0; i < 20000; ++i) {
    a.push_back(1.0 / (i + 3));
    text += fmt::format("a{} = {:.17g}\n", i, a.back());
    sum += fmt::format("{}a{}*x", i ? " + " : "", i);
  }
  auto model = testing::ModelFromText(text + "[equations]\nx = \"" + sum + "\"\n");
  std::vector<double> p = a;
  const double x = 0.3;
  double f;
  model->Evaluate(&x, p.data(), nullptr, &f);
  double expected = a[0] * x;
  for (size_t i = 1; i < a.size(); ++i) expected = expected + a[i] * x;
  EXPECT_EQ(f, expected);
}

}  // namespace
}  // namespace bifctl
