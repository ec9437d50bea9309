// The command line as a user runs it: exit codes, messages, output files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;
constexpr auto RunBifctl = testing::RunBifctl;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bifctl_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  static std::string Read(const std::string& path) { return testing::ReadFile(path); }
  fs::path dir_;
};

TEST_F(CliTest, HopfMainJobOnHp115WritesJsonAndCsv) {
  const Result r = RunBifctl("hopf hp115 --param alpha --from 0.05 --to 0.6 --json " +
                             Path("out.json") + " --csv " + Path("out.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Hopf point HB1: alpha = 0.2753014971"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("supercritical"), std::string::npos);
  EXPECT_NE(r.output.find("Sensitivity"), std::string::npos);
  const auto j = nlohmann::json::parse(Read(Path("out.json")));
  const auto& hopf = j["branches"][0]["normal_forms"][0];
  EXPECT_EQ(hopf["type"], "HB");
  EXPECT_NEAR(hopf["beta2"].get<double>(), -2.5548, 1e-4);
  EXPECT_NEAR(hopf["mu_c"].get<double>(), 0.2753014971813611, 1e-12);
  EXPECT_NEAR(hopf["r"]["beta"]["re"].get<double>(), 1.0, 1e-15);
  // n3 row: beta2 linear in n3 with slope -0.639 (the math notes' figure).
  bool found = false;
  for (const auto& row : j["sensitivity"][0]) {
    if (row["parameter"] == "n3") {
      found = true;
      EXPECT_NEAR(row["dbeta2"].get<double>(), -0.6389, 1e-3);
      EXPECT_NEAR(row["d2beta2"].get<double>(), 0.0, 1e-4);
      EXPECT_NEAR(row["dmu_c"].get<double>(), 0.0, 1e-12);
    }
  }
  EXPECT_TRUE(found);
  const std::string csv = Read(Path("out.csv"));
  EXPECT_EQ(csv.rfind("index,type,alpha,beta,p,r,phi,norm", 0), 0u) << csv.substr(0, 80);
  EXPECT_NE(csv.find(",HB,0.27530149718"), std::string::npos);
}

TEST_F(CliTest, SetAcceptsDegreesAndRefinesHopfNearAValue) {
  const Result r = RunBifctl("hopf " + testing::SourcePath("models/hp115.toml") +
                             " --param alpha --at 16deg --set n3=-10 --no-sensitivity");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("subcritical"), std::string::npos) << r.output;
}

TEST_F(CliTest, InfoAndEquilibrium) {
  Result r = RunBifctl("info hp115");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("qbar_factor"), std::string::npos);
  r = RunBifctl("equilibrium brusselator --set a=2 --set b=3 --x0 x=1.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("converged"), std::string::npos);
  EXPECT_NE(r.output.find("1.5"), std::string::npos);  // y = b/a
}

// A run declares only the command it names; help, --version and a name
// that is no command still see all of them.
TEST_F(CliTest, HelpListsEveryCommandAndEachCommandKeepsItsOptions) {
  Result r = RunBifctl("--help");
  ASSERT_EQ(r.exit_code, 0);
  for (const char* name : {"info", "equilibrium", "continue", "hopf", "curve", "map", "cycles",
                           "simulate", "basin", "design", "trim", "report"})
    EXPECT_NE(r.output.find(std::string("  ") + name), std::string::npos) << name;
  r = RunBifctl("cycles --help");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--ntst"), std::string::npos);
  EXPECT_EQ(r.output.find("--target-beta2"), std::string::npos);  // design's, not declared
  r = RunBifctl("--version");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("bifctl 0.1.0"), std::string::npos);
  r = RunBifctl("cycle hp115");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("error"), std::string::npos);
}

TEST_F(CliTest, ContinueWithBranchSwitchingOnLorenz) {
  const Result r = RunBifctl(
      "continue lorenz --param rho --from 0.5 --to 30 --x0 x=0 "
      "--x0 y=0 --x0 z=0 --ds-max 0.5 --switch --json " +
      Path("l.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("BP1"), std::string::npos);
  EXPECT_NE(r.output.find("pitchfork"), std::string::npos);
  EXPECT_NE(r.output.find("Secondary branch"), std::string::npos);
  const auto j = nlohmann::json::parse(Read(Path("l.json")));
  ASSERT_GE(j["branches"].size(), 2u);
  bool hopf = false;
  for (const auto& b : j["branches"])
    for (const auto& nf : b["normal_forms"])
      if (nf["type"] == "HB") {
        hopf = true;
        EXPECT_NEAR(nf["mu_c"].get<double>(), 470.0 / 19.0, 1e-9);
      }
  EXPECT_TRUE(hopf);
}

struct BadInput {
  const char* arguments;
  int exit_code;
  const char* message_part;
};

class CliErrors : public CliTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(CliErrors, ClearMessageExitCodeAndNoOutputFile) {
  const BadInput& bad = GetParam();
  const std::string json = Path("out.json");
  std::ofstream(json) << "previous contents";
  std::string arguments = bad.arguments;
  const size_t dir = arguments.find("DIR/");
  if (dir != std::string::npos) arguments.replace(dir, 4, dir_.string() + "/");
  const Result r = RunBifctl(arguments + " --json " + json);
  EXPECT_EQ(r.exit_code, bad.exit_code) << r.output;
  EXPECT_NE(r.output.find(bad.message_part), std::string::npos) << r.output;
  EXPECT_EQ(Read(json), "previous contents");  // never half-written
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) files += entry.is_regular_file();
  EXPECT_LE(files, 2);  // out.json and possibly the model; no temporaries
}

INSTANTIATE_TEST_SUITE_P(
    Messages, CliErrors,
    ::testing::Values(
        BadInput{"equilibrium hp115 --set nosuch=1", 2, "unknown parameter 'nosuch'"},
        BadInput{"equilibrium hp115 --set alpha=fast", 2, "'fast' is not a number"},
        BadInput{"equilibrium hp115 --x0 bta=0.1", 2, "unknown state 'bta'"},
        BadInput{"equilibrium hp115 --set beta=0.1", 2, "is a state, not a parameter"},
        BadInput{"equilibrium no_such_model", 2, "not a built-in model"},
        BadInput{"continue hp115 --param nosuch --to 1", 2, "unknown parameter"},
        BadInput{"continue hp115 --param alpha --from 0.1 --to 0.1", 2, "must differ"},
        BadInput{"continue hp115 --param alpha --to 0.5 --ds 1", 2, "initial step"},
        BadInput{"continue hp115 --param alpha", 2, "--to is required"},
        BadInput{"hopf hp115 --param alpha", 2, "needs --to"},
        BadInput{"frobnicate hp115", 2, "error"},
        BadInput{"design hp115 --param alpha --input dCn --target-beta2 -5 --washout -1", 2,
                 "washout filter constant d = -1 is not admissible"},
        BadInput{"design hp115 --param alpha --input dCx --target-beta2 -5", 2,
                 "unknown input 'dCx'"},
        BadInput{"design hp115 --param alpha --input dCn", 2, "give the goal"},
        BadInput{"design hp115 --param alpha --input dCn --target-amplitude 0.05", 2, "needs --at"},
        BadInput{"design hp115 --param alpha --input dCn --terms cubic,quartic "
                 "--target-beta2 -5",
                 2, "'quartic' is not one of"}),
    [](const ::testing::TestParamInfo<BadInput>& info) {
      std::string name;
      for (char c : std::string(info.param.message_part))
        name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name + "_" + std::to_string(info.index);
    });

TEST_F(CliTest, DesignWritesAVerifiedClosedLoopThatOtherCommandsAnalyse) {
  const std::string out = Path("design");
  Result r = RunBifctl(
      "design hp115 --param alpha --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --near 0.275 --out " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dCn = 11.99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(unchanged)"), std::string::npos);
  EXPECT_NE(r.output.find("(on target)"), std::string::npos);
  for (const char* f :
       {"closed_loop.toml", "law.txt", "law.tex", "law.c", "law.json", "design.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto law = nlohmann::json::parse(Read(out + "/law.json"));
  EXPECT_NEAR(law["monomials"][0]["gain"].get<double>(), (-10.22 + 2.554827383) / -0.638938, 1e-4);
  EXPECT_EQ(law["monomials"][0]["unit"], "1/(rad*rad*rad)");
  // The closed loop is a model file like any other.
  r = RunBifctl("hopf " + out +
                "/closed_loop.toml --param alpha --at 0.275 --no-sensitivity "
                "--json " +
                Path("cl.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(Read(Path("cl.json")));
  EXPECT_NEAR(j["hopf_points"][0]["beta2"].get<double>(), -10.22, 1e-9);
  EXPECT_NEAR(j["hopf_points"][0]["mu_c"].get<double>(), 0.2753014971813611, 1e-12);
}

// The range check of a design: over alpha from 0.05 the closed loop's
// orbits lose stability at its branch point of cycles (alpha = 0.1938), so
// the law is verified at the design point only; from 0.2 they stay stable
// to the end of the range, and the verification passes; a bound on the
// amplitude of beta ends the range where the orbits reach it.
TEST_F(CliTest, DesignIsCheckedOverTheRangeOfTheParameter) {
  const std::string design =
      "design hp115 --param alpha --input dCn --measure beta --terms cubic --target-beta2 -10.22 "
      "--to 0.6 --json " +
      Path("d.json") + " --from ";
  Result r = RunBifctl(design + "0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  nlohmann::json v = nlohmann::json::parse(Read(Path("d.json")))["verification"];
  EXPECT_TRUE(v["at_design_point"].get<bool>());
  EXPECT_FALSE(v["passed"].get<bool>());
  EXPECT_EQ(v["range"]["closed_loop"]["end"], "cycle_bifurcation");
  EXPECT_NEAR(v["range"]["closed_loop"]["verified_to"].get<double>(), 0.1938125307, 1e-8);
  EXPECT_NEAR(v["range"]["open_loop"]["verified_to"].get<double>(), 0.1211111088, 1e-8);
  EXPECT_NE(r.output.find("verification passed at the design point only"), std::string::npos)
      << r.output;

  r = RunBifctl(design + "0.2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  v = nlohmann::json::parse(Read(Path("d.json")))["verification"];
  EXPECT_TRUE(v["passed"].get<bool>()) << r.output;
  EXPECT_EQ(v["range"]["closed_loop"]["end"], "whole_range");
  EXPECT_NEAR(v["range"]["closed_loop"]["verified_to"].get<double>(), 0.2, 1e-12);
  EXPECT_NE(r.output.find("verification passed: at the design point and over the range"),
            std::string::npos)
      << r.output;

  r = RunBifctl(design + "0.2 --max-amplitude 0.05");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  v = nlohmann::json::parse(Read(Path("d.json")))["verification"];
  EXPECT_FALSE(v["passed"].get<bool>());
  EXPECT_EQ(v["range"]["closed_loop"]["end"], "amplitude_bound");
  EXPECT_LE(v["range"]["closed_loop"]["largest_amplitude"].get<double>(), 0.05);
  EXPECT_GE(v["range"]["closed_loop"]["largest_amplitude"].get<double>(), 0.045);
  const double end = v["range"]["closed_loop"]["verified_to"].get<double>();
  EXPECT_GT(end, 0.2);
  EXPECT_LT(end, 0.275);

  r = RunBifctl(design + "0.2 --max-amplitude -1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

TEST_F(CliTest, DesignMakesTheSubcriticalCaseSupercritical) {
  const Result r = RunBifctl(
      "design hp115 --set n3=-10 --param alpha --input dCn --input dCl "
      "--target-beta2 -2 --from 0.05 --to 0.6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("subcritical      supercritical"), std::string::npos) << r.output;
}

TEST_F(CliTest, DesignThatCannotReachItsGoalSaysWhy) {
  const std::string model = Write("uncontrollable.toml", R"toml(
[states]
x = 0.0
y = 0.0
w = 0.0
[parameters]
mu = 0.0
[inputs]
u = 0
[equations]
x = "mu*x - y - x*(x^2 + y^2) + x*w"
y = "x + mu*y - y*(x^2 + y^2)"
w = "-w + u"
)toml");
  const Result r = RunBifctl("design " + model +
                             " --param mu --input u --terms cubic "
                             "--target-beta2 -3 --out " +
                             Path("never"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("critical mode uncontrollable"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Path("never")));
}

TEST_F(CliTest, MalformedModelFileNamesLineAndColumn) {
  const std::string model = Write("bad.toml", "[states]\nx = 0\n[equations]\nx = \"2*y\"\n");
  const Result r = RunBifctl("equilibrium " + model);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.toml:4:8: error: unknown symbol 'y'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("x = \"2*y\""), std::string::npos);  // the offending line
}

TEST_F(CliTest, NumericalFailureExitsWithOneAndReason) {
  const std::string model =
      Write("noroot.toml", "[states]\nx = 0.5\n[equations]\nx = \"x^2 + 1\"\n");
  const Result r = RunBifctl("equilibrium " + model);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("NOT converged"), std::string::npos) << r.output;
}

TEST_F(CliTest, NonFiniteStartIsBadInput) {
  const std::string model = Write("nan.toml", "[states]\nx = -1\n[equations]\nx = \"log(x)\"\n");
  const Result r = RunBifctl("equilibrium " + model);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the equation for 'x' evaluates to NaN at the starting point"),
            std::string::npos)
      << r.output;
}

// x' = mu - x^2 from the upper branch at mu = 0.5 towards -0.5: the branch
// folds at mu = 0 and comes back on the lower branch x = -sqrt(mu). Within
// --from .. --to it ends at the start value; --max lets it go on to 2.
TEST_F(CliTest, MinAndMaxWidenTheRangeBeyondFromAndTo) {
  const std::string model = Write("fold.toml", R"toml(
[states]
x = 0.7071067811865476
[parameters]
mu = 0.5
[equations]
x = "mu - x^2"
)toml");
  auto last_point = [&](const std::string& extra) {
    const Result r = RunBifctl("continue " + model + " --param mu --to -0.5 --json " +
                               Path("fold.json") + " " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(Read(Path("fold.json")))["branches"][0]["points"].back();
  };
  const auto within = last_point("");
  EXPECT_NEAR(within["parameter"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(within["state"]["x"].get<double>(), -std::sqrt(0.5), 1e-10);
  const auto wider = last_point("--max 2");
  EXPECT_NEAR(wider["parameter"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(wider["state"]["x"].get<double>(), -std::sqrt(2.0), 1e-10);
  // A bound inside the range is bad input.
  const Result narrow = RunBifctl("continue " + model + " --param mu --to -0.5 --max 0.2");
  EXPECT_EQ(narrow.exit_code, 2);
  EXPECT_NE(narrow.output.find("--max 0.2 is below the range"), std::string::npos) << narrow.output;
}

}  // namespace
}  // namespace bifctl
