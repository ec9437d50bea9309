// Tapes: a product used once is fused into the sum or difference that takes
// it (one instruction, the same value and derivatives, either operand
// order), and a product used twice is left alone.
#include "bifctl/model/tape.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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

}  // namespace
}  // namespace bifctl
