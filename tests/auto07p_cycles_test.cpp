// Periodic orbits against AUTO-07p: on HP115 (wing rock, with two branch
// points of cycles), the quintic subcritical Hopf normal form (a fold of
// cycles) and the Roessler system (a period-doubling cascade, with the
// switch to the doubled branch), the period and the amplitude of every
// state at the same parameter values agree to 1e-6 relative, and the same
// cycle bifurcations are found. AUTO is run by tests/auto07p/
// run_auto_cycles.py (see tests/auto07p/README.md for the approach); the
// test skips with a message when AUTO-07p or gfortran is missing.
//
// The amplitudes of AUTO's orbits are measured with the same routine as
// bifctl's (MeasureOrbit on AUTO's mesh and nodes), so that both are
// (max - min)/2 of the piecewise polynomial, not of its nodes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cyclecurves/cycle_curve.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/text_model.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

constexpr int kAutoUnavailable = 77;
constexpr double kRelTol = 1e-6;

struct CommandResult {
  int exit_code;
  std::string output;
};

CommandResult RunCommand(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command};
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string Driver() {
  std::string python = "python3";
  if (const char* p = std::getenv("BIFCTL_PYTHON"); p != nullptr && *p) {
    python = p;
  } else if (::access("/usr/bin/python3", X_OK) == 0) {
    python = "/usr/bin/python3";
  }
  return python + " '" + testing::SourcePath("tests/auto07p/run_auto_cycles.py") + "'";
}

struct AutoSpecial {
  int run;
  std::string type;
  double parameter, period;
};
struct AutoOrbit {
  int run;
  double parameter;
  PeriodicOrbit orbit;
};
// A labelled point of AUTO's curve of cycle bifurcations (runs 5 and 6).
struct AutoCurvePoint {
  int run;
  std::string type;
  double first, second, period;
};
struct AutoResult {
  std::vector<AutoSpecial> special;
  std::vector<AutoOrbit> orbits;
  std::vector<AutoCurvePoint> curve;
};

AutoResult ParseAuto(const std::string& output, int dimension) {
  AutoResult r;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string kind;
    fields >> kind;
    if (kind == "curve") {
      AutoCurvePoint c;
      fields >> c.run >> c.type >> c.first >> c.second >> c.period;
      r.curve.push_back(c);
    } else if (kind == "special") {
      AutoSpecial s;
      fields >> s.run >> s.type >> s.parameter >> s.period;
      r.special.push_back(s);
    } else if (kind == "orbit") {
      AutoOrbit o;
      std::string type;
      int ntst = 0, ncol = 0, ntpl = 0;
      fields >> o.run >> type >> o.parameter >> o.orbit.period >> ntst >> ncol >> ntpl;
      o.orbit.ncol = ncol;
      o.orbit.mesh.resize(ntst + 1);
      o.orbit.nodes.resize(dimension, ntpl);
      for (int c = 0; c < ntpl && std::getline(in, line); ++c) {
        std::istringstream node(line);
        std::string tag;
        double t = 0;
        node >> tag >> t;
        for (int k = 0; k < dimension; ++k) node >> o.orbit.nodes(k, c);
        if (c % ncol == 0) o.orbit.mesh[c / ncol] = t;
      }
      r.orbits.push_back(o);
    }
  }
  return r;
}

class Auto07pCyclesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandResult check = RunCommand(Driver() + " --check");
    if (check.exit_code != 0) {
      GTEST_SKIP() << "AUTO-07p cycle cross-check skipped: "
                   << (check.exit_code == kAutoUnavailable ? check.output
                                                           : "the driver failed: " + check.output);
    }
  }

  static AutoResult RunAuto(const std::string& arguments, int dimension) {
    const CommandResult r = RunCommand(Driver() + " " + arguments);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return ParseAuto(r.output, dimension);
  }

  // Every AUTO user point of `run` against the bifctl user point met in the
  // same order at the same parameter value.
  static void CompareOrbits(const AutoResult& a, int run, const CycleBranch& b) {
    std::vector<const CyclePoint*> ours;
    for (const auto& p : b.points)
      if (p.type == CyclePointType::kUserValue) ours.push_back(&p);
    size_t next = 0;
    int compared = 0;
    for (const AutoOrbit& o : a.orbits) {
      if (o.run != run) continue;
      // AUTO also stops at its UZSTOP value, bifctl at the range's end.
      const CyclePoint* match = nullptr;
      for (size_t k = next; k < ours.size(); ++k) {
        if (std::abs(ours[k]->parameter - o.parameter) <
            1e-8 * std::max(1.0, std::abs(o.parameter))) {
          match = ours[k];
          next = k + 1;
          break;
        }
      }
      if (match == nullptr && std::abs(b.points.back().parameter - o.parameter) < 1e-8)
        match = &b.points.back();
      ASSERT_NE(match, nullptr) << "no bifctl orbit at " << o.parameter;
      const OrbitMeasures theirs = MeasureOrbit(o.orbit);
      const double period_error = std::abs(match->period() / o.orbit.period - 1.0);
      double amplitude_error = 0.0, largest = 0.0;
      for (int k = 0; k < theirs.maximum.size(); ++k)
        largest = std::max(largest, theirs.Amplitude(k));
      for (int k = 0; k < theirs.maximum.size(); ++k)
        amplitude_error = std::max(amplitude_error,
                                   std::abs(match->Amplitude(k) - theirs.Amplitude(k)) / largest);
      std::printf(
          "  run %d  %-12.10g period %-16.12g (AUTO %-16.12g) rel %.1e   amplitude rel %.1e\n", run,
          o.parameter, match->period(), o.orbit.period, period_error, amplitude_error);
      EXPECT_LT(period_error, kRelTol) << "at " << o.parameter;
      EXPECT_LT(amplitude_error, kRelTol) << "at " << o.parameter;
      ++compared;
    }
    EXPECT_GT(compared, 0);
  }

  // The same sequence of cycle bifurcations, at the same parameter values.
  static void CompareSpecial(const AutoResult& a, int run, const CycleBranch& b, double tolerance) {
    std::vector<std::pair<std::string, double>> theirs, ours;
    for (const AutoSpecial& s : a.special) {
      if (s.run != run) continue;
      if (s.type == "LP" || s.type == "BP" || s.type == "PD" || s.type == "TR")
        theirs.emplace_back(s.type == "LP" ? "LPC" : s.type == "TR" ? "NS" : s.type, s.parameter);
    }
    for (int i : b.special) {
      const CyclePoint& p = b.points[i];
      if (p.type != CyclePointType::kUserValue) ours.emplace_back(ToString(p.type), p.parameter);
    }
    ASSERT_EQ(theirs.size(), ours.size());
    for (size_t k = 0; k < ours.size(); ++k) {
      std::printf("  run %d  %-4s bifctl %-16.12g AUTO %-16.12g\n", run, ours[k].first.c_str(),
                  ours[k].second, theirs[k].second);
      EXPECT_EQ(ours[k].first, theirs[k].first);
      EXPECT_NEAR(ours[k].second, theirs[k].second, tolerance);
    }
  }

  // Every UZ point of AUTO's curve against bifctl's point at the same value
  // of the second parameter: the first parameter and the period to 1e-7.
  // AUTO-07p 0.9.2 labels no codimension-two point on these curves (only
  // UZ, EP, MX, and LP where the curve turns in the first parameter):
  // neither does bifctl.
  static void SameCodimTwoPoints(const AutoResult& a, const CycleCurve& curve) {
    for (const AutoCurvePoint& c : a.curve)
      EXPECT_TRUE(c.type == "UZ" || c.type == "EP" || c.type == "MX" || c.type == "LP")
          << "AUTO label " << c.type << " at " << c.second;
    EXPECT_TRUE(curve.codim2.empty()) << ToString(curve.codim2.front().type);
  }

  static void CompareCurve(const AutoResult& a, const CycleCurve& curve, int expected) {
    int compared = 0;
    for (const AutoCurvePoint& c : a.curve) {
      if (c.type != "UZ") continue;
      const CycleCurvePoint* match = nullptr;
      for (const CycleCurvePoint& p : curve.points)
        if (p.user_value && std::abs(p.second - c.second) < 1e-9 * (1 + std::abs(c.second)))
          match = &p;
      ASSERT_NE(match, nullptr) << "no bifctl point at " << c.second;
      std::printf(
          "  %s curve at %-6.4g  %s: bifctl %-16.12g AUTO %-16.12g  period %-14.10g (AUTO "
          "%-14.10g)\n",
          ToString(curve.kind).c_str(), c.second, curve.first_name.c_str(), match->first, c.first,
          match->period, c.period);
      EXPECT_NEAR(match->first, c.first, 1e-7 * (1 + std::abs(c.first))) << "at " << c.second;
      EXPECT_NEAR(match->period, c.period, 1e-7 * c.period) << "at " << c.second;
      ++compared;
    }
    EXPECT_EQ(compared, expected);
  }

  static CycleOptions Options(int ntst, double from, double to, std::vector<double> uz) {
    CycleOptions o;
    o.ntst = ntst;
    o.parameter_min = std::min(from, to);
    o.parameter_max = std::max(from, to);
    // Tight, but above the rounding floor of the nearly singular systems
    // next to HP115's second branch point: at 1e-11 whether the corrector
    // gets across depends on the order of the sums in the solver.
    o.newton_tolerance = 1e-10;
    o.max_step = 0.05;
    o.user_values = std::move(uz);
    return o;
  }
};

TEST_F(Auto07pCyclesTest, Hp115WingRockBranch) {
  ModelPtr model = LoadModel("hp115");
  const std::vector<double> uz = {0.27, 0.25, 0.2, 0.15, 0.12};
  const AutoResult a = RunAuto("hp115 --uzr 0.27,0.25,0.2,0.15,0.12", 4);
  ASSERT_FALSE(a.special.empty());
  const HopfNormalForm h = ComputeHopfNormalForm(
      *model, testing::DefaultsWith(*model, "alpha", a.special[0].parameter), 0);
  EXPECT_NEAR(h.mu_c, a.special[0].parameter, 1e-8);
  CycleOptions o = Options(50, 0.1, 0.6, uz);
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  CompareOrbits(a, 2, b);
  // AUTO's Newton iteration does not converge at the branch points with
  // tight tolerances and then reports none: its own recommended ones
  // (EPSL = EPSU = 1e-7, EPSS = 1e-5) find both, located to about 1e-6.
  const AutoResult loose =
      RunAuto("hp115 --set 'EPSL = 1e-7, EPSU = 1e-7, EPSS = 1e-5, ITMX = 8'", 4);
  CompareSpecial(loose, 2, b, 2e-6);
  EXPECT_EQ(b.CountOf(CyclePointType::kBranchPoint), 2);
}

TEST_F(Auto07pCyclesTest, QuinticFoldOfCycles) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  const AutoResult a = RunAuto("hopf_quintic --uzr -0.2,-0.1,0.5", 2);
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, testing::DefaultsWith(*model, "mu", 0.01), 0);
  EXPECT_NEAR(h.mu_c, a.special[0].parameter, 1e-8);
  CycleOptions o = Options(30, -0.6, 0.6, {-0.2, -0.1, 0.5});
  o.max_step = 0.1;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  CompareOrbits(a, 2, b);
  CompareSpecial(a, 2, b, 1e-7);
  EXPECT_EQ(b.CountOf(CyclePointType::kFold), 1);
}

TEST_F(Auto07pCyclesTest, RosslerPeriodDoublingCascade) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/rossler.toml"));
  const AutoResult a = RunAuto("rossler --uzr 0.2,0.3,0.38,0.39 --pd-switch", 3);
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, testing::DefaultsWith(*model, "a", 0.13), 0);
  EXPECT_NEAR(h.mu_c, a.special[0].parameter, 1e-8);
  CycleOptions o = Options(50, 0.1, 0.4, {0.2, 0.3, 0.38, 0.39});
  o.max_step = 0.1;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  CompareOrbits(a, 2, b);
  CompareSpecial(a, 2, b, 1e-7);
  ASSERT_EQ(b.CountOf(CyclePointType::kPeriodDoubling), 1);
  // The doubled branch, with twice the mesh (as AUTO's run 3).
  int pd = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kPeriodDoubling) pd = i;
  CycleOptions o2 = o;
  o2.ntst = 100;
  const CycleBranch doubled =
      ContinueCycles(model, b.base, 0, StartFromPeriodDoubling(*model, b, pd, o2), o2);
  EXPECT_NEAR(doubled.points.front().period(), 2 * b.points[pd].period(), 1e-9);
  CompareOrbits(a, 3, doubled);
  CompareSpecial(a, 3, doubled, 1e-7);
}

// The curve of period doublings of the Roessler orbits in (a, c), from the
// period doubling at c = 4: AUTO's UZ points at c = 3.8, 4.2 and 4.4.
TEST_F(Auto07pCyclesTest, RosslerPeriodDoublingCurve) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/rossler.toml"));
  const AutoResult a = RunAuto("rossler --curve 3 PD 3.8,4.2,4.4", 3);
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, testing::DefaultsWith(*model, "a", 0.13), 0);
  CycleOptions o = Options(50, 0.1, 0.4, {});
  o.max_step = 0.1;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  int pd = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kPeriodDoubling) pd = i;
  ASSERT_GE(pd, 0);
  CycleCurveOptions options;
  options.first_min = 0.1, options.first_max = 0.6;
  options.second_min = 3.7, options.second_max = 4.5;
  options.second_values = {3.8, 4.2, 4.4};
  options.newton_tolerance = 1e-10;
  const CycleCurve curve = ContinueCycleCurve(model, b, pd, 2, options);
  CompareCurve(a, curve, 3);
  SameCodimTwoPoints(a, curve);
}

// The fold of cycles of the quintic Hopf normal form in (mu, omega): mu =
// -1/4 for every omega, period 2 pi / omega; AUTO's UZ points at omega =
// 0.5, 1.5 and 2.
TEST_F(Auto07pCyclesTest, QuinticFoldOfCyclesCurve) {
  ModelPtr model = TextModel::LoadFile(testing::SourcePath("models/hopf_quintic.toml"));
  const AutoResult a = RunAuto("hopf_quintic --curve 2 LP 0.5,1.5,2", 2);
  const HopfNormalForm h =
      ComputeHopfNormalForm(*model, testing::DefaultsWith(*model, "mu", 0.0), 0);
  CycleOptions o = Options(30, -0.6, 0.6, {});
  o.max_step = 0.1;
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  int fold = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kFold) fold = i;
  ASSERT_GE(fold, 0);
  CycleCurveOptions options;
  options.first_min = -1, options.first_max = 1;
  options.second_min = 0.4, options.second_max = 2.1;
  options.second_values = {0.5, 1.5, 2.0};
  options.newton_tolerance = 1e-10;
  const CycleCurve curve = ContinueCycleCurve(model, b, fold, 1, options);
  CompareCurve(a, curve, 3);
  SameCodimTwoPoints(a, curve);
  for (const CycleCurvePoint& p : curve.points) {
    EXPECT_NEAR(p.first, -0.25, 1e-9);
    EXPECT_NEAR(p.period, 2 * M_PI / p.second, 1e-8 * p.period);
  }
}

// HP115's curve of folds of cycles in (alpha, n3), from the fold of the
// wing-rock orbits at n3 = -1 (alpha = 0.2687): AUTO's UZ points on both
// sides of the start, and the end at the generalised Hopf point of the Hopf
// curve (n3 = -1.3486), where AUTO's run towards it stops too.
TEST_F(Auto07pCyclesTest, Hp115FoldOfCyclesCurveInAlphaAndN3) {
  ModelPtr model = LoadModel("hp115");
  const AutoResult a = RunAuto("hp115 --set 'PAR = {2: -1.0}' --curve 2 LP -1.3,-1.2,-0.8,-0.7", 4);
  OperatingPoint at = testing::DefaultsWith(*model, "n3", -1.0);
  at.p[model->info().ParameterIndex("alpha")] = 0.2753;
  const HopfNormalForm h = ComputeHopfNormalForm(*model, at, 0);
  CycleOptions o = Options(50, 0.1, 0.6, {});
  const CycleBranch b = ContinueCycles(model, h.point, 0, StartFromHopf(*model, h, o), o);
  int fold = -1;
  for (int i : b.special)
    if (b.points[i].type == CyclePointType::kFold) fold = i;
  ASSERT_GE(fold, 0);
  ASSERT_TRUE(b.points[fold].fold_of_cycles.has_value());
  CycleCurveOptions options;
  options.first_min = 0.1, options.first_max = 0.6;
  options.second_min = -1.5, options.second_max = -0.65;
  options.second_values = {-1.3, -1.2, -0.8, -0.7};
  options.newton_tolerance = 1e-10;
  options.max_step = 0.02;
  const CycleCurve curve =
      ContinueCycleCurve(model, b, fold, model->info().ParameterIndex("n3"), options);
  CompareCurve(a, curve, 4);
  SameCodimTwoPoints(a, curve);
  // The end at the GH point: bifctl's last two points bracket AUTO's end.
  ASSERT_EQ(curve.ends.size(), 2u);
  EXPECT_EQ(curve.ends.front().first, CycleCurveTermination::kEquilibrium);
  double auto_end = 0.0;
  for (const AutoCurvePoint& c : a.curve)
    if (c.run == 5 && c.type == "EP") auto_end = c.second;
  EXPECT_NEAR(auto_end, -1.34855, 5e-5);
  EXPECT_NEAR(curve.points.front().second, auto_end, 5e-5);
  // Along the curve the fold's coefficient stays positive (the orbit of
  // shorter period attracts) and falls towards the GH point.
  for (const CycleCurvePoint& p : curve.points) {
    ASSERT_TRUE(p.fold_of_cycles.has_value());
    EXPECT_GT(p.fold_of_cycles->b, 0.0);
  }
}

// The benchmark of the curves against AUTO-07p (bench/compare_auto_cycle_curves.sh,
// whose figures the README and docs/cycle-curves.md quote) runs and prints
// both tools' points, times and the ratio for both curves; here one run of
// 20 steps each way (the figures themselves are timings, not tested).
TEST_F(Auto07pCyclesTest, CurveBenchmarkScriptRuns) {
  const std::string binary = BIFCTL_BINARY;
  const std::string build = binary.substr(0, binary.rfind('/'));
  const CommandResult r = RunCommand(
      "bash " + testing::SourcePath("bench/compare_auto_cycle_curves.sh") + " " + build + " 1 20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("HP115 folds of cycles in (alpha, n3)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Roessler period doublings in (a, c)"), std::string::npos) << r.output;
  int ratios = 0;
  for (size_t at = r.output.find("ratio AUTO / bifctl per point"); at != std::string::npos;
       at = r.output.find("ratio AUTO / bifctl per point", at + 1)) {
    const double ratio = std::stod(r.output.substr(at + 30));
    EXPECT_GT(ratio, 0.0);
    EXPECT_TRUE(std::isfinite(ratio));
    ++ratios;
  }
  EXPECT_EQ(ratios, 2) << r.output;
  // Both tools took points on both curves: "  bifctl ... N points".
  for (const char* tool : {"  AUTO-07p ", "  bifctl   "}) {
    int rows = 0;
    for (size_t at = r.output.find(tool); at != std::string::npos;
         at = r.output.find(tool, at + 1)) {
      const size_t points = r.output.find(" points", at);
      ASSERT_NE(points, std::string::npos);
      const size_t start = r.output.rfind(' ', points - 1);
      EXPECT_GT(std::stoi(r.output.substr(start + 1, points - start - 1)), 5) << r.output;
      ++rows;
    }
    EXPECT_EQ(rows, 2) << tool << r.output;
  }
}

}  // namespace
}  // namespace bifctl
