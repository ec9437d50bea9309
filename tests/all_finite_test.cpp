#include "bifctl/linalg/all_finite.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace bifctl {
namespace {

TEST(AllFinite, OneNaNOrInfinityAnywhereMakesItFalse) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(7, 33);
  EXPECT_TRUE(AllFinite(m));
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int i : {0, 100, 230}) {
      Eigen::MatrixXd copy = m;
      copy(i % 7, i / 7) = bad;
      EXPECT_FALSE(AllFinite(copy)) << bad << " at " << i;
    }
  }
  // +inf and -inf together (their sum is NaN).
  m(0, 0) = std::numeric_limits<double>::infinity();
  m(1, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(AllFinite(m));
  EXPECT_TRUE(AllFinite(Eigen::VectorXd::Zero(0)));
  // Finite entries that add up beyond the largest double read as not finite.
  EXPECT_FALSE(AllFinite(Eigen::VectorXd::Constant(2, std::numeric_limits<double>::max())));
}

}  // namespace
}  // namespace bifctl
