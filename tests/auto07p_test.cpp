// Independent cross-check of the equilibrium continuation against AUTO-07p.
//
// tests/auto07p/run_auto.py compiles the hand-written AUTO equations files
// tests/auto07p/{hp115,ab}.f90 against the installed AUTO-07p, runs AUTO
// with tight tolerances and prints the points of its bifurcation diagram.
// Here bifctl is run on the same models (models/hp115.toml and the built-in
// hp115, models/ab.toml) and both must find the same special points (types,
// order, count in the range) at the same parameter values, the same
// equilibria there, the same Hopf periods, and the same states and
// stability at matched regular points (AUTO is asked, through UZR, for
// output points at the parameter values of some of bifctl's points).
// The tests are skipped when AUTO-07p (or gfortran, or python3) is missing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// AUTO locates special points to EPSS = 1e-11 (in arclength) with an
// analytic Jacobian and prints 11 significant digits; the differences seen
// are below 2e-11 (relative) in the parameter and the Hopf period and 2e-11
// in the states, so these bounds leave a margin of about 50.
constexpr double kParameterRelTol = 1e-9;
constexpr double kStateTol = 1e-8;  // times 1 + |u|
constexpr double kPeriodRelTol = 1e-9;
constexpr int kAutoUnavailable = 77;

struct CommandResult {
  int exit_code;
  std::string output;
};

CommandResult Run(const std::string& command, bool with_stderr = true) {
  const std::string full = command + (with_stderr ? " 2>&1" : "");
  FILE* pipe = popen(full.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command};
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) {
    output.append(buffer, n);
  }
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string Quote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

// The interpreter for the driver: $BIFCTL_PYTHON, else the system's python3
// (a python3 found first on PATH may be a slow version-manager shim).
std::string Python() {
  if (const char* p = std::getenv("BIFCTL_PYTHON"); p != nullptr && *p) {
    return Quote(p);
  }
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

std::string Driver() {
  return Python() + " " + Quote(testing::SourcePath("tests/auto07p/run_auto.py"));
}

double RelDiff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// ---------------------------------------------------------------- AUTO side

struct AutoPoint {
  std::string type;  // EP, LP, BP, HB, UZ, MX, or "-" (regular)
  int pt = 0;
  bool stable = false;
  double parameter = 0;
  std::map<std::string, double> state;
  std::optional<double> period;  // at HB
};

struct AutoRun {
  std::string parameter;
  std::vector<std::string> states;
  std::vector<AutoPoint> points;
  std::string output;  // the driver's output, for messages
};

// The reason AUTO-07p cannot be used here, or nullopt if it can. A broken
// driver is a failure, not a reason to skip.
std::optional<std::string> AutoUnavailable() {
  static const std::optional<std::string> reason = []() -> std::optional<std::string> {
    if (Run("command -v " + Python() + " >/dev/null").exit_code != 0) {
      return "python3 is not installed (the AUTO-07p driver needs it)";
    }
    const CommandResult r = Run(Driver() + " --check");
    if (r.exit_code == 0) return std::nullopt;
    if (r.exit_code == kAutoUnavailable) {
      return r.output.substr(0, r.output.find_last_not_of(" \n") + 1);
    }
    ADD_FAILURE() << "run_auto.py --check failed (" << r.exit_code << "): " << r.output;
    return "run_auto.py --check failed";
  }();
  return reason;
}

// Runs the driver on `model`, with UZ output points at `uzr` and the end of
// the continuation at `stop` (if given).
AutoRun RunAuto(const std::string& model, const std::vector<double>& uzr,
                std::optional<double> stop = std::nullopt) {
  std::ostringstream command;
  command.precision(17);
  command << Driver() << " " << model;
  if (!uzr.empty()) {
    command << " --uzr ";
    for (size_t i = 0; i < uzr.size(); ++i) {
      command << (i ? "," : "") << uzr[i];
    }
  }
  if (stop) command << " --stop " << *stop;
  const CommandResult r = Run(command.str(), /*with_stderr=*/false);
  AutoRun run;
  run.output = r.output;
  EXPECT_EQ(r.exit_code, 0) << command.str() << "\n" << r.output;
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f[0] == "columns") {
      // columns type pt stable PAR U1 .. UN period
      EXPECT_GE(f.size(), 6u) << line;
      run.parameter = f[4];
      run.states.assign(f.begin() + 5, f.end() - 1);
      continue;
    }
    EXPECT_EQ(f.size(), run.states.size() + 5) << line;
    if (f.size() != run.states.size() + 5) continue;
    AutoPoint p;
    p.type = f[0];
    p.pt = std::stoi(f[1]);
    p.stable = f[2] == "1";
    p.parameter = std::stod(f[3]);
    for (size_t k = 0; k < run.states.size(); ++k) {
      p.state[run.states[k]] = std::stod(f[4 + k]);
    }
    if (f.back() != "-") p.period = std::stod(f.back());
    run.points.push_back(p);
  }
  EXPECT_FALSE(run.points.empty()) << r.output;
  return run;
}

// -------------------------------------------------------------- bifctl side

// Runs `bifctl ARGS --json FILE` and returns the first branch.
json RunBifctl(const std::string& arguments) {
  const fs::path file = fs::temp_directory_path() /
                        ("bifctl_auto07p_" + std::to_string(::getpid()) + "_" +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json");
  const std::string command =
      std::string(BIFCTL_BINARY) + " " + arguments + " --json " + Quote(file.string());
  const CommandResult r = Run(command + " >/dev/null");
  EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.output;
  std::ifstream in(file);
  json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  fs::remove(file);
  EXPECT_FALSE(j.is_discarded()) << "no JSON from " << command;
  if (j.is_discarded() || !j.contains("branches") || j["branches"].empty()) {
    return json::object();
  }
  return j["branches"][0];
}

double StateDistance(const std::map<std::string, double>& a, const json& b_state) {
  double d = 0;
  for (const auto& [name, value] : a) {
    d = std::max(d, std::abs(value - b_state.at(name).get<double>()) / (1 + std::abs(value)));
  }
  return d;
}

bool IsBifurcation(const std::string& type) { return type == "LP" || type == "BP" || type == "HB"; }

// ---------------------------------------------------------- the comparisons

// Same special points in the same order, at the same parameter values and
// states, and at an HB with the same period. Prints the comparison.
void ExpectSameSpecialPoints(const AutoRun& run, const json& branch) {
  std::vector<AutoPoint> from_auto;
  for (const AutoPoint& p : run.points) {
    if (IsBifurcation(p.type)) from_auto.push_back(p);
  }
  const json& points = branch["points"];
  std::map<int, json> normal_forms;  // by point index
  for (const json& nf : branch["normal_forms"]) {
    normal_forms[nf["index"].get<int>()] = nf;
  }
  std::vector<json> from_bifctl;
  for (const json& sp : branch["special_points"]) {
    if (IsBifurcation(sp["type"])) from_bifctl.push_back(sp);
  }

  std::string auto_types, bifctl_types;
  for (const AutoPoint& p : from_auto) auto_types += p.type + " ";
  for (const json& sp : from_bifctl) {
    bifctl_types += sp["type"].get<std::string>() + " ";
  }
  ASSERT_EQ(auto_types, bifctl_types) << "AUTO-07p and bifctl find different special points\n"
                                      << run.output;

  std::printf("  %-3s %-20s %-20s %-9s %s\n", "", "AUTO-07p", "bifctl", "rel diff", "state diff");
  for (size_t i = 0; i < from_auto.size(); ++i) {
    const AutoPoint& a = from_auto[i];
    const json& b = points[from_bifctl[i]["index"].get<int>()];
    const double mu = from_bifctl[i]["parameter"].get<double>();
    const double rel = RelDiff(a.parameter, mu);
    const double dx = StateDistance(a.state, b["state"]);
    std::printf("  %-3s %-20.12g %-20.15g %-9.2g %.2g\n", a.type.c_str(), a.parameter, mu, rel, dx);
    EXPECT_LE(rel, kParameterRelTol)
        << a.type << " " << i << ": AUTO " << a.parameter << ", bifctl " << mu;
    EXPECT_LE(dx, kStateTol) << a.type << " " << i << " at " << mu << "\n" << b["state"].dump();
    if (a.type == "HB") {
      ASSERT_TRUE(a.period.has_value());
      const int index = from_bifctl[i]["index"].get<int>();
      ASSERT_TRUE(normal_forms.count(index)) << "no normal form at " << index;
      const double period = normal_forms[index]["period"].get<double>();
      std::printf("      period %-13.11g %-20.15g %-9.2g\n", *a.period, period,
                  RelDiff(*a.period, period));
      EXPECT_LE(RelDiff(*a.period, period), kPeriodRelTol)
          << "HB period: AUTO " << *a.period << ", bifctl " << period;
    }
  }
}

// Both runs end at the end of the range.
void ExpectSameEnd(const AutoRun& run, const json& branch, double end) {
  ASSERT_FALSE(run.points.empty());
  const AutoPoint& last = run.points.back();
  EXPECT_EQ(last.type, "UZ") << "AUTO-07p did not reach the end\n" << run.output;
  EXPECT_LE(RelDiff(last.parameter, end), kParameterRelTol);
  EXPECT_EQ(branch["termination"], "parameter_bound") << branch["message"];
  const json& b = branch["points"].back();
  EXPECT_LE(RelDiff(b["parameter"].get<double>(), end), kParameterRelTol);
  EXPECT_LE(StateDistance(last.state, b["state"]), kStateTol) << b["state"].dump();
}

// Up to `count` regular points of bifctl's branch, spread along it and at
// least two steps away from special points and the ends.
std::vector<int> PickRegularPoints(const json& branch, int count) {
  const json& points = branch["points"];
  const int n = static_cast<int>(points.size());
  std::vector<int> candidates;
  for (int i = 2; i + 2 < n; ++i) {
    bool clear = true;
    for (int k = i - 2; k <= i + 2; ++k) {
      if (!points[k]["type"].get<std::string>().empty()) clear = false;
    }
    if (clear) candidates.push_back(i);
  }
  std::vector<int> picked;
  const int m = static_cast<int>(candidates.size());
  for (int j = 0; j < count && j < m; ++j) {
    const int c = candidates[(2 * j + 1) * m / (2 * std::min(count, m))];
    if (picked.empty() || picked.back() != c) picked.push_back(c);
  }
  return picked;
}

// How often bifctl's branch passes the parameter value v.
int Crossings(const json& points, double v) {
  int crossings = 0, previous = 0;
  for (const json& p : points) {
    const double d = p["parameter"].get<double>() - v;
    const int sign = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (sign == 0) continue;
    if (previous != 0 && sign != previous) ++crossings;
    previous = sign;
  }
  return crossings;
}

// AUTO's UZ points at the parameter values of the picked bifctl points: the
// same number of them (the branch passes a value as often in both), and for
// each picked point one of them with the same state and stability.
void ExpectSameRegularPoints(const AutoRun& run, const json& branch, const std::vector<int>& picked,
                             double end) {
  const json& points = branch["points"];
  std::printf("  %-6s %-20s %-9s %-9s %s\n", "index", "parameter", "UZ found", "state diff",
              "stable");
  for (int index : picked) {
    const json& b = points[index];
    const double v = b["parameter"].get<double>();
    std::vector<const AutoPoint*> at_v;
    for (const AutoPoint& a : run.points) {
      if (a.type == "UZ" && RelDiff(a.parameter, end) > kParameterRelTol &&
          RelDiff(a.parameter, v) <= kParameterRelTol) {
        at_v.push_back(&a);
      }
    }
    EXPECT_EQ(static_cast<int>(at_v.size()), Crossings(points, v))
        << "AUTO-07p and bifctl pass " << run.parameter << " = " << v
        << " a different number of times";
    ASSERT_FALSE(at_v.empty()) << "no AUTO UZ point at " << v << "\n" << run.output;
    const AutoPoint* nearest =
        *std::min_element(at_v.begin(), at_v.end(), [&](const AutoPoint* x, const AutoPoint* y) {
          return StateDistance(x->state, b["state"]) < StateDistance(y->state, b["state"]);
        });
    const double dx = StateDistance(nearest->state, b["state"]);
    const bool bifctl_stable = b["stability"] == "stable";
    std::printf("  %-6d %-20.15g %-9zu %-9.2g %s/%s\n", index, v, at_v.size(), dx,
                nearest->stable ? "yes" : "no", bifctl_stable ? "yes" : "no");
    EXPECT_LE(dx, kStateTol) << "point " << index << " at " << v << ": " << b["state"].dump();
    EXPECT_EQ(nearest->stable, bifctl_stable)
        << "stability differs at point " << index << ", " << run.parameter << " = " << v;
  }
}

class Auto07pTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto reason = AutoUnavailable()) {
      GTEST_SKIP() << "AUTO-07p cross-check skipped: " << *reason;
    }
  }

  // The whole comparison for one continuation.
  static void CrossCheck(const std::string& auto_model, const std::string& bifctl_arguments,
                         double end, std::optional<double> stop = std::nullopt) {
    const json branch = RunBifctl(bifctl_arguments);
    ASSERT_TRUE(branch.contains("points")) << bifctl_arguments;
    const std::vector<int> picked = PickRegularPoints(branch, 6);
    ASSERT_GE(picked.size(), 3u);
    std::vector<double> uzr;
    for (int i : picked) {
      uzr.push_back(branch["points"][i]["parameter"].get<double>());
    }
    const AutoRun run = RunAuto(auto_model, uzr, stop);
    ASSERT_EQ(run.parameter, branch["parameter"].get<std::string>());
    std::printf("bifctl %s vs AUTO-07p %s\n", bifctl_arguments.c_str(), auto_model.c_str());
    ExpectSameSpecialPoints(run, branch);
    ExpectSameEnd(run, branch, end);
    ExpectSameRegularPoints(run, branch, picked, end);
  }
};

TEST_F(Auto07pTest, Hp115TextModelOriginInAlpha) {
  CrossCheck("hp115",
             "continue " + Quote(testing::SourcePath("models/hp115.toml")) +
                 " --param alpha --from 0.05 --to 0.6",
             0.6);
}

TEST_F(Auto07pTest, Hp115BuiltinOriginInAlpha) {
  CrossCheck("hp115", "continue hp115 --param alpha --from 0.05 --to 0.6", 0.6);
}

// Beyond the range of the main job the origin loses stability at a
// pitchfork (BP); both must find it too.
TEST_F(Auto07pTest, Hp115PitchforkBeyondTheMainRange) {
  CrossCheck("hp115",
             "continue " + Quote(testing::SourcePath("models/hp115.toml")) +
                 " --param alpha --from 0.05 --to 1.2",
             1.2, 1.2);
}

TEST_F(Auto07pTest, AbDemoFoldsAndHopf) {
  CrossCheck(
      "ab",
      "continue " + Quote(testing::SourcePath("models/ab.toml")) + " --param p1 --from 0 --to 0.2",
      0.2);
}

// The ab branch in closed form: u1 = (3/14) u2 on the branch (p2 = 14,
// p3 = 2), p1 = u1 exp(-u2)/(1 - u1); folds where u1 (1 - u1) = 3/14,
// Hopf where the trace vanishes with a positive determinant,
// 14 u1^2 - 17 u1 + 4 = 0, u1 = (17 + sqrt 65)/28. AUTO must agree with
// these as well as bifctl does (a check of the AUTO set-up itself).
TEST_F(Auto07pTest, AbDemoAutoAgreesWithClosedForm) {
  const AutoRun run = RunAuto("ab", {});
  const auto p1_of = [](double u1) {
    const double u2 = 14 * u1 / 3;
    return u1 * std::exp(-u2) / (1 - u1);
  };
  const std::vector<std::pair<std::string, double>> exact = {{"LP", (1 - 1 / std::sqrt(7.0)) / 2},
                                                             {"LP", (1 + 1 / std::sqrt(7.0)) / 2},
                                                             {"HB", (17 + std::sqrt(65.0)) / 28}};
  std::vector<AutoPoint> found;
  for (const AutoPoint& p : run.points) {
    if (IsBifurcation(p.type)) found.push_back(p);
  }
  ASSERT_EQ(found.size(), exact.size()) << run.output;
  for (size_t i = 0; i < exact.size(); ++i) {
    EXPECT_EQ(found[i].type, exact[i].first);
    const double u1 = exact[i].second;
    EXPECT_LE(RelDiff(found[i].parameter, p1_of(u1)), kParameterRelTol)
        << found[i].type << " " << found[i].parameter << " vs " << p1_of(u1);
    EXPECT_NEAR(found[i].state.at("u1"), u1, kStateTol);
    EXPECT_NEAR(found[i].state.at("u2"), 14 * u1 / 3, kStateTol);
  }
}

}  // namespace
}  // namespace bifctl
