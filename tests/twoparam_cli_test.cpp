// `bifctl curve` and `bifctl map` as a user runs them: HP115's Hopf curve in
// (alpha, n3) with its generalised Hopf point, the Bogdanov-Takens normal
// form's map, the JSON and CSV they write, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace bifctl {
namespace {

using nlohmann::json;
using testing::ReadFile;
using testing::RunBifctl;
using testing::SourcePath;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(TwoParameterCli, Hp115HopfCurveWithItsGeneralisedHopfPoint) {
  const std::string json_path = TempPath("hp115-curve.json");
  const std::string csv_path = TempPath("hp115-curve.csv");
  const std::string report_path = TempPath("hp115-curve.html");
  const auto r = RunBifctl(
      "curve hp115 --params alpha,n3 --range alpha=0.05:0.6 --range n3=-10:5 --set alpha=0.05 "
      "--json " +
      json_path + " --csv " + csv_path + " --report " + report_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("GH  alpha = 0.2753014972, n3 = -1.34855286"), std::string::npos)
      << r.output;
  const json j = json::parse(ReadFile(json_path));
  EXPECT_EQ(j["format"], "bifctl-curves");
  EXPECT_EQ(j["version"], 1);
  ASSERT_EQ(j["curves"].size(), 1u);
  const json& curve = j["curves"][0];
  EXPECT_EQ(curve["kind"], "HB");
  ASSERT_EQ(curve["codim2_points"].size(), 1u);
  const json& gh = curve["codim2_points"][0];
  EXPECT_EQ(gh["type"], "GH");
  EXPECT_NEAR(gh["n3"].get<double>(), -1.3485528644, 1e-8);
  EXPECT_NEAR(gh["coefficients"]["l1"].get<double>(), 0.0, 1e-10);
  EXPECT_TRUE(gh["coefficients"]["l2"].is_number());
  // Dangerous below the GH point in n3, safe above.
  const json& stretches = curve["stretches"];
  ASSERT_GE(stretches.size(), 2u);
  EXPECT_EQ(stretches.front()["kind"], "dangerous");
  EXPECT_EQ(stretches.back()["kind"], "safe");
  EXPECT_NEAR(stretches.front()["n3"][0].get<double>(), -10.0, 1e-12);
  EXPECT_NEAR(stretches.back()["n3"][1].get<double>(), 5.0, 1e-12);
  const std::string csv = ReadFile(csv_path);
  EXPECT_EQ(csv.rfind("curve,kind,index,alpha,n3,beta,p,r,phi,kappa,omega,beta2,l1", 0), 0u)
      << csv.substr(0, 200);
  EXPECT_NE(csv.find(",GH\n"), std::string::npos);
  const std::string html = ReadFile(report_path);
  EXPECT_NE(html.find("two-parameter-diagram"), std::string::npos);
}

// A feedback gain as the second parameter: the closed loop of the README's
// cubic dCn design (dCn = K beta^3, so K adds to n3) has its Hopf curve in
// (alpha, K), whose GH point is the smallest gain that makes the boundary
// safe. It must sit where the open loop's GH in (alpha, n3) puts it:
// K = n3* - n3 = -1.3485528644 - 2.65.
TEST(TwoParameterCli, Hp115GainMakingTheBoundarySafeIsTheOpenLoopsGeneralisedHopfPoint) {
  const std::string out = TempPath("hp115-gain-design");
  const auto d = RunBifctl(
      "design hp115 --param alpha --near 0.275 --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --quiet --out " +
      out);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const std::string json_path = TempPath("hp115-gain-curve.json");
  const auto r = RunBifctl("curve " + out +
                           "/closed_loop.toml --params alpha,K_dCn_beta3 --range alpha=0.05:0.6 "
                           "--range K_dCn_beta3=-20:20 --json " +
                           json_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(ReadFile(json_path));
  ASSERT_EQ(j["curves"].size(), 1u);
  const json& curve = j["curves"][0];
  ASSERT_EQ(curve["codim2_points"].size(), 1u);
  const json& gh = curve["codim2_points"][0];
  EXPECT_EQ(gh["type"], "GH");
  EXPECT_NEAR(gh["K_dCn_beta3"].get<double>(), -1.3485528644 - 2.65, 1e-8);
  EXPECT_NEAR(gh["alpha"].get<double>(), 0.2753014972, 1e-9);
  // Dangerous for smaller gains, degenerate at the GH point, safe for
  // larger ones (the design's gain, about 12, among them).
  const double gain_gh = gh["K_dCn_beta3"].get<double>();
  const json& stretches = curve["stretches"];
  ASSERT_EQ(stretches.size(), 3u);
  EXPECT_EQ(stretches[0]["kind"], "dangerous");
  EXPECT_NEAR(stretches[0]["K_dCn_beta3"][0].get<double>(), -20.0, 1e-12);
  EXPECT_LT(stretches[0]["K_dCn_beta3"][1].get<double>(), gain_gh);
  EXPECT_EQ(stretches[1]["kind"], "degenerate");
  EXPECT_EQ(stretches[1]["K_dCn_beta3"][0].get<double>(), gain_gh);
  EXPECT_EQ(stretches[2]["kind"], "safe");
  EXPECT_GT(stretches[2]["K_dCn_beta3"][0].get<double>(), gain_gh);
  EXPECT_NEAR(stretches[2]["K_dCn_beta3"][1].get<double>(), 20.0, 1e-12);
}

// design --map and report --map: open and closed loop over one box, and
// over which n3 each keeps the boundary safe. The cubic law adds its gain
// (about 12) to n3, so the closed loop's GH point moves to n3* - 12, out of
// the box: safe over all of it.
TEST(TwoParameterCli, DesignAndReportMapOpenAndClosedLoopSideBySide) {
  const std::string json_path = TempPath("hp115-design-map.json");
  const std::string design =
      "hp115 --param alpha --from 0.05 --to 0.6 --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --map n3=-10:5 --quiet ";
  const auto d = RunBifctl("design " + design + "--json " + json_path);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_NE(d.output.find("open loop: 1 curve, 1 codimension-two point; safe for n3 in "
                          "[-1.348552864, 5]; dangerous for n3 in [-10, -1.348552864]\n"),
            std::string::npos)
      << d.output;
  EXPECT_NE(d.output.find("closed loop: 1 curve, 0 codimension-two points; safe for n3 in "
                          "[-10, 5]; never dangerous\n"),
            std::string::npos)
      << d.output;
  const json j = json::parse(ReadFile(json_path));
  const json& maps = j["two_parameter"]["maps"];
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(maps[0]["name"], "open loop");
  EXPECT_NEAR(maps[0]["dangerous"][0][1].get<double>(), -1.3485528644, 1e-8);
  EXPECT_NEAR(maps[0]["curves"][0]["codim2_points"][0]["n3"].get<double>(), -1.3485528644, 1e-8);
  EXPECT_EQ(maps[1]["name"], "closed loop");
  EXPECT_TRUE(maps[1]["dangerous"].empty());
  EXPECT_EQ(maps[1]["safe"][0][0].get<double>(), -10.0);
  EXPECT_EQ(maps[1]["safe"][0][1].get<double>(), 5.0);

  const std::string report_path = TempPath("hp115-design-map.html");
  const auto r = RunBifctl("report " + design + "--no-cycles --out " + report_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("closed loop: 1 curve, 0 codimension-two points; safe for n3 in "
                          "[-10, 5]; never dangerous\n"),
            std::string::npos)
      << r.output;
  const std::string html = ReadFile(report_path);
  EXPECT_NE(html.find("two-parameter-diagram"), std::string::npos);
  EXPECT_NE(html.find("closed loop: safe for n3 in [-10, 5]"), std::string::npos);

  // --map needs the range of the first parameter, and a second one.
  const auto near = RunBifctl(
      "design hp115 --param alpha --near 0.275 --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --map n3=-10:5");
  EXPECT_EQ(near.exit_code, 2) << near.output;
  EXPECT_NE(near.output.find("--map needs --from and --to"), std::string::npos) << near.output;
  const auto same = RunBifctl("report hp115 --param alpha --from 0.05 --to 0.6 --map alpha=0:1");
  EXPECT_EQ(same.exit_code, 2) << same.output;
  EXPECT_NE(same.output.find("the second parameter must differ from alpha"), std::string::npos)
      << same.output;
}

// --lpc: at the GH point the cycles module takes over; the fold of cycles
// lies where l1 < 0 (l2 > 0), just below the Hopf point in alpha, 6% from
// the normal form's prediction 0.09 from the GH point in n3
// (FoldOfCyclesNearGH.Hp115 shows that this error vanishes linearly).
TEST(TwoParameterCli, FoldOfCyclesFromTheGeneralisedHopfPoint) {
  const std::string json_path = TempPath("hp115-lpc.json");
  // alpha from 0.2 (not 0.05): the LPC curve's orbits grow to amplitudes of
  // 100 towards alpha = 0.05, four times the points.
  const auto r = RunBifctl(
      "curve hp115 --params alpha,n3 --range alpha=0.2:0.6 --range n3=-10:5 --set alpha=0.2 "
      "--lpc --lpc-offset 0.05 --json " +
      json_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Fold of cycles near GH (alpha = 0.2753014972, n3 = -1.348552864): at "
                          "n3 = -1.2578125 the orbits of the Hopf point alpha = 0.2753014972 "
                          "turn at alpha = 0.27491"),
            std::string::npos)
      << r.output;
  const json j = json::parse(ReadFile(json_path));
  const json& fold = j["curves"][0]["codim2_points"][0]["fold_of_cycles"];
  ASSERT_TRUE(fold["found"].get<bool>()) << fold.dump();
  const double mu_c = fold["hopf_point"].get<double>();
  const double found = fold["alpha"].get<double>() - mu_c;
  const double predicted = fold["predicted"].get<double>() - mu_c;
  EXPECT_LT(found, 0);
  EXPECT_NEAR(found / predicted, 1.057, 0.005);
  EXPECT_GT(fold["period"].get<double>(), 2.5);
  // The curve of folds of cycles through it, in both parameters: one end at
  // the GH point, where its orbits shrink to the equilibrium (the Bautin
  // normal form: amplitude ~ sqrt(n3 - n3_GH)), the other on the face
  // alpha = 0.2 of the box; every point on the side of the Hopf curve
  // (alpha = 0.2753014972 for every n3) where the orbits exist, n3 above
  // the GH point (l1 < 0, l2 > 0).
  const json& curve = fold["curve"];
  EXPECT_EQ(curve["kind"], "LPC");
  ASSERT_EQ(curve["ends"].size(), 2u);
  EXPECT_EQ(curve["ends"][0]["termination"], "reached_equilibrium");
  EXPECT_EQ(curve["ends"][1]["termination"], "bound");
  const json& first = curve["points"].front();
  EXPECT_NEAR(first["alpha"].get<double>(), 0.2753014972, 1e-7);
  EXPECT_NEAR(first["n3"].get<double>(), -1.348552864, 1e-3);
  EXPECT_LT(first["amplitude"]["p"].get<double>(), 0.2);
  EXPECT_NEAR(curve["points"].back()["alpha"].get<double>(), 0.2, 1e-9);
  for (const json& p : curve["points"]) {
    EXPECT_LT(p["alpha"].get<double>(), 0.2753014972);
    EXPECT_GT(p["n3"].get<double>(), -1.348552864);
  }
}

TEST(TwoParameterCli, MapOfTheBogdanovTakensNormalFormHasBothCurvesThroughTheBTPoint) {
  const std::string json_path = TempPath("bt-map.json");
  const auto r = RunBifctl("map " + SourcePath("tests/models/bogdanov_takens.toml") +
                           " --params b2,b1 --range b1=-1:0.5 --range b2=-1:1 --json " + json_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json j = json::parse(ReadFile(json_path));
  EXPECT_EQ(j["format"], "bifctl-map");
  int folds = 0, hopfs = 0, bt = 0;
  for (const json& c : j["curves"]) {
    (c["kind"] == "LP" ? folds : hopfs) += 1;
    for (const json& p : c["codim2_points"]) {
      if (p["type"] != "BT") continue;
      ++bt;
      EXPECT_NEAR(p["b1"].get<double>(), 0.0, 1e-9);
      EXPECT_NEAR(p["b2"].get<double>(), 0.0, 1e-9);
      EXPECT_NEAR(p["coefficients"]["a"].get<double>(), 1.0, 1e-8);
      EXPECT_NEAR(p["coefficients"]["b"].get<double>(), -1.0, 1e-8);
    }
  }
  EXPECT_EQ(folds, 1);
  EXPECT_EQ(hopfs, 1);
  EXPECT_EQ(bt, 2);  // on each curve
  // No number that is not one.
  EXPECT_EQ(r.output.find("nan"), std::string::npos);
  EXPECT_EQ(r.output.find("inf"), std::string::npos);
}

TEST(TwoParameterCli, BadParametersAndRangesAreBadInput) {
  const std::string base = "curve hp115 --set alpha=0.05 ";
  for (const std::string& bad :
       {std::string("--params alpha --range alpha=0:1 --range n3=-1:1"),
        std::string("--params alpha,alpha --range alpha=0:1"),
        std::string("--params alpha,n3 --range alpha=0:1"),
        std::string("--params alpha,n3 --range alpha=0:1 --range n3=5:1"),
        std::string("--params alpha,n3 --range alpha=0:1 --range n3=-1:1 --range V=1:2"),
        std::string("--params alpha,n3 --range alpha=0:1 --range n3=-1"),
        std::string("--params alpha,nope --range alpha=0:1 --range nope=-1:1"),
        std::string("--params alpha,n3 --range alpha=0.3:1 --range n3=-1:1")}) {
    const auto r = RunBifctl(base + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << bad << "\n" << r.output;
  }
  const auto start =
      RunBifctl(base + "--params alpha,n3 --range alpha=0:1 --range n3=-1:5 --start HB7");
  EXPECT_EQ(start.exit_code, 2) << start.output;
  EXPECT_NE(start.output.find("--start HB7: the sweep has 1 Hopf point(s)"), std::string::npos)
      << start.output;
}

}  // namespace
}  // namespace bifctl
