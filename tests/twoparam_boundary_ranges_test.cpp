// The values of the second parameter over which a map's boundary is safe or
// dangerous: interval arithmetic, and HP115's map in (alpha, n3), whose
// single Hopf curve changes from dangerous to safe at its GH point.
#include <gtest/gtest.h>

#include "bifctl/model/builtin.hpp"
#include "bifctl/twoparam/boundary_ranges.hpp"

namespace bifctl {
namespace {

TEST(BoundaryRanges, SubtractCutsHolesAndDropsPiecesOfZeroLength) {
  const std::vector<ParameterInterval> a = {{0, 10}, {20, 30}};
  const std::vector<ParameterInterval> b = {{2, 3}, {9, 21}, {25, 25}, {29, 40}};
  const std::vector<ParameterInterval> d = Subtract(a, b);
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].low, 0);
  EXPECT_EQ(d[0].high, 2);
  EXPECT_EQ(d[1].low, 3);
  EXPECT_EQ(d[1].high, 9);
  EXPECT_EQ(d[2].low, 21);
  EXPECT_EQ(d[2].high, 25);
  EXPECT_EQ(d[3].low, 25);
  EXPECT_EQ(d[3].high, 29);
  // Intervals that only touch leave each other whole.
  const auto touching = Subtract({{0, 1}}, {{1, 2}, {-1, 0}});
  ASSERT_EQ(touching.size(), 1u);
  EXPECT_EQ(touching[0].low, 0);
  EXPECT_EQ(touching[0].high, 1);
  EXPECT_TRUE(Subtract({{0, 1}}, {{-1, 2}}).empty());
  EXPECT_TRUE(Subtract({}, {{0, 1}}).empty());
}

TEST(BoundaryRanges, Hp115IsDangerousBelowTheGeneralisedHopfPointInN3AndSafeAbove) {
  const ModelPtr model = LoadModel("hp115");
  const ModelInfo& info = model->info();
  BoundaryMapOptions options;
  options.curves.first_min = 0.05;
  options.curves.first_max = 0.6;
  options.curves.second_min = -10;
  options.curves.second_max = 5;
  options.sweep.initial_step = 0.01;
  options.sweep.max_step = 0.05;
  const BoundaryMap map =
      ComputeBoundaryMap(model, OperatingPoint::Defaults(*model),
                         {info.ParameterIndex("alpha"), info.ParameterIndex("n3")}, options);
  const BoundaryRanges r = SecondParameterRanges(map);
  // The GH point of the Hopf curve (docs/hp115.md: beta2 affine in n3).
  constexpr double kGh = -1.3485528644;
  ASSERT_EQ(r.dangerous.size(), 1u);
  EXPECT_NEAR(r.dangerous[0].low, -10, 1e-12);
  EXPECT_NEAR(r.dangerous[0].high, kGh, 1e-8);
  ASSERT_EQ(r.safe.size(), 1u);
  EXPECT_NEAR(r.safe[0].low, kGh, 1e-8);
  EXPECT_NEAR(r.safe[0].high, 5, 1e-12);
  // They meet at the GH point only: the safe stretch is safe only.
  ASSERT_EQ(r.safe_only.size(), 1u);
  EXPECT_EQ(r.safe_only[0].low, r.safe[0].low);
  EXPECT_EQ(r.safe_only[0].high, r.safe[0].high);
  // No cover of a kind the map does not have.
  EXPECT_TRUE(SecondParameterCover(map, BoundaryKind::kNeutralSaddle).empty());
}

}  // namespace
}  // namespace bifctl
