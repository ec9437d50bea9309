// `bifctl cycles` and `bifctl continue --cycles` end to end: exit codes,
// the JSON (every point with its orbit) and the CSV summary, a start from a
// CSV time series, and an explicit end when the period diverges.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

namespace bifctl {
namespace {

using Result = testing::CommandResult;
constexpr auto Bifctl = testing::RunBifctl;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/bifctl_cycles_cli_" + name;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The sample run of docs/cycles.md ("HP115 wing rock") is what the program
// prints, character for character.
TEST(CyclesCli, TheSampleOfTheDocsIsTheProgramsOutput) {
  const std::string command =
      "cycles hp115 --param alpha --from 0.1 --to 0.6 --uz 0.2 --cycle-every 8";
  std::ifstream in(testing::SourcePath("docs/cycles.md"));
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string prompt = "$ bifctl " + command + "\n";
  const size_t start = docs.find(prompt);
  ASSERT_NE(start, std::string::npos) << "no sample of `" << command << "` in docs/cycles.md";
  const size_t end = docs.find("```", start);
  ASSERT_NE(end, std::string::npos);
  const std::string sample = docs.substr(start + prompt.size(), end - start - prompt.size());
  const Result r = Bifctl(command);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, sample);
}

TEST(CyclesCli, Hp115WingRockFromEveryHopfPoint) {
  const std::string json = TempPath("hp115.json"), csv = TempPath("hp115.csv");
  const Result r = Bifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --uz 0.2 --json " + json +
                          " --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("HB1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("BP   alpha = 0.1211111"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_EQ(j["cycle_branches"].size(), 1u);
  const auto& branch = j["cycle_branches"][0];
  EXPECT_EQ(branch["termination"], "parameter_bound");
  bool found = false;
  for (const auto& p : branch["points"]) {
    if (p["type"] != "UZ") continue;
    found = true;
    EXPECT_NEAR(p["parameter"].get<double>(), 0.2, 1e-12);
    EXPECT_NEAR(p["period"].get<double>(), 2.6637459717, 1e-9);
    EXPECT_NEAR(p["amplitude"]["beta"].get<double>(), 0.2525856, 1e-6);
    EXPECT_EQ(p["stability"], "stable");
    EXPECT_EQ(p["multipliers"].size(), 4u);
    // The orbit on its mesh: NTST NCOL + 1 nodes for every state.
    EXPECT_EQ(p["orbit"]["states"]["phi"].size(), 50u * 4 + 1);
    EXPECT_EQ(p["orbit"]["mesh"].size(), 51u);
  }
  EXPECT_TRUE(found);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("branch,index,type,alpha,period,l2_norm,amplitude_beta", 0), 0u) << header;
}

// --switch at the branch points of cycles: HP115's two pitchforks of the
// symmetric orbit are joined by one closed loop of asymmetric orbits,
// computed once (the other starts say which branch holds them); in the
// closed loop of the main report the asymmetric orbits born at alpha =
// 0.1938 go on to the end of the range on both sides.
TEST(CyclesCli, SwitchAtTheBranchPointsOfCycles) {
  const std::string json = TempPath("switch.json");
  const Result r =
      Bifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --switch --quiet --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the branch closed on itself"), std::string::npos) << r.output;
  size_t skipped = 0;
  for (size_t at = r.output.find("not computed again"); at != std::string::npos;
       at = r.output.find("not computed again", at + 1))
    ++skipped;
  EXPECT_EQ(skipped, 3u) << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_EQ(j["cycle_branches"].size(), 2u);
  const auto& loop = j["cycle_branches"][1];
  EXPECT_EQ(loop["termination"], "closed");
  for (const auto& p : loop["points"]) EXPECT_NE(p["type"], "LPC");

  const Result closed = Bifctl(
      "report hp115 --param alpha --from 0.05 --to 0.6 --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --switch --quiet --out " +
      TempPath("switch.html"));
  ASSERT_EQ(closed.exit_code, 0) << closed.output;
  for (const std::string side : {"one side", "the other side"}) {
    const size_t at = closed.output.find(
        "closed loop: orbits from the branch point of cycles at alpha = 0.1938125307 (period "
        "2.5497328), " +
        side + ": ");
    ASSERT_NE(at, std::string::npos) << closed.output;
    const std::string line = closed.output.substr(at, closed.output.find('\n', at) - at);
    EXPECT_NE(line.find("reached the end of the range, alpha = 0.0499999"), std::string::npos)
        << line;
  }
}

TEST(CyclesCli, ContinueWithCyclesDoesBothInOneRun) {
  const std::string json = TempPath("quintic.json"), csv = TempPath("quintic_cycles.csv");
  const Result r = Bifctl("continue " + testing::SourcePath("models/hopf_quintic.toml") +
                          " --param mu --from 0.3 --to -0.5 --cycles --no-orbits --cycles-csv " +
                          csv + " --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("LPC  mu = -0.25"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_EQ(j["cycle_branches"].size(), 1u);
  EXPECT_FALSE(j["cycle_branches"][0]["points"][0].contains("orbit"));
  std::ifstream in(csv);
  EXPECT_TRUE(in.good());
}

TEST(CyclesCli, FromATimeSeriesFileEndsWhereThePeriodDiverges) {
  // The circle theta' = omega - cos(theta) at omega = 2, samples of the
  // exact solution.
  const std::string model = TempPath("circle.toml"), orbit = TempPath("circle.csv"),
                    json = TempPath("circle.json");
  std::ofstream(model) << R"toml(
[states]
x = 1.0
y = 0.0
[parameters]
omega = 2.0
[definitions]
rho = "sqrt(x^2 + y^2)"
speed = "omega - x/rho"
[equations]
x = "x*(1 - rho^2) - y*speed"
y = "y*(1 - rho^2) + x*speed"
)toml";
  {
    std::ofstream out(orbit);
    out << "t,y,x\n";
    const double s = std::sqrt(3.0), k = std::sqrt(3.0), period = 2 * M_PI / s;
    for (int q = 0; q <= 200; ++q) {
      const double t = period * q / 200;
      const double theta = 2 * std::atan2(std::sin(s * t / 2), k * std::cos(s * t / 2));
      out << t << "," << std::sin(theta) << "," << std::cos(theta) << "\n";
    }
  }
  const Result r = Bifctl("cycles " + model + " --param omega --from 2 --to 1 --orbit " + orbit +
                          " --ntst 40 --max-period-ratio 20 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("homoclinic"), std::string::npos) << r.output;
  const nlohmann::json j = ReadJson(json);
  const auto& branch = j["cycle_branches"][0];
  EXPECT_EQ(branch["termination"], "period_bound");
  EXPECT_GT(branch["points"].size(), 10u);
  EXPECT_NEAR(branch["points"][0]["period"].get<double>(), 2 * M_PI / std::sqrt(3.0), 1e-8);
  // Bad input: exit code 2 with the reason.
  const Result bad = Bifctl("cycles " + model + " --param omega --from 2 --to 1 --orbit " + model);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  const Result bad_ncol = Bifctl("cycles hp115 --param alpha --to 0.1 --ncol 9");
  EXPECT_EQ(bad_ncol.exit_code, 2) << bad_ncol.output;
  EXPECT_NE(bad_ncol.output.find("NCOL"), std::string::npos) << bad_ncol.output;
}

// `cycles --curve`: the period doubling of the Roessler orbits continued in
// (a, c), as a table, JSON and CSV; its points agree with the library's
// curve (tests/cyclecurves_cycle_curve_test.cpp checks the closed forms,
// tests/auto07p_cycles_test.cpp this curve against AUTO-07p).
TEST(CyclesCli, CurvesOfCycleBifurcationsInTwoParameters) {
  const std::string json = TempPath("rossler_pd.json"), csv = TempPath("rossler_pd.csv");
  const Result r =
      Bifctl("cycles " + testing::SourcePath("models/rossler.toml") +
             " --param a --from 0.1 --to 0.4 --curve c=3.9:4.1 --json " + json + " --csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("PD curve from PD1: period doublings in (a, c)"), std::string::npos)
      << r.output;
  const nlohmann::json j = ReadJson(json);
  ASSERT_EQ(j["cycle_curves"].size(), 1u);
  const nlohmann::json& curve = j["cycle_curves"][0];
  EXPECT_EQ(curve["kind"], "PD");
  ASSERT_GT(curve["points"].size(), 5u);
  // The box: c within 3.9 .. 4.1, both ends on its faces.
  EXPECT_NEAR(curve["points"].front()["c"].get<double>(), 3.9, 1e-9);
  EXPECT_NEAR(curve["points"].back()["c"].get<double>(), 4.1, 1e-9);
  for (const auto& end : curve["ends"]) EXPECT_EQ(end["termination"], "bound");
  // Through the period doubling of the branch (c = 4): the curve's point
  // there, corrected on the PD system, at the branch's located PD.
  double branch_pd = 0.0;
  for (const auto& sp : j["cycle_branches"][0]["special_points"])
    if (sp["type"] == "PD") branch_pd = sp["parameter"].get<double>();
  int at_start = 0;
  for (const auto& p : curve["points"]) {
    if (p["c"].get<double>() != 4.0) continue;
    ++at_start;
    EXPECT_NEAR(p["a"].get<double>(), branch_pd, 1e-8);
    EXPECT_LT(p["normal_form"]["c"].get<double>(), 0.0);  // supercritical
  }
  EXPECT_EQ(at_start, 1);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("curve,kind,index,type,a,c,period,angle,", 0), 0u) << header;
  // A second parameter that is the branch's own is refused.
  const Result same = Bifctl("cycles " + testing::SourcePath("models/rossler.toml") +
                             " --param a --from 0.13 --to 0.4 --curve a=0:1");
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("the branches' own parameter"), std::string::npos) << same.output;
}

}  // namespace
}  // namespace bifctl
