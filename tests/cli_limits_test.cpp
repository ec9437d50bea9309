// The command line's limits as a user meets them: names longer than the
// system allows, text that is not UTF-8, requests that cannot fit into
// memory (refused, exit 2), results that grow to the memory budget (kept
// and written, exit 1), numeric options out of range, a standard output
// that cannot be written, and memory that runs out anyway.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;
constexpr auto RunBifctl = testing::RunBifctl;

// Runs `shell_command` (with "{bifctl}" standing for the executable);
// stderr is captured, stdout goes where the command sends it.
Result RunShell(std::string shell_command) {
  const std::string key = "{bifctl}";
  for (size_t at; (at = shell_command.find(key)) != std::string::npos;)
    shell_command.replace(at, key.size(), BIFCTL_BINARY);
  FILE* pipe = popen(("(" + shell_command + ") 2>&1").c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Runs bifctl with `arguments` (no shell), its output to /dev/null; the
// exit code and the peak resident memory of the process in bytes.
std::pair<int, double> RunMeasured(const std::vector<std::string>& arguments) {
  std::vector<char*> argv{const_cast<char*>(BIFCTL_BINARY)};
  for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(BIFCTL_BINARY, argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, usage.ru_maxrss * 1024.0};
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // its shadow memory and red zones count as resident
#else
constexpr bool kSanitized = false;
#endif

class CliLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bifctl_limits_" + std::to_string(::getpid()) + "_" +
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
  // A file name of 300 bytes in the test directory (at most 255 allowed).
  std::string LongName(const std::string& extension) const {
    return Path(std::string(300, 'a') + extension);
  }
  fs::path dir_;
};

void ExpectBadInput(const Result& r, const std::string& words) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("internal"), std::string::npos) << r.output;
}

TEST_F(CliLimits, FileNamesLongerThanTheSystemAllowsAreBadInput) {
  const std::string why =
      "the file name is longer than the system allows (a part of the path "
      "has 30";
  ExpectBadInput(RunBifctl("info " + LongName(".toml")),
                 "cannot open the model file: the file name is longer than the system allows (a "
                 "part of the path has 305 bytes, at most 255 are allowed)");
  ExpectBadInput(RunBifctl("hopf " + LongName(".toml") + " --param alpha --at 0.27"), why);
  // A CSV of runs, of an orbit, and a signal's time series.
  ExpectBadInput(RunBifctl("simulate hp115 --t 1 --ensemble " + LongName(".csv")), why);
  ExpectBadInput(
      RunBifctl("cycles hp115 --param alpha --from 0.3 --to 0.5 --orbit " + LongName(".csv")), why);
  ExpectBadInput(RunBifctl("simulate hp115 --t 1 --input dCn=csv:" + LongName(".csv")), why);
}

TEST_F(CliLimits, ArgumentsThatAreNotUtf8AreBadInputNamingTheOption) {
  // A model file whose name is Latin-1: it exists, and its name would reach
  // the JSON output ("source").
  const std::string latin1 = Path("mod\xE8le.toml");
  fs::copy_file(testing::SourcePath("models/hp115.toml"), latin1);
  Result r = RunBifctl("info '" + latin1 + "' --json " + Path("m.json"));
  ExpectBadInput(r, "MODEL '" + Path("mod\\xE8le.toml") + "': not valid UTF-8 text (byte");
  EXPECT_FALSE(fs::exists(Path("m.json")));
  r = RunBifctl("info hp115 --json '" + Path("out\xFF.json") + "'");
  ExpectBadInput(r, "--json '" + Path("out\\xFF.json") + "': not valid UTF-8");
  // An event's name reaches the JSON, the events CSV and the report.
  r = RunBifctl("simulate hp115 --t 1 --event 'phi > 1, name=\xFF\xFE' --events-csv " +
                Path("e.csv"));
  ExpectBadInput(r, "--event 'phi > 1, name=\\xFF\\xFE': not valid UTF-8");
  EXPECT_FALSE(fs::exists(Path("e.csv")));
  r = RunBifctl("continue hp115 --param 'al\xC0\xAFpha' --to 0.5");
  ExpectBadInput(r, "--param 'al\\xC0\\xAFpha': not valid UTF-8");
  // Every message is UTF-8 itself.
  EXPECT_EQ(r.output.find('\xC0'), std::string::npos);
}

TEST_F(CliLimits, FileContentsThatAreNotUtf8AreBadInputWithTheirLine) {
  const std::string runs = Write("runs.csv", "phi\n0.1\n0.2\n");
  const std::string bad_runs = Write("bad_runs.csv", "phi,b\xE9ta\n0.1,0\n");
  EXPECT_EQ(RunBifctl("simulate hp115 --t 1 --ensemble " + runs).exit_code, 0);
  ExpectBadInput(RunBifctl("simulate hp115 --t 1 --ensemble " + bad_runs),
                 bad_runs + ":1:6: error: not valid UTF-8 text\n    phi,b\\xE9ta");
  const std::string series = Write("u.csv", "t,d\xE9\x66lection\n0,0\n1,0.01\n");
  ExpectBadInput(RunBifctl("simulate hp115 --t 1 --input dCn=csv:" + series),
                 series + ":1:4: error: not valid UTF-8 text");
  const std::string orbit = Write("orbit.csv", "t,beta,p,r,phi\n0,0,0,0,0\n\xFF\n");
  ExpectBadInput(RunBifctl("cycles hp115 --param alpha --from 0.3 --to 0.5 --orbit " + orbit),
                 orbit + ":3:1: error: not valid UTF-8 text");
}

// cycles --ntst 100000000 ended in std::bad_alloc ("internal"); --ntst
// 200000 took 3 GB within 30 s. Both are refused before anything runs.
TEST_F(CliLimits, CollocationMeshesThatCannotFitAreRefusedBeforeAnythingRuns) {
  Result r = RunBifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --ntst 100000000");
  ExpectBadInput(r, "the collocation system of NTST 100000000 x NCOL 4 x 4 states needs about");
  EXPECT_NE(r.output.find("more than the memory budget of"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(--max-memory, default;"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Equilibrium branch"), std::string::npos);  // nothing ran
  EXPECT_NE(r.output.find("needs about 1.65 TB"), std::string::npos) << r.output;
  r = RunBifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --ntst 200000 --max-memory 1G");
  ExpectBadInput(r,
                 "the collocation system of NTST 200000 x NCOL 4 x 4 states needs about 3.29 GB");
  EXPECT_NE(r.output.find("the budget is 1.00 GB (--max-memory 1G;"), std::string::npos)
      << r.output;
  r = RunBifctl("continue hp115 --param alpha --from 0.1 --to 0.6 --cycles --ntst 100000000");
  ExpectBadInput(r, "NTST 100000000");
  r = RunBifctl("report hp115 --param alpha --from 0.1 --to 0.6 --ntst 100000000 --out " +
                Path("r.html"));
  ExpectBadInput(r, "NTST 100000000");
  EXPECT_FALSE(fs::exists(Path("r.html")));
  // Beyond what 32-bit indices hold, whatever the memory.
  ExpectBadInput(RunBifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --ntst 2000000000"),
                 "--ntst: '2000000000' is not a whole number from 2 to 268435456");
}

TEST_F(CliLimits, SamplesThatCannotFitAreRefusedBeforeTheRun) {
  const Result r =
      RunBifctl("simulate hp115 --t 1e6 --output-step 0.1 --max-memory 1G --csv " + Path("h.csv"));
  // 7 values a sample (t, 4 states, 2 inputs), held three times, and as
  // much again for the JSON tree and CSV text.
  ExpectBadInput(r,
                 "the 10000003 samples of the time history would take about 3.36 GB with the "
                 "outputs asked for; the budget is 1.00 GB (--max-memory 1G;");
  EXPECT_FALSE(fs::exists(Path("h.csv")));
}

// simulate --t 1e12 --until-settled took 2.6 GB within 40 s: the window
// for the steady state (a quarter of the run) grows with every step.
TEST_F(CliLimits, ASimulationThatGrowsToTheBudgetStopsAndKeepsItsTimeHistory) {
  const Result r = RunBifctl(
      "simulate hp115 --set alpha=0.2 --x0 beta=0.01 --t 1e12 --until-settled --max-memory 20M "
      "--csv " +
      Path("h.csv") + " --json " + Path("h.json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: the run stopped early: stopped at t = "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" at the memory budget of 19.6 MB: the steady-state window ("),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the budget is 20.0 MB (--max-memory 20M;"), std::string::npos)
      << r.output;
  const auto j = nlohmann::json::parse(Read(Path("h.json")));
  EXPECT_EQ(j["simulation"]["termination"], "memory limit");
  const double t_final = j["simulation"]["t_final"].get<double>();
  EXPECT_GT(t_final, 100.0);
  // The samples every 1e9 up to where it stopped: the first only, and the
  // state where the run stopped.
  const std::string csv = Read(Path("h.csv"));
  EXPECT_EQ(csv.rfind("t,beta,p,r,phi,dCl,dCn\n0,0.01,", 0), 0u) << csv.substr(0, 80);
  std::istringstream rows(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(rows, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << csv;
  EXPECT_EQ(std::stod(lines[2]), t_final);
}

// continue --max-steps 2000000000 with a tiny step would keep points until
// memory ran out.
TEST_F(CliLimits, ABranchThatGrowsToTheBudgetStopsAndIsWrittenWithItsReason) {
  const Result r = RunBifctl(
      "continue hp115 --param alpha --from 0.01 --to 0.8 --max-steps 2000000000 --ds 1e-9 "
      "--ds-min 1e-10 --ds-max 1e-9 --max-memory 4M --json " +
      Path("b.json") + " --csv " + Path("b.csv"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: the branch stopped early: stopped at the memory budget of"),
            std::string::npos)
      << r.output;
  const auto j = nlohmann::json::parse(Read(Path("b.json")));
  const auto& branch = j["branches"][0];
  EXPECT_EQ(branch["termination"], "memory_limit");
  const size_t points = branch["points"].size();
  // The JSON and CSV need 18.5 times what the points take: these get 4 MB /
  // 19.5, 592 bytes each for HP115, room for two more kept at each step.
  EXPECT_EQ(points, 345u);
  EXPECT_NE(r.output.find("stopped at the memory budget of 205 KB: the 345 points kept take 204 "
                          "KB (at alpha = 0.010000344)"),
            std::string::npos)
      << r.output;
  EXPECT_NEAR(branch["points"][points - 1]["parameter"].get<double>(), 0.01 + (points - 1) * 1e-9,
              1e-11);
  std::istringstream rows(Read(Path("b.csv")));
  size_t lines = 0;
  for (std::string line; std::getline(rows, line);) ++lines;
  EXPECT_EQ(lines, points + 1);
}

// The same for the branches of orbits (--cycle-steps) and the equilibrium
// branch of `cycles` (--max-steps).
TEST_F(CliLimits, OrbitBranchesStopAtTheBudgetWithThePointsSoFar) {
  Result r = RunBifctl(
      "cycles hp115 --param alpha --from 0.1 --to 0.6 --hopf HB1 --cycle-steps 2000000000 "
      "--cycle-ds 1e-6 --cycle-ds-min 1e-8 --cycle-ds-max 1e-6 --ntst 20 --max-memory 30M "
      "--json " +
      Path("c.json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stopped at the memory budget of"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(Read(Path("c.json")));
  const auto& branch = j["cycle_branches"][0];
  EXPECT_EQ(branch["termination"], "memory_limit");
  EXPECT_GT(branch["points"].size(), 100u);
  r = RunBifctl(
      "cycles hp115 --param alpha --from 0.01 --to 0.8 --max-steps 2000000000 --ds 1e-9 "
      "--ds-min 1e-10 --ds-max 1e-9 --max-memory 40M --json " +
      Path("e.json"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("the equilibrium branch stopped early at the memory budget"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(nlohmann::json::parse(Read(Path("e.json")))["equilibrium_branch"]["termination"],
            "memory_limit");
}

// The estimate of a collocation system against the peak resident memory
// of a run (HP115, NTST 20000: 329 MB estimated, 16.5 KB per interval), and
// a branch of two billion steps under a budget of 100 MB with its outputs.
TEST_F(CliLimits, EstimatesAndBudgetsHoldForWhatTheProcessReallyTakes) {
  if (kSanitized) GTEST_SKIP() << "a sanitizer's shadow memory counts as resident";
  const Result refused =
      RunBifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --ntst 20000 --max-memory 100M");
  EXPECT_NE(refused.output.find("needs about 329 MB"), std::string::npos) << refused.output;
  const auto [code, peak] =
      RunMeasured({"cycles", "hp115", "--param", "alpha", "--from", "0.1", "--to", "0.6", "--hopf",
                   "HB1", "--ntst", "20000", "--cycle-steps", "4"});
  EXPECT_EQ(code, 0);
  // The process itself (code, tables, the equilibrium branch) takes about
  // 14 MB besides.
  EXPECT_LT(peak, 329e6 + 20e6);
  EXPECT_GT(peak, 0.85 * 329e6);
  const auto [stopped, branch_peak] =
      RunMeasured({"continue", "hp115",        "--param",     "alpha",      "--from",       "0.01",
                   "--to",     "0.8",          "--max-steps", "2000000000", "--ds",         "1e-9",
                   "--ds-min", "1e-10",        "--ds-max",    "1e-9",       "--max-memory", "100M",
                   "--json",   Path("b.json"), "--csv",       Path("b.csv")});
  EXPECT_EQ(stopped, 1);
  // The results and their outputs within the budget, the process's own 14
  // MB aside.
  EXPECT_LT(branch_peak, 100e6 + 16e6);
  EXPECT_GT(branch_peak, 60e6);
}

// simulate --output-step -1 exited 0 with a CSV of its header only.
TEST_F(CliLimits, NumericOptionsOutOfRangeAreBadInputNamingTheOption) {
  struct Case {
    std::string arguments, words;
  };
  const std::string sim = "simulate hp115 --t 10 ";
  const std::string branch = "continue hp115 --param alpha --from 0.1 --to 0.6 ";
  const std::string cycles = "cycles hp115 --param alpha --from 0.1 --to 0.6 ";
  const std::vector<Case> cases = {
      {sim + "--output-step -1 --csv " + Path("x.csv"), "--output-step: '-1' is not a positive"},
      {sim + "--output-step 0", "--output-step: '0' is not a positive number"},
      {sim + "--output-step nan", "--output-step: 'nan' is not a positive number"},
      {sim + "--output-step inf", "--output-step: 'inf' is not a positive number"},
      {sim + "--rtol -1e-6", "--rtol: '-1e-6' is not a number >= 0"},
      {sim + "--atol nan", "--atol: 'nan' is not a number >= 0"},
      {sim + "--dt -0.01 --method rk4", "--dt: '-0.01' is not a positive number"},
      {sim + "--max-step -1", "--max-step: '-1' is not a positive number"},
      {sim + "--initial-step inf", "--initial-step: 'inf' is not a positive number"},
      {sim + "--event-tol 0", "--event-tol: '0' is not a positive number"},
      {sim + "--window -5", "the steady-state window must be positive"},
      {sim + "--window inf", "the steady-state window must be positive"},
      {sim + "--eq-tol -1", "--eq-tol: '-1' is not a positive number"},
      {sim + "--orbit-tol 0", "--orbit-tol: '0' is not a positive number"},
      {sim + "--min-cycles 0", "--min-cycles: '0' is not a whole number from 1 to 1000000"},
      {sim + "--bound inf", "--bound: 'inf' is not a positive number"},
      {sim + "--threads -1", "--threads: '-1' is not a whole number from 0 to 1024"},
      {sim + "--threads 100000", "--threads: '100000' is not a whole number from 0 to 1024"},
      {sim + "--max-memory 0", "--max-memory 0: not a size in bytes"},
      {sim + "--max-memory 1000T", "--max-memory 1000T: more than this process can have"},
      {branch + "--ds -0.01", "--ds: '-0.01' is not a positive number"},
      {branch + "--ds-min 0", "--ds-min: '0' is not a positive number"},
      {branch + "--ds-max inf", "--ds-max: 'inf' is not a positive number"},
      {branch + "--max-steps 0", "--max-steps: '0' is not a whole number from 1 to 2147483647"},
      {branch + "--max-steps 3000000000", "--max-steps: '3000000000' is not a whole number"},
      {branch + "--max-norm -1", "--max-norm: '-1' is not a positive number"},
      {branch + "--every -2", "--every: '-2' is not a whole number from 0 to 2147483647"},
      {"continue hp115 --param alpha --to 0.6 --from nan", "--from: 'nan' is not a number"},
      {branch + "--max-memory 12XB", "--max-memory 12XB: not a size in bytes"},
      {cycles + "--ntst 1", "--ntst: '1' is not a whole number from 2 to 268435456"},
      {cycles + "--ncol 8", "NCOL = 8: the number of collocation points must lie between 2 and 7"},
      {cycles + "--adapt -1", "--adapt: '-1' is not a whole number"},
      {cycles + "--cycle-ds 0", "--cycle-ds: '0' is not a positive number"},
      {cycles + "--cycle-steps 0", "--cycle-steps: '0' is not a whole number"},
      {cycles + "--cycle-tol -1", "--cycle-tol: '-1' is not a positive number"},
      {cycles + "--cycle-tol 2", "the Newton tolerance must lie in (0, 1)"},
      {cycles + "--locate-tol nan", "--locate-tol: 'nan' is not a positive number"},
      {cycles + "--period-weight -1", "--period-weight: '-1' is not a number >= 0"},
      {cycles + "--max-period-ratio inf", "--max-period-ratio: 'inf' is not a positive number"},
      {cycles + "--max-doublings -1", "--max-doublings: '-1' is not a whole number from 0 to 20"},
      {cycles + "--cycle-every -1", "--cycle-every: '-1' is not a whole number"},
      {cycles + "--uz inf", "--uz: 'inf' is not a number"},
      {"basin hp115 --grid phi=-1:1:3 --samples -1", "--samples: '-1' is not a whole number"},
      {"basin hp115 --grid phi=-1:1:3 --cluster-tol 0", "--cluster-tol: '0' is not a positive"},
      {"basin hp115 --grid phi=-1:1:3 --seed -1", "--seed: '-1' is not a whole number"},
      {"trim f16_flight --ds-max -1", "--ds-max: '-1' is not a positive number"},
      {"report hp115 --param alpha --from 0.1 --to 0.6 --sim-t -3",
       "--sim-t: '-3' is not a positive number"},
      {"report hp115 --param alpha --from 0.1 --to 0.6 --basin-t 0",
       "--basin-t: '0' is not a positive number"},
      {"design hp115 --param alpha --input dCn --target-beta2 -10 --schedule n3=-1:1:1e9",
       "--schedule n3=-1:1:1e9: the number of values N must be a whole number from 1 to 10000"},
      {"design hp115 --param alpha --input dCn --target-beta2 -10 --point HBx",
       "--point HBx: expected HB, BP or LP and a number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.arguments);
    ExpectBadInput(RunBifctl(c.arguments), c.words);
  }
  EXPECT_FALSE(fs::exists(Path("x.csv")));
}

// `bifctl info hp115 > /dev/full` lost the summary and exited 0.
TEST_F(CliLimits, AStandardOutputThatCannotBeWrittenIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  Result r = RunShell("{bifctl} info hp115 > /dev/full");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "error: cannot write to standard output: No space left on device\n");
  // A long output, whose writes fail long before the end.
  r = RunShell("{bifctl} continue hp115 --param alpha --from 0.01 --to 0.8 --every 1 > /dev/full");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "error: cannot write to standard output: No space left on device\n");
  r = RunShell("{bifctl} --help > /dev/full");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // A closed standard output.
  r = RunShell("{bifctl} info hp115 >&-");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output, "error: cannot write to standard output: Bad file descriptor\n");
}

// Memory that runs out in spite of the estimates (here: reading a CSV of a
// million runs, within the 4 MiB limit on input files, under an
// address-space limit of 60 MB) is reported as what it is, not as an
// internal error.
TEST_F(CliLimits, RunningOutOfMemoryIsAClearMessage) {
  if (kSanitized) GTEST_SKIP() << "a sanitizer's shadow memory does not fit under ulimit -v";
  std::string text = "phi\n";
  for (int k = 0; k < 1000000; ++k) text += "0.1\n";
  const std::string runs = Write("runs.csv", text);
  const Result r = RunShell("ulimit -v 60000 && {bifctl} simulate hp115 --t 1 --ensemble " + runs);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("error: out of memory: the request needs more memory than this "
                           "process can get",
                           0),
            0u)
      << r.output;
}

}  // namespace
}  // namespace bifctl
