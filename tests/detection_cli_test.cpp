// The detection and verdict defects of the hardening issue, as a user meets
// them on the command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::RunBifctl;
using testing::SourcePath;

std::string Model(const std::string& name) { return SourcePath("tests/models/" + name); }

// No NaN or Inf in any form a formatter prints them.
void ExpectNoNonFinite(const std::string& text) {
  static const std::regex non_finite(
      R"((^|[^A-Za-z_])(-?nan|-?inf|NaN|Inf|Infinity)([^A-Za-z_]|$))");
  EXPECT_FALSE(std::regex_search(text, non_finite)) << text;
}

TEST(DetectionCli, HopfPointOnTheRangeBoundIsReportedFromEitherSide) {
  for (const char* range : {"--from 1 --to 2", "--from 2 --to 1", "--from 2 --to 3"}) {
    const auto r = RunBifctl(std::string("hopf brusselator --set a=1 --param b ") + range +
                             " --no-sensitivity --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("Hopf point HB1: b = 2\n"), std::string::npos) << range << r.output;
    EXPECT_EQ(r.output.find("HB2"), std::string::npos) << r.output;
  }
}

TEST(DetectionCli, CloseHopfPointsAtDefaultSteps) {
  for (const char* delta : {"1e-4", "1e-5", "1e-6"}) {
    const auto r = RunBifctl("continue " + Model("hopf_pair.toml") + " --set delta=" + delta +
                             " --param mu --from 0.31 --to 0 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("HB1"), std::string::npos) << delta << r.output;
    EXPECT_NE(r.output.find("HB2"), std::string::npos) << delta << r.output;
    EXPECT_EQ(r.output.find("HB3"), std::string::npos) << delta << r.output;
  }
}

TEST(DetectionCli, OrbitsOfAHopfPointOnASaddleAreUnstableInTextAndJson) {
  const std::string json_path = ::testing::TempDir() + "/hopf_saddle.json";
  const auto r = RunBifctl("hopf " + Model("hopf_saddle.toml") +
                           " --param mu --at 0 --no-sensitivity --json " + json_path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("supercritical in the centre manifold, but the orbits are unstable: "
                          "the equilibrium has 1 other unstable eigenvalue"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("'safe'"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(testing::ReadFile(json_path));
  const auto& h = j["hopf_points"][0];
  EXPECT_EQ(h["orbit_stability"], "unstable");
  EXPECT_EQ(h["other_unstable_count"], 1);
  EXPECT_EQ(h["criticality"], "supercritical");
}

TEST(DetectionCli, NormalisingStateWithoutComponentIsReplacedAndSaid) {
  const auto r =
      RunBifctl("hopf " + Model("hopf_offset.toml") + " --param mu --at 0 --no-sensitivity");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("r has no component in z: normalised on x"), std::string::npos)
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\n  beta2\s+-2\s)"))) << r.output;
}

TEST(DetectionCli, DegenerateHopfPointPrintsNoVerdictNoNanNoInf) {
  const std::string json_path = ::testing::TempDir() + "/bautin.json";
  {
    const auto r = RunBifctl("hopf " + Model("bautin.toml") +
                             " --set c=0 --param mu --at 0 --json " + json_path);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("degenerate: beta2 = 0 within rounding"), std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("supercritical"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("subcritical"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("predicted orbits: none"), std::string::npos) << r.output;
    ExpectNoNonFinite(r.output);
    const std::string json = testing::ReadFile(json_path);
    ExpectNoNonFinite(json);
    const auto j = nlohmann::json::parse(json);
    EXPECT_EQ(j["hopf_points"][0]["criticality"], "degenerate");
    EXPECT_FALSE(j["hopf_points"][0].contains("mu2"));
    // The next order decides: l2 = 4 d = -4 (d = -1, the file's default).
    EXPECT_NEAR(j["hopf_points"][0]["degenerate"]["l2"].get<double>(), -4.0, 1e-10);
    EXPECT_NEAR(j["hopf_points"][0]["degenerate"]["l1"].get<double>(), 0.0, 1e-12);
    EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(l2 \(second Lyapunov\)\s+-4\s)")))
        << r.output;
    EXPECT_NE(r.output.find("l2 < 0: at this point the onset is soft"), std::string::npos)
        << r.output;
  }
  {
    // d > 0: a hard onset, said so; on a branch the one-line form.
    const auto r = RunBifctl("continue " + Model("bautin.toml") +
                             " --set c=0 --set d=0.5 --param mu --from -0.5 --to 0.5 --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("degenerate: l2 = 2; l2 > 0: at this point the onset is hard"),
              std::string::npos)
        << r.output;
    ExpectNoNonFinite(r.output);
  }
  // Tiny but exact (no cancellation): the cubic normal form's verdict, and
  // still nothing that is not a number.
  const auto r = RunBifctl("hopf " + Model("bautin.toml") + " --set c=1e-13 --param mu --at 0");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("subcritical (unstable orbits"), std::string::npos) << r.output;
  ExpectNoNonFinite(r.output);
}

TEST(DetectionCli, NoFalseFoldOnTheSwitchedBranchOfAPitchfork) {
  const std::string model = ::testing::TempDir() + "/pitchfork.toml";
  {
    std::ofstream out(model);
    out << "[states]\nx = 0.0\ny = 0.0\n[parameters]\nmu = -0.5\n[equations]\n"
           "x = \"mu*x - x^3\"\ny = \"-2*y + x^2\"\n";
  }
  const auto r =
      RunBifctl("continue " + model + " --param mu --from -0.5 --to 0.5 --switch --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("BP1"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("LP"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Secondary branch 2"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace bifctl
