// Inputs driven by feedback laws and signals: the closed loop is a Model with
// exact derivatives (state Jacobian f_x + f_u du/dx, time derivative).
#include <gtest/gtest.h>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/simulate/driven_model.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

TEST(DrivenModel, FeedbackJacobianIsFxPlusFuTimesTheLawGradient) {
  const ModelPtr hp115 = LoadModel("hp115");
  const ModelInfo info = DrivenModel::MakeInfo(hp115->info());
  EXPECT_EQ(info.parameters.back().name, "t");
  std::vector<InputSource> sources(2);
  sources[1] = ParseInputAssignment(info, "dCn=-0.3*p + 2*beta^3", "--input").second;
  const DrivenModel closed(hp115, sources);
  OperatingPoint at = OperatingPoint::Defaults(*hp115);
  at.x << 0.1, 0.2, -0.05, 0.3;
  OperatingPoint open_at = at;
  open_at.u[1] = -0.3 * 0.2 + 2 * 0.001;
  OperatingPoint closed_at = at;
  closed_at.p.conservativeResize(closed_at.p.size() + 1);
  closed_at.p[closed_at.p.size() - 1] = 0.0;
  EXPECT_LT((Rhs(closed, closed_at) - Rhs(*hp115, open_at)).norm(), 1e-15);
  Eigen::RowVectorXd gradient = Eigen::RowVectorXd::Zero(4);
  gradient[0] = 6 * 0.1 * 0.1;
  gradient[1] = -0.3;
  const Eigen::MatrixXd expected =
      StateJacobian(*hp115, open_at) + InputJacobian(*hp115, open_at).col(1) * gradient;
  EXPECT_LT((StateJacobian(closed, closed_at) - expected).norm(), 1e-13 * expected.norm());
  EXPECT_TRUE(closed.drives_inputs());
  EXPECT_FALSE(closed.time_dependent());
}

TEST(DrivenModel, SignalsDependOnTimeWithExactRate) {
  auto model =
      testing::ModelFromText("[states]\nx = 0\n[inputs]\nu = 0\n[equations]\nx = \"2*u\"\n");
  const ModelInfo info = DrivenModel::MakeInfo(model->info());
  std::vector<InputSource> sources(1);
  sources[0] =
      ParseInputAssignment(info, "u=sweep(duration=10, f0=0.5, f1=0.5, amplitude=1)", "--input")
          .second;
  const DrivenModel driven(model, sources);
  EXPECT_TRUE(driven.time_dependent());
  OperatingPoint at = OperatingPoint::Defaults(driven);
  at.p[driven.time_index()] = 0.3;
  // f = 2 sin(pi t), df/dt = 2 pi cos(pi t).
  EXPECT_NEAR(Rhs(driven, at)[0], 2 * std::sin(M_PI * 0.3), 1e-15);
  EXPECT_NEAR(ParameterDerivative(driven, at, driven.time_index())[0],
              2 * M_PI * std::cos(M_PI * 0.3), 1e-13);
  EXPECT_EQ(driven.Breakpoints(0, 20), std::vector<double>({10.0}));
}

TEST(DrivenModel, TimeIsNamedTimeWhenTheModelHasAT) {
  auto model = testing::ModelFromText("[states]\nt = 0\n[equations]\nt = \"1\"\n");
  EXPECT_EQ(DrivenModel::TimeName(model->info()), "time");
}

TEST(DrivenModel, AssignmentErrors) {
  const ModelInfo info = DrivenModel::MakeInfo(LoadModel("hp115")->info());
  auto message = [&](const std::string& text) {
    try {
      ParseInputAssignment(info, text, "--input");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("dCm=1").find("unknown input 'dCm'"), std::string::npos);
  EXPECT_NE(message("beta=1").find("is a state, not an input"), std::string::npos);
  EXPECT_NE(message("dCn").find("expects name=value"), std::string::npos);
  EXPECT_NE(message("dCn=2*bta").find("unknown symbol 'bta', did you mean 'beta'?"),
            std::string::npos);
  EXPECT_NE(message("dCn=2*dCl").find("'dCl' is an input of the model"), std::string::npos);
  EXPECT_NE(message("dCn=2*(beta").find("'(' is never closed"), std::string::npos);
  const auto [index, constant] = ParseInputAssignment(info, "dCn=2deg", "--input");
  EXPECT_EQ(index, 1);
  EXPECT_EQ(constant.kind, InputSource::Kind::kConstant);
  EXPECT_NEAR(constant.constant, 2 * M_PI / 180, 1e-16);
}

}  // namespace
}  // namespace bifctl
