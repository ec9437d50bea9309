// The fold of cycles born at a generalised Hopf point: the Bautin normal
// form, whose fold of cycles is known in closed form, and HP115 in
// (alpha, n3), where the prediction is of leading order.
#include <gtest/gtest.h>

#include <cmath>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/twoparam/generalised_hopf_cycles.hpp"
#include "test_support.hpp"
#include "twoparam_test_support.hpp"

namespace bifctl {
namespace {

using testing::DefaultsWith;

const CodimTwoPoint* FirstGh(const TwoParameterCurve& c) {
  for (const CodimTwoPoint& p : c.codim2)
    if (p.type == CodimTwoType::kGeneralisedHopf) return &p;
  return nullptr;
}

// mu and c in [-1, 1], steps of at most 0.02.
TwoParameterOptions UnitBox() { return testing::Box(-1, 1, -1, 1, 0.02); }

// z' = (mu + i) z + c |z|^2 z + d |z|^4 z: r' = r (mu + c r^2 + d r^4), so
// the orbits fold where c + 2 d r^2 = 0, at mu = c^2 / (4 d), with period
// 2 pi (the phase turns at rate 1).
TEST(FoldOfCyclesNearGH, BautinNormalFormInClosedForm) {
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
  const HopfNormalForm h = ComputeHopfNormalForm(*model, DefaultsWith(*model, "c", -0.5), 0);
  const TwoParameterCurve curve = ContinueHopfCurve(model, h, {0, 1}, UnitBox());
  const CodimTwoPoint* gh = FirstGh(curve);
  ASSERT_NE(gh, nullptr);
  FoldOfCyclesOptions options;
  options.offset = 0.1;
  const FoldOfCyclesNearGH f = FindFoldOfCyclesNearGeneralisedHopf(model, curve, *gh, options);
  ASSERT_TRUE(f.found) << f.note;
  const double c = f.second, d = -1.0;
  // l1 = 2 c > 0 opposes l2 = 4 d < 0: the fold lies at c > 0.
  EXPECT_GE(c, 0.1);
  EXPECT_LT(c, 0.15);
  EXPECT_NEAR(f.mu_c, 0.0, 1e-12);
  // The normal form is the model: the prediction is exact.
  EXPECT_NEAR(f.predicted, c * c / (4 * d), 1e-12);
  EXPECT_NEAR(f.first, c * c / (4 * d), 1e-9);
  EXPECT_NEAR(f.period, 2 * M_PI, 1e-8);
  // The orbit at the fold has radius sqrt(-c / (2 d)).
  ASSERT_FALSE(f.branch.special.empty());
  const CyclePoint& fold = f.branch.points[f.branch.special.front()];
  EXPECT_EQ(fold.type, CyclePointType::kFold);
  EXPECT_NEAR(fold.Amplitude(0), std::sqrt(-c / (2 * d)), 1e-6);
}

TEST(FoldOfCyclesNearGH, OnlyWhereL1OpposesL2) {
  // d > 0 turns the sides: the fold lies at c < 0.
  auto model = TextModel::LoadFile(testing::SourcePath("tests/models/bautin.toml"));
  OperatingPoint at = DefaultsWith(*model, "c", 0.5);
  at.p[model->info().ParameterIndex("d")] = 0.5;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 0);
  const TwoParameterCurve curve = ContinueHopfCurve(model, h, {0, 1}, UnitBox());
  const CodimTwoPoint* gh = FirstGh(curve);
  ASSERT_NE(gh, nullptr);
  FoldOfCyclesOptions options;
  options.offset = 0.1;
  const FoldOfCyclesNearGH f = FindFoldOfCyclesNearGeneralisedHopf(model, curve, *gh, options);
  ASSERT_TRUE(f.found) << f.note;
  EXPECT_LE(f.second, -0.1);
  EXPECT_NEAR(f.first, f.second * f.second / (4 * 0.5), 1e-9);
  // No Hopf point that far on the curve: said so.
  options.offset = 5.0;
  EXPECT_THROW(FindFoldOfCyclesNearGeneralisedHopf(model, curve, *gh, options), NumericalError);
}

// HP115's GH point in (alpha, n3) at n3 = -1.3486 (l2 > 0): the fold of
// cycles lies where l1 < 0, at larger n3, just below the Hopf point in
// alpha. The prediction is of leading order: its error against the cycles
// module must vanish linearly at the GH point.
TEST(FoldOfCyclesNearGH, Hp115) {
  const ModelPtr model = LoadModel("hp115");
  const ModelInfo& info = model->info();
  const int alpha = info.ParameterIndex("alpha"), n3 = info.ParameterIndex("n3");
  OperatingPoint at = OperatingPoint::Defaults(*model);
  at.p[alpha] = 0.275;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, alpha);
  TwoParameterOptions o;
  o.first_min = 0.05;
  o.first_max = 0.6;
  o.second_min = -10;
  o.second_max = 5;
  const TwoParameterCurve curve = ContinueHopfCurve(model, h, {alpha, n3}, o);
  const CodimTwoPoint* gh = FirstGh(curve);
  ASSERT_NE(gh, nullptr);
  // The relative error of the prediction at three distances from the GH
  // point: of first order, proportional to the distance (0.63 times it,
  // from 18% at 0.29 to 5.7% at 0.09).
  double errors[3], distances[3];
  int k = 0;
  for (double offset : {0.2, 0.1, 0.05}) {
    FoldOfCyclesOptions options;
    options.offset = offset;
    const FoldOfCyclesNearGH f = FindFoldOfCyclesNearGeneralisedHopf(model, curve, *gh, options);
    ASSERT_TRUE(f.found) << f.note;
    EXPECT_GT(f.second, -1.3485528644 + offset - 1e-9);
    const double predicted = f.predicted - f.mu_c, found = f.first - f.mu_c;
    EXPECT_LT(found, 0) << offset;  // below the Hopf point in alpha
    EXPECT_GT(predicted * found, 0) << predicted << " " << found;
    errors[k] = found / predicted - 1;
    distances[k] = f.second + 1.3485528644;
    ++k;
  }
  EXPECT_LT(errors[2], 0.06);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(errors[j] / distances[j], errors[2] / distances[2], 0.05 * errors[2] / distances[2])
        << j;
}

}  // namespace
}  // namespace bifctl
