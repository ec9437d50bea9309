#include "bifctl/continuation/eigenvalue_tracking.hpp"

#include <gtest/gtest.h>

namespace bifctl {
namespace {

using Complex = std::complex<double>;

Eigen::VectorXcd Values(std::initializer_list<Complex> list) {
  Eigen::VectorXcd v(list.size());
  int i = 0;
  for (const Complex& z : list) v[i++] = z;
  return v;
}

TEST(EigenvalueTracking, FollowsEigenvaluesByTheirPredictedMotion) {
  // Two pairs moving fast in opposite directions: at the end each lies
  // nearer to where the other started, but exactly where its own rate took
  // it.
  const double h = 0.1;
  const Eigen::VectorXcd start = Values({{-0.1, 1.0}, {-0.1, -1.0}, {0.1, 1.05}, {0.1, -1.05}});
  const Eigen::VectorXcd rate = Values({{2.0, 0.0}, {2.0, 0.0}, {-2.0, 0.0}, {-2.0, 0.0}});
  const Eigen::VectorXcd end = start + h * rate;
  const EigenvalueMatch m = MatchEigenvalues(start, rate, end, rate, h);
  EXPECT_EQ(m.end_of, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FALSE(m.ambiguous);
  // Listed in another order at the end: the same matching.
  const Eigen::VectorXcd shuffled = Values({end[3], end[0], end[2], end[1]});
  const Eigen::VectorXcd shuffled_rate = Values({rate[3], rate[0], rate[2], rate[1]});
  const EigenvalueMatch s = MatchEigenvalues(start, rate, shuffled, shuffled_rate, h);
  EXPECT_EQ(s.end_of, (std::vector<int>{1, 3, 2, 0}));
}

TEST(EigenvalueTracking, NearestNeighbourWouldBeWrongWhereTheAssignmentIsRight) {
  // a goes to a', b to b'; greedy would take the closest pair (b, a') first.
  const double h = 1.0;
  const Eigen::VectorXcd start = Values({{0.0, 0.0}, {1.0, 0.0}});
  const Eigen::VectorXcd end = Values({{1.1, 0.0}, {2.3, 0.0}});
  const Eigen::VectorXcd start_rate = Values({{1.0, 0.0}, {1.2, 0.0}});
  const Eigen::VectorXcd end_rate = Values({{1.1, 0.0}, {1.3, 0.0}});
  const EigenvalueMatch m = MatchEigenvalues(start, start_rate, end, end_rate, h);
  EXPECT_EQ(m.end_of, (std::vector<int>{0, 1}));
}

TEST(EigenvalueTracking, AmbiguousWhenAnAlternativeAcrossTheAxisIsNearlyAsGood) {
  // No rates: two eigenvalues either side of the axis, as far from each
  // other as each from the axis; at the end each has crossed, or they have
  // swapped places. The step cannot tell.
  const Eigen::VectorXcd start = Values({{-0.01, 1.0}, {0.01, 1.02}});
  const Eigen::VectorXcd end = Values({{0.01, 1.0}, {-0.01, 1.02}});
  const Eigen::VectorXcd zero = Eigen::VectorXcd::Zero(2);
  EXPECT_TRUE(MatchEigenvalues(start, zero, end, zero, 0.1).ambiguous);
  // The same on one side of the axis is harmless.
  const Eigen::VectorXcd same = Values({{-0.02, 1.0}, {-0.01, 1.0001}});
  const Eigen::VectorXcd same_end = Values({{-0.01, 1.0}, {-0.02, 1.0001}});
  EXPECT_FALSE(MatchEigenvalues(same, zero, same_end, zero, 0.1).ambiguous);
  // Conjugates and repeated eigenvalues never make a matching ambiguous.
  const Eigen::VectorXcd pair = Values({{0.5, 1.0}, {0.5, -1.0}, {0.5, 1.0}, {0.5, -1.0}});
  EXPECT_FALSE(
      MatchEigenvalues(pair, Eigen::VectorXcd::Zero(4), pair, Eigen::VectorXcd::Zero(4), 0.1)
          .ambiguous);
}

TEST(EigenvalueTracking, NonFiniteInputIsAmbiguousNotACrash) {
  const Eigen::VectorXcd start = Values({{0.0, 1.0}});
  const Eigen::VectorXcd bad = Values({{std::nan(""), 0.0}});
  const EigenvalueMatch m =
      MatchEigenvalues(start, Eigen::VectorXcd::Zero(1), bad, Eigen::VectorXcd::Zero(1), 0.1);
  EXPECT_TRUE(m.ambiguous);
  EXPECT_EQ(m.end_of, (std::vector<int>{0}));
}

}  // namespace
}  // namespace bifctl
