// Ensembles: results in input order and bit-identical for 1 and 2 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <stdexcept>

#include "bifctl/model/builtin.hpp"
#include "bifctl/simulate/ensemble.hpp"
#include "simulate_test_support.hpp"

namespace bifctl {
namespace {

std::vector<SimulationProblem> Hp115Problems(int count) {
  const ModelPtr model = LoadModel("hp115");
  auto driven = std::make_shared<const DrivenModel>(model);
  std::vector<SimulationProblem> problems;
  for (int k = 0; k < count; ++k) {
    SimulationProblem p{driven, OperatingPoint::Defaults(*model), {}};
    p.start.p[0] = 0.26 + 0.0005 * k;
    p.start.x[0] = 0.01 + 0.002 * k;
    problems.push_back(p);
  }
  return problems;
}

bool BitIdentical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(Ensemble, BitIdenticalForOneAndTwoThreadsAndInInputOrder) {
  const auto problems = Hp115Problems(12);
  SimulationOptions o;
  o.t_end = 60;
  o.output_step = 1;
  const auto one = SimulateEnsemble(problems, o, 1);
  const auto two = SimulateEnsemble(problems, o, 2);
  ASSERT_EQ(one.size(), problems.size());
  for (size_t k = 0; k < problems.size(); ++k) {
    EXPECT_TRUE(BitIdentical(one[k].states, two[k].states)) << k;
    EXPECT_TRUE(BitIdentical(one[k].x_final, two[k].x_final)) << k;
    EXPECT_EQ(one[k].stats.accepted_steps, two[k].stats.accepted_steps);
    // In input order: each result is the run of its own problem.
    EXPECT_EQ(one[k].states(0, 0), problems[k].start.x[0]);
  }
  // Different problems give different runs.
  EXPECT_NE(one[0].x_final[0], one[1].x_final[0]);
}

TEST(Ensemble, ParallelForVisitsEveryIndexOnceAndReportsProgress) {
  std::vector<std::atomic<int>> visits(1000);
  int64_t last = -1;
  ParallelFor(
      1000, 2, [&](int64_t i) { visits[i].fetch_add(1); }, [&](int64_t done) { last = done; });
  for (auto& v : visits) EXPECT_EQ(v.load(), 1);
  EXPECT_EQ(last, 1000);
}

TEST(Ensemble, ExceptionOfTheLowestIndexIsRethrown) {
  try {
    ParallelFor(100, 2, [](int64_t i) {
      if (i % 10 == 7) throw std::runtime_error(std::to_string(i));
    });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "7");
  }
}

}  // namespace
}  // namespace bifctl
