// `bifctl simulate` and `bifctl basin` as a user runs them: outputs, the
// open- and closed-loop basin as one command each, and bad input (exit 2, a
// clear message, no output file).
#include <gtest/gtest.h>
#include <sys/wait.h>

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

class SimulateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bifctl_sim_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) { return testing::ReadFile(path); }
  fs::path dir_;
};

TEST_F(SimulateCli, Hp115WingRockWithPoincareSectionEvents) {
  const Result r = RunBifctl(
      "simulate hp115 --set alpha=0.27 --x0 beta=0.05 --t 3000 --window 40 --until-settled "
      "--output-step 0.5 --event \"beta = 0 if p > 0, name=section\" --csv " +
      Path("h.csv") + " --json " + Path("h.json") + " --events-csv " + Path("e.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("settles on a periodic orbit, period 2.55"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos);  // no progress bar into a pipe
  const std::string csv = Read(Path("h.csv"));
  EXPECT_EQ(csv.rfind("t,beta,p,r,phi,dCl,dCn\n0,0.05,0,0,0,0,0\n0.5,", 0), 0u)
      << csv.substr(0, 80);
  const auto j = nlohmann::json::parse(Read(Path("h.json")));
  const auto& s = j["simulation"]["steady_state"];
  EXPECT_EQ(s["kind"], "periodic");
  EXPECT_NEAR(s["period"].get<double>(), 2.5549, 1e-3);
  EXPECT_NEAR(s["amplitude"]["beta"].get<double>(), 0.0603, 1e-3);
  EXPECT_EQ(j["simulation"]["termination"], "settled");
  // Section crossings are one period apart once settled.
  const auto& events = j["simulation"]["events"];
  ASSERT_GT(events.size(), 10u);
  const double last = events[events.size() - 1]["t"].get<double>();
  const double before = events[events.size() - 2]["t"].get<double>();
  EXPECT_NEAR(last - before, s["period"].get<double>(), 1e-4);
  EXPECT_NEAR(events[events.size() - 1]["state"]["beta"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(Read(Path("e.csv")).rfind("event,t,beta,p,r,phi\nsection,", 0), 0u);
}

TEST_F(SimulateCli, DepartureLimitStopsTheRun) {
  const Result r = RunBifctl(
      "simulate hp115 --set alpha=0.2 --x0 beta=0.05 --t 100 --event \"abs(phi) > 0.1, stop\" "
      "--input \"dCn=pulse(t0=1, width=0.5, amplitude=0.02)\"");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("stopped by event 'abs(phi) > 0.1'"), std::string::npos) << r.output;
}

TEST_F(SimulateCli, OpenAndClosedLoopBasinAreOneCommandEach) {
  const std::string grid =
      " --set alpha=0.27 --grid beta=-0.2:0.2:5 --grid p=-1:1:3 --t 2000 "
      "--window 30 --threads 2";
  const Result open = RunBifctl("basin hp115" + grid + " --csv " + Path("open.csv") + " --json " +
                                Path("open.json") + " --boundary " + Path("boundary.csv"));
  ASSERT_EQ(open.exit_code, 0) << open.output;
  const auto j = nlohmann::json::parse(Read(Path("open.json")));
  const auto& classes = j["basin"]["classes"];
  ASSERT_EQ(classes.size(), 2u) << open.output;
  EXPECT_EQ(classes[0]["label"], "P1");
  EXPECT_NEAR(classes[0]["fraction"].get<double>(), 14.0 / 15, 1e-12);
  EXPECT_EQ(classes[1]["label"], "E1");  // the origin itself, unstable
  EXPECT_EQ(classes[1]["attractor"]["stability"], "unstable");
  const std::string map = Read(Path("open.csv"));
  EXPECT_EQ(map.rfind("index,beta,p,class,kind,t_final,period\n", 0), 0u);
  EXPECT_EQ(std::count(map.begin(), map.end(), '\n'), 16);
  EXPECT_EQ(Read(Path("boundary.csv")).rfind("beta,p,class_a,class_b\n", 0), 0u);
  // A roll damper through the roll-moment input: every run goes to rest.
  const Result closed =
      RunBifctl("basin hp115" + grid + " --input \"dCl=-0.05*p\" --json " + Path("closed.json"));
  ASSERT_EQ(closed.exit_code, 0) << closed.output;
  const auto c = nlohmann::json::parse(Read(Path("closed.json")));
  ASSERT_EQ(c["basin"]["classes"].size(), 1u) << closed.output;
  EXPECT_EQ(c["basin"]["classes"][0]["kind"], "equilibrium");
  EXPECT_EQ(c["basin"]["classes"][0]["attractor"]["stability"], "stable");
  EXPECT_EQ(c["basin"]["classes"][0]["fraction"], 1.0);
}

TEST_F(SimulateCli, EnsembleFileRunsInInputOrder) {
  std::ofstream(Path("runs.csv")) << "alpha,beta\n0.29,0.05\n0.27,0.05\n";
  const Result r = RunBifctl("simulate hp115 --t 2000 --window 40 --until-settled --ensemble " +
                             Path("runs.csv") + " --csv " + Path("out.csv") + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = Read(Path("out.csv"));
  EXPECT_NE(csv.find("\n0,0.29,0.05,settled,equilibrium,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1,0.27,0.05,settled,periodic,2.55"), std::string::npos) << csv;
}

TEST_F(SimulateCli, NanStopsWithTimeAndStateAndExitOne) {
  const std::string model = Path("nan.toml");
  std::ofstream(model) << "[states]\nx = 1\ny = 0\n[equations]\nx = \"-1\"\ny = \"sqrt(x)\"\n";
  const Result r = RunBifctl("simulate " + model + " --t 3 --csv " + Path("out.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: the solution became non-finite (NaN or Inf) in the step "
                          "after t = 1 (x="),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(Path("out.csv")));
}

struct BadInput {
  const char* arguments;
  const char* message_part;
};

class SimulateCliErrors : public SimulateCli, public ::testing::WithParamInterface<BadInput> {};

TEST_P(SimulateCliErrors, ClearMessageExitTwoAndNoOutputFile) {
  const std::string json = Path("out.json");
  std::ofstream(json) << "previous contents";
  const Result r = RunBifctl(std::string(GetParam().arguments) + " --json " + json + " --csv " +
                             Path("out.csv"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(GetParam().message_part), std::string::npos) << r.output;
  EXPECT_EQ(Read(json), "previous contents");
  EXPECT_FALSE(fs::exists(Path("out.csv")));
}

INSTANTIATE_TEST_SUITE_P(
    Messages, SimulateCliErrors,
    ::testing::Values(
        BadInput{"simulate hp115 --t 10 --x0 bta=0.1", "unknown state 'bta'"},
        BadInput{"simulate hp115 --t 10 --event \"beta + * 2 = 0\"",
                 "--event: unexpected '*' where an operand was expected"},
        BadInput{"simulate hp115 --t 10 --event \"beta = = 0\"", "more than one comparison"},
        BadInput{"simulate hp115 --t 10 --input \"dCn=2*(beta\"",
                 "--input dCn: '(' is never closed"},
        BadInput{"simulate hp115 --t 10 --input \"dCn=2*bta\"",
                 "unknown symbol 'bta', did you mean 'beta'?"},
        BadInput{"simulate hp115 --t 10 --rtol 1e-20", "below what double precision"},
        BadInput{"simulate hp115 --t 10 --rtol 0 --atol 0", "cannot both be zero"},
        BadInput{"simulate hp115 --t 10 --method euler", "--method euler: unknown"},
        BadInput{"simulate hp115 --t 10 --method rk4", "rk4 needs a positive fixed step (--dt)"},
        BadInput{"simulate hp115 --t -1", "must be after the start"},
        BadInput{"simulate hp115 --x0 beta=0.1", "--t is required"},
        BadInput{"simulate hp115 --t 10 --input \"dCn=step(t0=1)\"", "needs amplitude="},
        BadInput{"basin hp115 --grid beta=-0.5:0.5:0 --grid p=-2:2:101",
                 "beta=-0.5:0.5:0: a grid with 0 points"},
        BadInput{"basin hp115 --grid bta=-0.5:0.5:11", "unknown state 'bta'"},
        BadInput{"basin hp115 --grid beta=-0.5:0.5:11 --grid beta=-1:1:3", "both axes are"},
        BadInput{"basin hp115 --grid beta=-0.5:0.5:11 --window -1", "window must be positive"}),
    [](const ::testing::TestParamInfo<BadInput>& info) {
      std::string name;
      for (char c : std::string(info.param.message_part))
        name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name + "_" + std::to_string(info.index);
    });

}  // namespace
}  // namespace bifctl
