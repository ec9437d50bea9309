#include "bifctl/linalg/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

double Total(const Eigen::MatrixXd& cost, const std::vector<int>& match) {
  double total = 0;
  for (size_t i = 0; i < match.size(); ++i) total += cost(i, match[i]);
  return total;
}

bool IsPermutation(std::vector<int> match) {
  std::sort(match.begin(), match.end());
  for (size_t i = 0; i < match.size(); ++i)
    if (match[i] != static_cast<int>(i)) return false;
  return true;
}

TEST(Assignment, EqualsTheBestOfAllPermutations) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd cost(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) cost(i, j) = uniform(random);
      const std::vector<int> match = MinimumCostAssignment(cost);
      ASSERT_TRUE(IsPermutation(match));
      std::vector<int> p(n);
      std::iota(p.begin(), p.end(), 0);
      double best = std::numeric_limits<double>::infinity();
      do {
        best = std::min(best, Total(cost, p));
      } while (std::next_permutation(p.begin(), p.end()));
      EXPECT_NEAR(Total(cost, match), best, 1e-12) << "n = " << n;
    }
  }
}

TEST(Assignment, BeatsTheGreedyMatchWhereItFails) {
  // Greedy takes the smallest entry (0, 0) first and is then forced into
  // (1, 1) = 100; the optimum is the anti-diagonal, 2 + 2.
  Eigen::MatrixXd cost(2, 2);
  cost << 1, 2, 2, 100;
  const std::vector<int> match = MinimumCostAssignment(cost);
  EXPECT_EQ(match, (std::vector<int>{1, 0}));
}

TEST(Assignment, LargeProblemIsAPermutationNoWorseThanIdentity) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = 200;
  Eigen::MatrixXd cost(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) cost(i, j) = uniform(random);
  const std::vector<int> match = MinimumCostAssignment(cost);
  ASSERT_TRUE(IsPermutation(match));
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_LE(Total(cost, match), Total(cost, identity));
  // A shuffled diagonal of zeros is found exactly.
  std::vector<int> hidden(n);
  std::iota(hidden.begin(), hidden.end(), 0);
  std::shuffle(hidden.begin(), hidden.end(), random);
  Eigen::MatrixXd planted = cost.array() + 1.0;
  for (int i = 0; i < n; ++i) planted(i, hidden[i]) = 0.0;
  EXPECT_EQ(MinimumCostAssignment(planted), hidden);
}

TEST(Assignment, RejectsNonSquareAndNonFiniteCosts) {
  EXPECT_THROW(MinimumCostAssignment(Eigen::MatrixXd::Zero(2, 3)), InputError);
  Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(2, 2);
  cost(1, 0) = std::nan("");
  EXPECT_THROW(MinimumCostAssignment(cost), InputError);
  EXPECT_TRUE(MinimumCostAssignment(Eigen::MatrixXd(0, 0)).empty());
}

}  // namespace
}  // namespace bifctl
