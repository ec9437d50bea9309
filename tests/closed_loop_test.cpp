#include "bifctl/control/closed_loop.hpp"

#include <gtest/gtest.h>

#include <random>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/control/design.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

// A designed law, its closed loop as a Model, and the closed-loop model
// file: the file (parsed from text) and the Model agree everywhere.
void ExpectFileMatchesModel(const HopfDesign& d) {
  const auto source = TextModel::LoadFile(testing::SourcePath("models/hp115.toml"));
  ClosedLoopFile file;
  file.open_loop = &source->source();
  file.law = &d.law;
  file.washout_states = d.washout_states;
  file.washout_d = d.washout_d;
  file.comment = "test";
  const auto text_model = TextModel::LoadString(WriteClosedLoopToml(file), "closed.toml");
  const ClosedLoopModel closed(d.design_model, d.law);
  const ModelInfo& a = text_model->info();
  const ModelInfo& b = closed.info();
  ASSERT_EQ(a.state_count(), b.state_count());
  // The file drops the driven inputs and adds gains (and ref_) as parameters.
  EXPECT_EQ(a.input_count(), b.input_count() - static_cast<int>(d.law.inputs.size()));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> x(a.state_count());
    for (double& v : x) v = u(rng);
    std::vector<double> pa = a.DefaultParameters(), pb = b.DefaultParameters();
    pa[0] = pb[0] = 0.27;
    std::vector<double> ua(a.input_count(), 0.0), ub(b.input_count(), 0.0);
    std::vector<double> fa(x.size()), fb(x.size());
    text_model->Evaluate(x.data(), pa.data(), ua.data(), fa.data());
    closed.Evaluate(x.data(), pb.data(), ub.data(), fb.data());
    for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(fa[i], fb[i], 1e-12 * (1 + std::abs(fb[i])));
  }
}

DesignOptions CubicAndQuadratic(double target) {
  DesignOptions o;
  o.inputs = {"dCn", "dCl"};
  o.goal.beta2 = target;
  return o;
}

TEST(ClosedLoop, ModelFileMatchesClosedLoopModel) {
  auto model = LoadModel("hp115");
  OperatingPoint guess = testing::DefaultsWith(*model, "alpha", 0.275);
  ExpectFileMatchesModel(DesignHopfControl(model, guess, 0, CubicAndQuadratic(-8.0)));
}

TEST(ClosedLoop, WashoutModelFileMatchesAugmentedClosedLoop) {
  auto model = LoadModel("hp115");
  DesignOptions o = CubicAndQuadratic(-8.0);
  o.measured = {"beta", "p"};
  o.washout = 0.7;
  ExpectFileMatchesModel(
      DesignHopfControl(model, testing::DefaultsWith(*model, "alpha", 0.275), 0, o));
}

// The math notes' washout check: HP115 with a constant rolling-moment offset
// (the equilibrium leaves the origin). After a 10% change of V made after
// the design, the plain law (referenced to the design equilibrium) shifts
// the equilibrium, the washout law does not, and the washout closed loop
// keeps a supercritical Hopf point.
TEST(ClosedLoop, WashoutLawKeepsMovedEquilibriaAndTheSupercriticalHopfPoint) {
  auto model = LoadModel("hp115");
  OperatingPoint at = testing::DefaultsWith(*model, "alpha", 0.275);
  at.u[model->info().InputIndex("dCl")] = 0.01;
  DesignOptions o;
  o.inputs = {"dCn"};
  o.measured = {"beta", "p"};
  o.terms = {TermKind::kQuadratic, TermKind::kCubic};
  o.goal.beta2 = -8.0;
  const HopfDesign plain = DesignHopfControl(model, at, 0, o);
  o.washout = 0.5;
  const HopfDesign washout = DesignHopfControl(model, at, 0, o);
  ASSERT_EQ(plain.status, DesignStatus::kSolved);
  ASSERT_EQ(washout.status, DesignStatus::kSolved);
  ASSERT_GT(std::abs(plain.open_loop.point.x[0]), 1e-4);  // beta != 0 at the design point

  OperatingPoint moved = at;
  moved.p[0] = plain.open_loop.mu_c - 0.01;
  moved.p[model->info().ParameterIndex("V")] *= 1.1;
  const EquilibriumResult open = SolveEquilibrium(*model, moved);
  ASSERT_TRUE(open.converged());
  // Plain law: the closed-loop equilibrium is no longer the open-loop one.
  const auto plain_closed = std::make_shared<ClosedLoopModel>(model, plain.law);
  EXPECT_GT(Rhs(*plain_closed, open.point).norm(), 1e-8);
  OperatingPoint plain_guess = open.point;
  const EquilibriumResult shifted = SolveEquilibrium(*plain_closed, plain_guess);
  ASSERT_TRUE(shifted.converged());
  const double shift = (shifted.point.x - open.point.x).norm();
  EXPECT_GT(shift, 1e-6);
  // Washout law: the open-loop equilibrium (with z = x/d) is an equilibrium.
  const auto washout_closed = std::make_shared<ClosedLoopModel>(washout.design_model, washout.law);
  OperatingPoint augmented = open.point;
  augmented.x = static_cast<const WashoutModel&>(*washout.design_model).Augment(open.point.x, 0.5);
  augmented.p.conservativeResize(augmented.p.size() + 1);
  augmented.p[augmented.p.size() - 1] = 0.5;
  EXPECT_LT(Rhs(*washout_closed, augmented).norm(), 1e-12);
  const EquilibriumResult kept = SolveEquilibrium(*washout_closed, augmented);
  ASSERT_TRUE(kept.converged());
  EXPECT_LT((kept.point.x.head(4) - open.point.x).norm(), 1e-3 * shift);
  // ... and keeps a supercritical Hopf point at the changed V.
  const HopfNormalForm h = ComputeHopfNormalForm(*washout_closed, augmented, 0);
  EXPECT_NE(h.mu_c, washout.open_loop.mu_c);
  EXPECT_LT(h.beta2, 0.0);
}

}  // namespace
}  // namespace bifctl
