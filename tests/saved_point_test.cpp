// Starting a run from a labelled point of an earlier run's JSON output
// (io/saved_point.hpp, --start FILE:LABEL): the points read back are the
// ones written, a restarted run continues the branch it came from (the same
// orbits at the same parameter values), a period doubling restarts the
// doubled branch and a branch point of cycles the other branch, and every
// malformed file or label is refused with exit code 2 and a message that
// says what is wrong.
#include "bifctl/io/saved_point.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using nlohmann::json;
using Result = testing::CommandResult;
constexpr auto Bifctl = testing::RunBifctl;

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/bifctl_saved_point_" + name;
}

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// The wing-rock orbits of HP115 with every orbit, written once.
const std::string& Hp115Cycles() {
  static const std::string path = [] {
    const std::string p = TempPath("hp115_cycles.json");
    const Result r =
        Bifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --uz 0.2 --quiet --json " + p);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return p;
  }();
  return path;
}

TEST(SavedPoint, ThePointsReadBackAreTheOnesWritten) {
  ModelPtr model = LoadModel("hp115");
  const ModelInfo& info = model->info();
  const int alpha = info.ParameterIndex("alpha");
  const json run = ReadJson(Hp115Cycles());

  const SavedPoint hopf = ReadSavedPoint(Hp115Cycles() + ":HB1", info);
  EXPECT_EQ(hopf.kind, SavedPointKind::kHopf);
  EXPECT_EQ(hopf.at.p[alpha], run["hopf_points"][0]["mu_c"].get<double>());
  EXPECT_EQ(hopf.at.p[info.ParameterIndex("n3")], 2.65);
  EXPECT_EQ(hopf.at.x.norm(), 0.0);

  const json& branch = run["cycle_branches"][0];
  const SavedPoint bp = ReadSavedPoint(Hp115Cycles() + ":BPC1", info);
  EXPECT_EQ(bp.kind, SavedPointKind::kOrbit);
  EXPECT_EQ(bp.orbit_type, CyclePointType::kBranchPoint);
  // The special points in branch order: UZ1 (alpha = 0.2), BPC1, BPC2.
  ASSERT_EQ(branch["special_points"].size(), 3u);
  EXPECT_EQ(branch["special_points"][0]["label"], "UZ1");
  EXPECT_EQ(branch["special_points"][1]["label"], "BPC1");
  EXPECT_EQ(branch["special_points"][2]["label"], "BPC2");
  const json& point = branch["points"][branch["special_points"][1]["index"].get<int>()];
  EXPECT_EQ(bp.at.p[alpha], point["parameter"].get<double>());
  EXPECT_EQ(bp.orbit.period, point["period"].get<double>());
  EXPECT_EQ(bp.orbit.ntst(), 50);
  EXPECT_EQ(bp.orbit.node_count(), 201);
  EXPECT_EQ(bp.orbit.nodes(2, 17), point["orbit"]["states"]["r"][17].get<double>());
  EXPECT_EQ(bp.at.x, bp.orbit.nodes.col(0));
  EXPECT_NE(bp.Describe().find("the branch point of cycles at alpha = 0.1211111088"),
            std::string::npos)
      << bp.Describe();

  // Any point by branch and index.
  const SavedPoint c = ReadSavedPoint(Hp115Cycles() + ":C1.12", info);
  EXPECT_EQ(c.at.p[alpha], branch["points"][12]["parameter"].get<double>());
  const SavedPoint e = ReadSavedPoint(Hp115Cycles() + ":E1.3", info);
  EXPECT_EQ(e.kind, SavedPointKind::kEquilibrium);
  EXPECT_EQ(e.at.p[alpha], run["equilibrium_branch"]["points"][3]["parameter"].get<double>());
}

// From an orbit of the branch: the same orbits where the two runs meet.
TEST(SavedPoint, ARunRestartedFromAnOrbitContinuesItsBranch) {
  const std::string out = TempPath("restart.json");
  const Result r = Bifctl("cycles hp115 --param alpha --to 0.1 --uz 0.2 --quiet --start " +
                          Hp115Cycles() + ":C1.10 --json " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto uz = [](const json& run) {
    for (const json& p : run["cycle_branches"][0]["points"])
      if (p["type"] == "UZ") return p;
    ADD_FAILURE() << "no UZ point";
    return json();
  };
  const json a = uz(ReadJson(Hp115Cycles())), b = uz(ReadJson(out));
  EXPECT_NEAR(b["period"].get<double>(), a["period"].get<double>(), 1e-9);
  EXPECT_NEAR(b["amplitude"]["beta"].get<double>(), a["amplitude"]["beta"].get<double>(), 1e-8);
  EXPECT_NE(r.output.find("from " + Hp115Cycles() + ":C1.10 (the periodic orbit at alpha ="),
            std::string::npos)
      << r.output;
}

// At a branch point of cycles: the other branch, as --switch finds it.
TEST(SavedPoint, ABranchPointOfCyclesRestartsTheOtherBranch) {
  const Result r =
      Bifctl("cycles hp115 --param alpha --to 0.1 --quiet --start " + Hp115Cycles() + ":BPC1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the branch point of cycles at alpha = 0.1211111088 (period "
                          "2.6647912), one side: "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the branch closed on itself"), std::string::npos) << r.output;
}

// Rossler: the first period doubling, saved, restarts the doubled branch,
// which has the second period doubling of the cascade (docs/cycles.md).
TEST(SavedPoint, APeriodDoublingRestartsTheDoubledBranch) {
  const std::string first = TempPath("rossler.json"), second = TempPath("rossler_pd.json");
  const std::string model = testing::SourcePath("models/rossler.toml");
  Result r = Bifctl("cycles " + model + " --param a --from 0.1 --to 0.4 --quiet --json " + first);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = Bifctl("cycles " + model + " --param a --to 0.4 --quiet --start " + first + ":PD1 --json " +
             second);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json doubled = ReadJson(second)["cycle_branches"][0];
  bool found = false;
  for (const json& sp : doubled["special_points"])
    if (sp["type"] == "PD") {
      found = true;
      EXPECT_NEAR(sp["parameter"].get<double>(), 0.3747579648, 1e-7);
      EXPECT_NEAR(sp["period"].get<double>(), 12.41267495, 1e-6);
      EXPECT_EQ(sp["label"], "PD1");
      break;
    }
  EXPECT_TRUE(found) << r.output;
}

// An equilibrium branch from a Hopf point of a cycles run, in another
// parameter: it starts at the saved state and parameter values.
TEST(SavedPoint, AnEquilibriumBranchStartsAtTheSavedPoint) {
  const std::string out = TempPath("continue.json");
  const Result r = Bifctl("continue hp115 --param n3 --to 0 --quiet --start " + Hp115Cycles() +
                          ":HB1 --json " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json branch = ReadJson(out)["branches"][0];
  EXPECT_EQ(branch["points"][0]["parameter"].get<double>(), 2.65);
  EXPECT_EQ(branch["fixed_parameters"]["alpha"].get<double>(),
            ReadJson(Hp115Cycles())["hopf_points"][0]["mu_c"].get<double>());
  // --set applies on top of the saved point.
  const Result set = Bifctl("continue hp115 --param n3 --to 0 --quiet --set V=80 --start " +
                            Hp115Cycles() + ":HB1 --json " + out);
  ASSERT_EQ(set.exit_code, 0) << set.output;
  EXPECT_EQ(ReadJson(out)["branches"][0]["fixed_parameters"]["V"].get<double>(), 80.0);
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(SavedPoint, BadLabelsAndFilesAreRefusedWithTheReason) {
  auto refused = [](const std::string& args, const std::string& words) {
    const Result r = Bifctl(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << args << "\n" << r.output;
  };
  const std::string cycles = Hp115Cycles();
  refused("cycles hp115 --param alpha --to 0.1 --start " + cycles + ":XY7",
          "XY7: no such label in the file; its labels: HB1, UZ1, BPC1, BPC2");
  refused("cycles hp115 --param alpha --to 0.1 --start " + cycles + ":E1.2",
          "an equilibrium, not a Hopf point or an orbit");
  refused("continue hp115 --param alpha --to 0.1 --start " + cycles + ":BPC2",
          "a periodic orbit; continue follows equilibria");
  refused("continue lorenz --param rho --to 1 --start " + cycles + ":HB1",
          "was written for a model with the states [beta, p, r, phi]; this model (lorenz) has "
          "[x, y, z]");
  refused("continue hp115 --param alpha --to 0.1 --start " + cycles, "expected FILE:LABEL");
  refused("continue hp115 --param alpha --to 0.1 --start " + TempPath("absent.json") + ":HB1",
          "cannot open the saved run");
  refused("continue hp115 --param alpha --to 0.1 --start " +
              Write("truncated.json", "{\"model\": {\"states\": [1, 2\n") + ":HB1",
          "truncated.json:2:1: error: not JSON");
  refused("continue hp115 --param alpha --to 0.1 --start " +
              Write("deep.json", std::string(100, '[') + std::string(100, ']')) + ":HB1",
          "nested deeper than 64 levels");
  // The same label on two branches: say which.
  json run = ReadJson(cycles);
  json twice = {{"model", run["model"]},
                {"branches", {run["equilibrium_branch"], run["equilibrium_branch"]}}};
  for (json& b : twice["branches"]) b["normal_forms"] = {run["hopf_points"][0]};
  const std::string two = Write("two.json", twice.dump());
  refused("cycles hp115 --param alpha --to 0.1 --start " + two + ":HB1",
          "HB1: on several branches: say which, 1.HB1 or 2.HB1");
  const Result chosen =
      Bifctl("cycles hp115 --param alpha --to 0.2 --quiet --start " + two + ":2.HB1");
  EXPECT_EQ(chosen.exit_code, 0) << chosen.output;
  // Orbits not written.
  const std::string bare = TempPath("bare.json");
  ASSERT_EQ(
      Bifctl("cycles hp115 --param alpha --from 0.1 --to 0.6 --no-orbits --quiet --json " + bare)
          .exit_code,
      0);
  refused("cycles hp115 --param alpha --to 0.1 --start " + bare + ":C1.3",
          "the file holds no orbit for this point");
}

}  // namespace
}  // namespace bifctl
