// Independent cross-check of the two-parameter continuation (twoparam/)
// against AUTO-07p, on AUTO's demo ab (models/ab.toml; tests/auto07p/ab.f90
// for AUTO) in (p1, p2) at p3 = 2 and in (p1, p3) at p2 = 14, and on
// Lorenz-84 (models/lorenz84.toml, lorenz84.f90) in (F, G): the fold curves
// from the folds LP1, LP2 and the Hopf curve from the Hopf point HB1 of the
// sweep in the first parameter, computed by the library (ContinueFoldCurve,
// ContinueHopfCurve) and by `bifctl curve --json`. AUTO is run by
// tests/auto07p/run_auto_twoparam.py (AUTO's own fold and Hopf curve
// continuation, ISW = 2, both ways from each point).
//
// Checked, for every curve:
//  * every point AUTO prints lies on bifctl's curve: bifctl's defining
//    system, solved at AUTO's value of one component, gives AUTO's other
//    components and omega;
//  * bifctl's points lie on AUTO's curve: AUTO, asked (UZR) for points at
//    the parameter values of some of bifctl's, gives bifctl's other
//    parameter, states and omega;
//  * the same codimension-two points with the same types: BT, CP and ZH in
//    both parameters to 1e-8; GH to 5e-5 against AUTO's label (AUTO's GH
//    test function is the first Lyapunov coefficient by finite
//    differences, off by about 1e-5) and to 1e-8 against the zero of the
//    exact coefficient (ab.f90's PVLS, from derivatives written out by
//    hand) that AUTO locates on its own curve; AUTO's GH label next to its
//    ZH on Lorenz-84's Hopf curve, where l1 changes sign through a pole, is
//    no GH point and bifctl reports none;
//  * l1 at the Hopf points of AUTO's curves, against the exact one (1e-8)
//    and AUTO's finite-difference one;
//  * BT, CP and ZH against their closed forms, for both tools;
//  * the ends of the curves on the box.
// AUTO-07p 0.9.x computes no normal-form coefficients at BT, CP or GH (no
// a, b, c, l2); l2 is checked against the fold of cycles AUTO finds near
// ab's GH point (the last test). The tests skip with a message when
// AUTO-07p (or gfortran, or python3) is missing.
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

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/text_model.hpp"
#include "bifctl/twoparam/fold_curve.hpp"
#include "bifctl/twoparam/hopf_curve.hpp"
#include "bifctl/twoparam/two_parameter.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kAutoUnavailable = 77;

// Tolerances; tests/auto07p/README.md has what is measured (AUTO prints 11
// significant digits; its runs use EPSL = EPSU = 1e-10, EPSS = 1e-11).
// Matched points: parameters relative, states and omega times 1 + |value|.
constexpr double kCurveTol = 1e-8;
constexpr double kBtTol = 1e-8;    // BT, both parameters, relative
constexpr double kCuspTol = 1e-8;  // CP, both parameters, relative
constexpr double kZhTol = 1e-8;    // ZH, both parameters, relative
// AUTO's GH (finite-difference l1, noise and bias of about 1e-5): relative.
constexpr double kAutoGhTol = 5e-5;
constexpr double kGhTol = 1e-8;  // GH against the zero of the exact l1 on AUTO's curve
constexpr double kL1Tol = 1e-8;  // l1 against the exact one, times 1 + |l1|
// l1 against AUTO's finite-difference one (printed to 6 digits), times
// 1 + |l1|, where omega^2 >= 0.1 (6e-5 measured).
constexpr double kAutoL1Tol = 2e-4;
constexpr double kClosedFormTol = 1e-10;  // bifctl's BT and CP against the closed forms

struct CommandResult {
  int exit_code;
  std::string output;
};

CommandResult RunCommand(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command};
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string Quote(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// $BIFCTL_PYTHON, else the system's python3 (a python3 found first on PATH
// may be a slow version-manager shim).
std::string Driver() {
  std::string python = "python3";
  if (const char* p = std::getenv("BIFCTL_PYTHON"); p != nullptr && *p) {
    python = Quote(p);
  } else if (::access("/usr/bin/python3", X_OK) == 0) {
    python = "/usr/bin/python3";
  }
  return python + " " + Quote(testing::SourcePath("tests/auto07p/run_auto_twoparam.py"));
}

double RelDiff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

double StateDiff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return ((a - b).array().abs() / (1.0 + b.array().abs())).maxCoeff();
}

// Near a Bogdanov-Takens point omega -> 0 is known only to the absolute
// accuracy of kappa = det f_x (AUTO's states to 11 digits): |d omega| /
// (1 + omega).
double OmegaDiff(double a, double b) { return std::abs(a - b) / (1.0 + std::abs(b)); }

// ------------------------------------------------------------------ the cases

// A model (its AUTO equations tests/auto07p/AUTO_MODEL.f90 and c.AUTO_MODEL,
// the same model for bifctl in MODEL_FILE), two of its parameters and their
// box; the sweep is in the first at the other parameters' defaults.
struct Case {
  std::string name;  // of the test
  std::string auto_model, model_file;
  std::string first, second;
  std::vector<std::string> states;
  double first_min, first_max, second_min, second_max;
  // The AUTO model's PVLS puts the exact l1 in PAR(4).
  bool exact_l1 = false;
  int gh_count = 0;  // generalised Hopf points on the Hopf curve
  // GH labels AUTO puts next to its ZH label on the Hopf curve, where its
  // GH test function (l1) changes sign through its pole (no GH point).
  int auto_gh_at_zh = 0;
  // Closed forms: the points (first, second, state) of a type.
  std::map<std::string, std::vector<std::pair<Eigen::Vector2d, Eigen::VectorXd>>> exact;
};

// AUTO's demo ab, u1' = -u1 + p1 (1 - u1) e^u2, u2' = -u2 + p1 p2 (1 - u1)
// e^u2 - p3 u2. On its branch of equilibria u1 = (1 + p3) u2 / p2 and p1 =
// u1 e^-u2 / (1 - u1); folds where p2 u1 (1 - u1) = 1 + p3, the trace
// vanishes where p2 u1 = 2 + p3 + u1 / (1 - u1). Both at once (BT): in (p1,
// p2) at p3 = 2, u1 = 1/3 and p2 = 27/2; in (p1, p3) at p2 = 14, 14 u1^3 -
// 14 u1^2 + 1 = 0, two roots in (0, 1). The cusp: u1 = 1/2 (p2 = 4 (1 +
// p3)).
std::pair<Eigen::Vector2d, Eigen::VectorXd> AbPoint(double u1, double p2, double p3, bool in_p2) {
  const double u2 = p2 * u1 / (1 + p3);
  Eigen::VectorXd x(2);
  x << u1, u2;
  return {Eigen::Vector2d(u1 * std::exp(-u2) / (1 - u1), in_p2 ? p2 : p3), x};
}

double BtCubicRoot(double lo, double hi) {
  auto f = [](double u) { return 14 * u * u * u - 14 * u * u + 1; };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0) == (f(lo) > 0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Case AbCase(const std::string& second) {
  Case c{"Ab" + std::string(second == "p2" ? "P1P2" : "P1P3"),
         "ab",
         "models/ab.toml",
         "p1",
         second,
         {"u1", "u2"}};
  c.exact_l1 = true;
  if (second == "p2") {
    c.first_min = 0, c.first_max = 0.35, c.second_min = 8, c.second_max = 20;
    c.gh_count = 1;
    c.exact["BT"] = {AbPoint(1.0 / 3, 13.5, 2, true)};
    c.exact["CP"] = {AbPoint(0.5, 12, 2, true)};
  } else {
    c.first_min = 0, c.first_max = 0.8, c.second_min = 0, c.second_max = 6;
    c.gh_count = 2;
    for (double u : {BtCubicRoot(0.3, 0.35), BtCubicRoot(0.9, 0.95)})
      c.exact["BT"].push_back(AbPoint(u, 14, 14 * u * (1 - u) - 1, false));
    c.exact["CP"] = {AbPoint(0.5, 14, 2.5, false)};
  }
  return c;
}

// Lorenz-84, x' = -y^2 - z^2 - a x + a F, y' = x y - b x z - y + G, z' =
// b x y + x z - z, a = 1/4, b = 4, in (F, G). At the zero-Hopf point the
// trace -a + 2 (x - 1) and the determinant of f_x vanish: x = 1 + a/2; the
// equilibrium there has y = -G (x - 1) / D, z = G b x / D with D = (x -
// 1)^2 + b^2 x^2, so det f_x = -a D + k G^2 and F = x + (y^2 + z^2) / a.
Case Lorenz84Case() {
  Case c{"Lorenz84", "lorenz84", "models/lorenz84.toml", "F", "G", {"x", "y", "z"}, 0, 3, 0, 2};
  const double a = 0.25, b = 4, x = 1 + a / 2, d = (x - 1) * (x - 1) + b * b * x * x;
  auto det = [&](double g) {
    const double y = -g * (x - 1) / d, z = g * b * x / d;
    Eigen::Matrix3d J;
    J << -a, -2 * y, -2 * z, y - b * z, x - 1, -b * x, b * y + z, b * x, x - 1;
    return J.determinant();
  };
  const double g = std::sqrt(a * d / (det(1.0) + a * d));
  Eigen::VectorXd state(3);
  state << x, -g * (x - 1) / d, g * b * x / d;
  const double f = x + state.tail(2).squaredNorm() / a;
  c.exact["ZH"] = {{Eigen::Vector2d(f, g), state}};
  c.auto_gh_at_zh = 1;
  return c;
}

// -------------------------------------------------------------- AUTO's side

struct AutoPoint {
  std::string type;  // BT, CP, GH, ZH, UZ, EP, MX or "-"
  int pt = 0;
  double first = 0, second = 0;
  Eigen::VectorXd x;
  std::optional<double> period, gh;  // PAR(11), AUTO's GH test function
  std::vector<double> monitors;      // PAR(4): the exact l1 (ab.f90's PVLS)
};

struct AutoCurveRun {
  std::string label, kind, direction, end;
  std::vector<AutoPoint> points;
};

struct AutoSweepPoint {
  std::string type, label;
  double first = 0;
  Eigen::VectorXd x;
};

struct AutoTwoParameter {
  std::vector<AutoSweepPoint> sweep;
  std::vector<AutoCurveRun> runs;
  std::string command, output;
  std::vector<const AutoCurveRun*> RunsOf(const std::string& label) const {
    std::vector<const AutoCurveRun*> out;
    for (const AutoCurveRun& r : runs)
      if (r.label == label) out.push_back(&r);
    return out;
  }
};

std::optional<double> Value(const std::string& field) {
  if (field == "-") return std::nullopt;
  return std::stod(field);
}

AutoTwoParameter RunAuto(const Case& c, const std::string& extra) {
  std::ostringstream command;
  command.precision(17);
  command << Driver() << " " << c.auto_model << " --second " << c.second << " --range " << c.first
          << "=" << c.first_min << ":" << c.first_max << " --range " << c.second << "="
          << c.second_min << ":" << c.second_max << (c.exact_l1 ? " --monitor 4" : "") << extra;
  AutoTwoParameter a;
  a.command = command.str();
  const CommandResult r = RunCommand(a.command + " 2>&1");
  a.output = r.output;
  EXPECT_EQ(r.exit_code, 0) << a.command << "\n" << r.output;
  std::istringstream lines(r.output);
  std::string line;
  int states = -1;
  AutoCurveRun* run = nullptr;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::vector<std::string> f;
    for (std::string w; in >> w;) f.push_back(w);
    if (f.empty() || f[0][0] == '#') continue;
    if (f[0] == "columns") {
      states = static_cast<int>(std::find(f.begin(), f.end(), "period") - f.begin()) - 3;
    } else if (f[0] == "sweep" && states > 0) {
      AutoSweepPoint s{f[1], f[2], std::stod(f[3]), Eigen::VectorXd(states)};
      for (int k = 0; k < states; ++k) s.x[k] = std::stod(f[4 + k]);
      a.sweep.push_back(s);
    } else if (f[0] == "curve") {
      a.runs.push_back({f[1], f[2], f[3], f[5], {}});
      run = &a.runs.back();
    } else if (f[0] == "point" && run != nullptr && states > 0) {
      if (f.size() < static_cast<size_t>(8 + states)) {
        ADD_FAILURE() << "short line: " << line;
        continue;
      }
      AutoPoint p;
      p.type = f[3];
      p.pt = std::stoi(f[4]);
      p.first = std::stod(f[5]);
      p.second = std::stod(f[6]);
      p.x.resize(states);
      for (int k = 0; k < states; ++k) p.x[k] = std::stod(f[7 + k]);
      p.period = Value(f[7 + states]);
      p.gh = Value(f[8 + states]);
      for (size_t k = 9 + states; k < f.size(); ++k) p.monitors.push_back(std::stod(f[k]));
      run->points.push_back(p);
    }
  }
  EXPECT_FALSE(a.runs.empty()) << a.command << "\n" << r.output;
  return a;
}

// -------------------------------------------------------------- bifctl's side

// A curve as both the library and the JSON of `bifctl curve` give it.
struct Sample {
  double first = 0, second = 0;
  Eigen::VectorXd x;
  std::optional<double> kappa;  // Hopf curves
};
struct Special {
  std::string type;
  int index = 0;
  double first = 0, second = 0;
  Eigen::VectorXd x;
  std::map<std::string, double> coefficients;
};
struct CurveData {
  std::string label, kind;  // LP1, .., HB1; LP or HB
  std::vector<Sample> points;
  std::vector<Special> codim2;
  std::vector<std::string> ends;  // CurveTermination names
};

CurveData FromLibrary(const std::string& label, const TwoParameterCurve& curve) {
  CurveData d{label, ToString(curve.kind), {}, {}, {}};
  for (const CurveSample& p : curve.points) {
    Sample s{p.first, p.second, p.point.x, std::nullopt};
    if (curve.kind == CodimOneKind::kHopf) s.kappa = p.kappa;
    d.points.push_back(s);
  }
  for (const CodimTwoPoint& c : curve.codim2) {
    const CurveSample& p = curve.points[c.index];
    Special s{ToString(c.type), c.index, p.first, p.second, p.point.x, {}};
    for (const auto& [name, value] : c.coefficients) s.coefficients[name] = value;
    d.codim2.push_back(s);
  }
  for (const auto& [termination, message] : curve.ends) d.ends.push_back(ToString(termination));
  return d;
}

Eigen::VectorXd StateFromJson(const json& state, const std::vector<std::string>& names) {
  Eigen::VectorXd x(names.size());
  for (size_t k = 0; k < names.size(); ++k) x[k] = state.at(names[k]).get<double>();
  return x;
}

CurveData FromJson(const json& curve, const Case& c) {
  const std::string& first = c.first;
  const std::string& second = c.second;
  const std::vector<std::string>& states = c.states;
  CurveData d{curve.at("label"), curve.at("kind"), {}, {}, {}};
  for (const json& p : curve.at("points")) {
    Sample s{p.at(first).get<double>(), p.at(second).get<double>(),
             StateFromJson(p.at("state"), states), std::nullopt};
    if (p.contains("kappa")) s.kappa = p["kappa"].get<double>();
    d.points.push_back(s);
  }
  for (const json& c : curve.at("codim2_points")) {
    Special s{c.at("type"),
              c.at("index").get<int>(),
              c.at(first).get<double>(),
              c.at(second).get<double>(),
              StateFromJson(c.at("state"), states),
              {}};
    for (const auto& [name, value] : c.at("coefficients").items()) s.coefficients[name] = value;
    d.codim2.push_back(s);
  }
  for (const json& e : curve.at("ends")) d.ends.push_back(e.at("termination"));
  return d;
}

struct CaseSetup {
  std::shared_ptr<TextModel> model;
  ParameterPair pair;
  OperatingPoint base;  // the third parameter at its default
  TwoParameterOptions options;
};

CaseSetup MakeSetup(const Case& c) {
  CaseSetup s;
  s.model = TextModel::LoadFile(testing::SourcePath(c.model_file));
  const ModelInfo& info = s.model->info();
  s.pair = {info.ParameterIndex(c.first), info.ParameterIndex(c.second)};
  s.base = OperatingPoint::Defaults(*s.model);
  s.options.first_min = c.first_min;
  s.options.first_max = c.first_max;
  s.options.second_min = c.second_min;
  s.options.second_max = c.second_max;
  s.options.curve.max_step = 0.05;  // AUTO's DSMAX
  s.options.curve.max_steps = 3000;
  return s;
}

// The sweep in p1 and the curves from its folds and Hopf points, labelled
// as `bifctl curve` and the driver label them.
struct LibraryRun {
  Branch sweep;
  std::vector<CurveData> curves;
  std::vector<TwoParameterCurve> raw;
};

LibraryRun RunLibrary(const CaseSetup& s) {
  LibraryRun r;
  OperatingPoint start = s.base;
  start.p[s.pair.first] = s.options.first_min;
  ContinuationOptions sweep;
  sweep.parameter_min = s.options.first_min;
  sweep.parameter_max = s.options.first_max;
  r.sweep = Continue(s.model, start, s.pair.first, sweep);
  int folds = 0, hopfs = 0;
  for (int index : r.sweep.special) {
    const PointType type = r.sweep.points[index].type;
    if (type == PointType::kFold) {
      r.raw.push_back(ContinueFoldCurve(s.model, r.sweep.At(index), s.pair, s.options));
      r.curves.push_back(FromLibrary("LP" + std::to_string(++folds), r.raw.back()));
    } else if (type == PointType::kHopf) {
      const HopfNormalForm h = ComputeHopfNormalForm(*s.model, r.sweep.At(index), s.pair.first);
      r.raw.push_back(ContinueHopfCurve(s.model, h, s.pair, s.options));
      r.curves.push_back(FromLibrary("HB" + std::to_string(++hopfs), r.raw.back()));
    }
  }
  return r;
}

// ------------------------------------------------------------ the comparisons

// The same folds and Hopf points on the sweep, in the same order, at the
// same values of p1: (type, p1) of bifctl's, from the library or the JSON.
void ExpectSameSweep(const AutoTwoParameter& a,
                     const std::vector<std::pair<std::string, double>>& bifctl) {
  std::vector<std::pair<std::string, double>> folds_and_hopfs;
  for (const auto& [type, value] : bifctl)
    if (type == "LP" || type == "HB") folds_and_hopfs.push_back({type, value});
  ASSERT_EQ(a.sweep.size(), folds_and_hopfs.size()) << a.output;
  for (size_t i = 0; i < a.sweep.size(); ++i) {
    EXPECT_EQ(a.sweep[i].type, folds_and_hopfs[i].first);
    EXPECT_LE(RelDiff(a.sweep[i].first, folds_and_hopfs[i].second), 1e-9) << a.sweep[i].label;
  }
}

std::vector<std::pair<std::string, double>> SweepSpecials(const Branch& sweep) {
  std::vector<std::pair<std::string, double>> out;
  for (int index : sweep.special)
    out.push_back({ToString(sweep.points[index].type), sweep.points[index].parameter});
  return out;
}

std::vector<std::pair<std::string, double>> SweepSpecials(const json& sweep) {
  std::vector<std::pair<std::string, double>> out;
  for (const json& sp : sweep.at("special_points"))
    out.push_back({sp.at("type"), sp.at("parameter").get<double>()});
  return out;
}

const CurveData* Find(const std::vector<CurveData>& curves, const std::string& label) {
  for (const CurveData& c : curves)
    if (c.label == label) return &c;
  return nullptr;
}

// A GH label of AUTO within 1e-2 of one of its ZH labels on the same curve:
// AUTO's GH test function, l1, changes sign through its pole at the ZH
// point (as bifctl's would, twoparam_two_parameter_test.cpp), and AUTO
// reports that as a GH point.
bool IsAutoGhAtZh(const AutoTwoParameter& a, const std::string& label, const AutoPoint& gh) {
  if (gh.type != "GH") return false;
  for (const AutoCurveRun* run : a.RunsOf(label))
    for (const AutoPoint& p : run->points)
      if (p.type == "ZH" &&
          std::max(RelDiff(gh.first, p.first), RelDiff(gh.second, p.second)) < 1e-2)
        return true;
  return false;
}

// AUTO's codimension-two points of one curve (both runs), without its GH
// labels at ZH points.
std::vector<const AutoPoint*> AutoCodimTwo(const AutoTwoParameter& a, const std::string& label) {
  std::vector<const AutoPoint*> out;
  for (const AutoCurveRun* run : a.RunsOf(label))
    for (const AutoPoint& p : run->points)
      if ((p.type == "BT" || p.type == "CP" || p.type == "GH" || p.type == "ZH") &&
          !IsAutoGhAtZh(a, label, p))
        out.push_back(&p);
  return out;
}

// AUTO's GH labels at ZH points, all curves.
int CountAutoGhAtZh(const AutoTwoParameter& a) {
  int count = 0;
  for (const AutoCurveRun& run : a.runs)
    for (const AutoPoint& p : run.points)
      if (IsAutoGhAtZh(a, run.label, p)) {
        std::printf(
            "  %-4s GH  AUTO (%.11g, %.11g), its GH test function %s there: the pole of l1 "
            "at its ZH, not a GH point\n",
            run.label.c_str(), p.first, p.second, p.gh ? std::to_string(*p.gh).c_str() : "-");
        ++count;
      }
  return count;
}

std::string TypeList(std::vector<std::string> types) {
  std::sort(types.begin(), types.end());
  std::string out;
  for (const std::string& t : types) out += t + " ";
  return out;
}

// The same types of codimension-two points, each AUTO point at the bifctl
// point of its type nearest to it. Returns the largest differences by type.
std::map<std::string, double> ExpectSameCodimTwo(const AutoTwoParameter& a, const CurveData& c) {
  const auto from_auto = AutoCodimTwo(a, c.label);
  std::vector<std::string> auto_types, bifctl_types;
  for (const AutoPoint* p : from_auto) auto_types.push_back(p->type);
  for (const Special& s : c.codim2) bifctl_types.push_back(s.type);
  EXPECT_EQ(TypeList(auto_types), TypeList(bifctl_types))
      << c.label << ": AUTO-07p and bifctl find different codimension-two points\n"
      << a.output;
  std::map<std::string, double> worst;
  for (const AutoPoint* p : from_auto) {
    const Special* nearest = nullptr;
    double best = 0;
    for (const Special& s : c.codim2) {
      if (s.type != p->type) continue;
      const double d = std::max(RelDiff(p->first, s.first), RelDiff(p->second, s.second));
      if (nearest == nullptr || d < best) {
        nearest = &s;
        best = d;
      }
    }
    if (nearest == nullptr) continue;  // reported above
    const double tol = p->type == "BT"   ? kBtTol
                       : p->type == "CP" ? kCuspTol
                       : p->type == "ZH" ? kZhTol
                                         : kAutoGhTol;
    std::printf("  %-4s %-3s AUTO (%.11g, %.11g)  bifctl (%.15g, %.15g)  rel %.2g, state %.2g\n",
                c.label.c_str(), p->type.c_str(), p->first, p->second, nearest->first,
                nearest->second, best, StateDiff(p->x, nearest->x));
    EXPECT_LE(best, tol) << c.label << " " << p->type << " at " << p->first << ", " << p->second;
    worst[p->type] = std::max(worst[p->type], best);
  }
  return worst;
}

// The zeros of the exact l1 that AUTO located on its Hopf curves (UZ points
// with PAR(4) = 0) are bifctl's GH points.
double ExpectGhAtZeroOfExactL1(const AutoTwoParameter& a, const CurveData& c, int expected) {
  std::vector<const AutoPoint*> zeros;
  for (const AutoCurveRun* run : a.RunsOf(c.label))
    for (const AutoPoint& p : run->points)
      if (p.type == "UZ" && !p.monitors.empty() && std::abs(p.monitors[0]) < 1e-9)
        zeros.push_back(&p);
  std::vector<const Special*> gh;
  for (const Special& s : c.codim2)
    if (s.type == "GH") gh.push_back(&s);
  EXPECT_EQ(static_cast<int>(zeros.size()), expected) << a.output;
  EXPECT_EQ(static_cast<int>(gh.size()), expected) << c.label;
  double worst = 0;
  for (const AutoPoint* z : zeros) {
    double best = std::numeric_limits<double>::infinity();
    const Special* match = nullptr;
    for (const Special* s : gh) {
      const double d = std::max(RelDiff(z->first, s->first), RelDiff(z->second, s->second));
      if (d < best) {
        best = d;
        match = s;
      }
    }
    if (match == nullptr) continue;
    std::printf(
        "  %-4s GH  l1 = 0 on AUTO's curve (%.11g, %.11g)  bifctl (%.15g, %.15g)  rel %.2g\n",
        c.label.c_str(), z->first, z->second, match->first, match->second, best);
    EXPECT_LE(best, kGhTol) << c.label << " GH at " << z->first << ", " << z->second;
    EXPECT_LE(StateDiff(z->x, match->x), kCurveTol);
    worst = std::max(worst, best);
  }
  return worst;
}

// Newton on [F(z); z[key] - value] = 0: the point of the curve where
// component `key` takes `value`.
std::optional<Eigen::VectorXd> SolveAt(CurveProblem& problem, Eigen::VectorXd z, int key,
                                       double value) {
  const int m = problem.unknowns();
  Eigen::VectorXd F;
  Eigen::MatrixXd J, M(m, m);
  Eigen::VectorXd G(m);
  for (int it = 0; it < 30; ++it) {
    if (!problem.Evaluate(z, &F, &J)) return std::nullopt;
    G.head(m - 1) = F;
    G[m - 1] = z[key] - value;
    M.topRows(m - 1) = J;
    M.row(m - 1).setZero();
    M(m - 1, key) = 1.0;
    const Eigen::VectorXd dz = M.fullPivLu().solve(-G);
    z += dz;
    if (dz.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + z.lpNorm<Eigen::Infinity>())) return z;
  }
  return z;  // converged to rounding without meeting the bound exactly
}

// |b - a| / |a| componentwise. AUTO prints every number to 11 significant
// digits; solving bifctl's curve at AUTO's value of the component with the
// largest relative step (a parameter, or a state near a cusp, where both
// parameters are stationary) propagates that rounding least into the
// others (a parameter near zero, for instance, is not computed from a
// state of 13 printed to 1e-10).
Eigen::ArrayXd RelativeStep(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (b - a).array().abs() / a.array().abs().max(1e-300);
}

// The parameter (0: first, 1: second) with the larger relative step from a
// to b.
int FasterParameter(const Sample& a, const Sample& b) {
  return std::abs(b.first - a.first) / std::max(std::abs(a.first), 1e-300) >=
                 std::abs(b.second - a.second) / std::max(std::abs(a.second), 1e-300)
             ? 0
             : 1;
}

struct Differences {
  double parameter = 0, state = 0, omega = 0, l1_exact = 0, l1_auto = 0;
  int points = 0, l1_points = 0;
};

// Every point of AUTO's curves (but a BT on a Hopf curve, where AUTO's
// period is stale) on bifctl's defining system: solved at AUTO's value of
// the component of (x, p1, p2) that moves fastest there (a state near a
// cusp, where both parameters are stationary), the parameters, the states
// and omega agree, and so does bifctl's l1 with the exact one and AUTO's.
Differences ExpectAutoPointsOnBifctlCurves(const AutoTwoParameter& a, const CaseSetup& s) {
  Differences d;
  const int n = s.model->info().state_count();
  for (const AutoCurveRun& run : a.runs) {
    const bool hopf = run.kind == "HB";
    auto pack = [&](const AutoPoint& p) {
      Eigen::VectorXd z(n + 2);
      z << p.x, p.first, p.second;
      return z;
    };
    for (size_t i = 0; i < run.points.size(); ++i) {
      const AutoPoint& p = run.points[i];
      if (hopf && p.type == "BT") continue;
      const AutoPoint& q = run.points[i + 1 < run.points.size() ? i + 1 : i - 1];
      int key = 0;
      RelativeStep(pack(p), pack(q)).maxCoeff(&key);
      OperatingPoint at = s.base;
      at.x = p.x;
      at.p[s.pair.first] = p.first;
      at.p[s.pair.second] = p.second;
      std::optional<Eigen::VectorXd> z;
      double kappa = 0;
      if (hopf) {
        if (!p.period) {
          ADD_FAILURE() << run.label << " point " << p.pt << ": no period";
          continue;
        }
        kappa = std::pow(2 * M_PI / *p.period, 2);
        const Spectrum spectrum = ComputeSpectrum(StateJacobian(*s.model, at));
        int k = 0;
        for (int j = 1; j < n; ++j)
          if (spectrum.eigenvalues[j].imag() > spectrum.eigenvalues[k].imag()) k = j;
        HopfCurveProblem problem(s.model, s.base, s.pair, at, spectrum.right.col(k),
                                 spectrum.left.row(k).transpose());
        z = SolveAt(problem, problem.Pack(at, kappa), key, pack(p)[key]);
      } else {
        FoldCurveProblem problem(s.model, s.base, s.pair, at);
        z = SolveAt(problem, problem.Pack(at), key, pack(p)[key]);
      }
      if (!z) {
        ADD_FAILURE() << run.label << run.direction << " point " << p.pt << ": no solution";
        continue;
      }
      const double dp = std::max(RelDiff((*z)[n], p.first), RelDiff((*z)[n + 1], p.second));
      const double dx = StateDiff(z->head(n), p.x);
      EXPECT_LE(dp, kCurveTol) << run.label << run.direction << " point " << p.pt;
      EXPECT_LE(dx, kCurveTol) << run.label << run.direction << " point " << p.pt;
      d.parameter = std::max(d.parameter, dp);
      d.state = std::max(d.state, dx);
      ++d.points;
      if (!hopf) continue;
      const double bifctl_kappa = (*z)[n + 2];
      const double domega = OmegaDiff(std::sqrt(std::max(bifctl_kappa, 0.0)), std::sqrt(kappa));
      EXPECT_LE(domega, kCurveTol) << run.label << run.direction << " point " << p.pt;
      d.omega = std::max(d.omega, domega);
      // l1 away from the BT points, where it grows without bound (1.9e4
      // at omega = 0.11) and AUTO's point, rounded to 11 digits, no longer
      // gives it to 1e-8.
      if (kappa < 0.1) continue;
      OperatingPoint on = s.base;
      on.x = z->head(n);
      on.p[s.pair.first] = (*z)[n];
      on.p[s.pair.second] = (*z)[n + 1];
      HopfOptions options;
      options.refine = false;
      if (p.type != "-") continue;  // at ZH, for instance, l1 does not exist
      const double l1 = ComputeHopfNormalForm(*s.model, on, s.pair.first, options).l1;
      if (!p.monitors.empty()) {
        const double exact = p.monitors[0];
        const double de = std::abs(l1 - exact) / (1 + std::abs(exact));
        EXPECT_LE(de, kL1Tol) << run.label << run.direction << " point " << p.pt << ": " << l1
                              << " vs " << exact;
        d.l1_exact = std::max(d.l1_exact, de);
      }
      if (p.gh) {
        const double da = std::abs(l1 - *p.gh) / (1 + std::abs(l1));
        EXPECT_LE(da, kAutoL1Tol) << run.label << run.direction << " point " << p.pt << ": " << l1
                                  << " vs AUTO " << *p.gh;
        d.l1_auto = std::max(d.l1_auto, da);
        ++d.l1_points;
      }
    }
  }
  return d;
}

// Up to `count` regular points of each curve, spread along it, three points
// away from its ends and codimension-two points (Hopf curves: Hopf points
// only), and the parameter that moves faster there.
struct Pick {
  std::string label;
  int index = 0;
  int faster = 0;
  double value = 0;
};

// Nor near the start, the sweep's point (`starts`: its first parameter by
// label, the second at `second`): AUTO locates no UZ point on its first
// step from there.
std::vector<Pick> PickPoints(const std::vector<CurveData>& curves,
                             const std::vector<AutoSweepPoint>& starts, double second, int count) {
  std::vector<Pick> picks;
  for (const CurveData& curve : curves) {
    const int n = static_cast<int>(curve.points.size());
    int start = 0;
    for (const AutoSweepPoint& p : starts) {
      if (p.label != curve.label) continue;
      auto distance = [&](int i) {
        return std::abs(curve.points[i].first - p.first) +
               std::abs(curve.points[i].second - second);
      };
      for (int i = 1; i < n; ++i)
        if (distance(i) < distance(start)) start = i;
    }
    std::vector<int> candidates;
    for (int i = 3; i + 3 < n; ++i) {
      bool clear = !curve.points[i].kappa || *curve.points[i].kappa > 1e-2;
      clear = clear && std::abs(i - start) > 3;
      for (const Special& s : curve.codim2) clear = clear && std::abs(s.index - i) > 3;
      // The parameter AUTO is asked about must not turn nearby (at a cusp
      // both turn): AUTO would miss a value passed twice within one step.
      const int faster = FasterParameter(curve.points[i - 1], curve.points[i + 1]);
      auto key = [&](int k) { return faster ? curve.points[k].second : curve.points[k].first; };
      for (int k = i - 3; k < i + 3; ++k)
        clear = clear && (key(k + 1) > key(k)) == (key(i + 1) > key(i - 1));
      if (clear) candidates.push_back(i);
    }
    const int m = static_cast<int>(candidates.size());
    for (int j = 0; j < count && j < m; ++j) {
      const int i = candidates[(2 * j + 1) * m / (2 * std::min(count, m))];
      const Sample& a = curve.points[i - 1];
      const Sample& b = curve.points[i + 1];
      const int faster = FasterParameter(a, b);
      const Sample& p = curve.points[i];
      picks.push_back({curve.label, i, faster, faster ? p.second : p.first});
    }
  }
  return picks;
}

// The driver's options for AUTO's points at the zeros of PAR(4), the exact
// l1, with AUTO's own GH detection off (its finite-difference zero, 1e-6
// away, and the exact one make AUTO step back and forth between them).
constexpr const char* kAtZeroOfExactL1 = " --uzr 4=0 --set \"SP = ['GH0']\"";

std::string UzrArguments(const std::vector<Pick>& picks, const Case& c) {
  std::ostringstream first, second;
  first.precision(17);
  second.precision(17);
  for (const Pick& p : picks) (p.faster ? second : first) << "," << p.value;
  std::string out;
  if (!first.str().empty()) out += " --uzr " + c.first + "=" + first.str().substr(1);
  if (!second.str().empty()) out += " --uzr " + c.second + "=" + second.str().substr(1);
  return out;
}

// bifctl's picked points on AUTO's curve: AUTO's UZ points of the same
// curve at the picked value (the nearest, if the curve passes it more than
// once) have bifctl's other parameter, states and omega.
Differences ExpectBifctlPointsOnAutoCurves(const AutoTwoParameter& a,
                                           const std::vector<CurveData>& curves,
                                           const std::vector<Pick>& picks) {
  Differences d;
  for (const Pick& pick : picks) {
    const Sample& b = Find(curves, pick.label)->points[pick.index];
    const double other = pick.faster ? b.first : b.second;
    const AutoPoint* match = nullptr;
    for (const AutoCurveRun* run : a.RunsOf(pick.label)) {
      for (const AutoPoint& p : run->points) {
        if (p.type != "UZ") continue;
        const double key = pick.faster ? p.second : p.first;
        if (std::abs(key - pick.value) > 1e-10 * std::abs(pick.value) + 1e-14) continue;
        const double o = pick.faster ? p.first : p.second;
        if (match == nullptr ||
            std::abs(o - other) < std::abs((pick.faster ? match->first : match->second) - other))
          match = &p;
      }
    }
    if (match == nullptr) {
      ADD_FAILURE() << "no AUTO point on " << pick.label << " at "
                    << (pick.faster ? "the second" : "the first") << " parameter = " << pick.value
                    << "\n"
                    << a.output;
      continue;
    }
    const double dp = RelDiff(pick.faster ? match->first : match->second, other);
    const double dx = StateDiff(match->x, b.x);
    EXPECT_LE(dp, kCurveTol) << pick.label << " point " << pick.index;
    EXPECT_LE(dx, kCurveTol) << pick.label << " point " << pick.index;
    d.parameter = std::max(d.parameter, dp);
    d.state = std::max(d.state, dx);
    if (b.kappa && !match->period) ADD_FAILURE() << pick.label << ": no period";
    if (b.kappa && match->period) {
      const double omega = 2 * M_PI / *match->period;
      const double domega = OmegaDiff(omega, std::sqrt(*b.kappa));
      EXPECT_LE(domega, kCurveTol) << pick.label << " point " << pick.index;
      d.omega = std::max(d.omega, domega);
    }
    ++d.points;
  }
  return d;
}

// Where AUTO's run ended on the box, one end of bifctl's curve is the same
// point; where it ended at BT (Hopf curves), bifctl's curve goes on through
// it (a curve of neutral saddles) and ends elsewhere.
void ExpectSameEnds(const AutoTwoParameter& a, const CurveData& c) {
  for (const AutoCurveRun* run : a.RunsOf(c.label)) {
    ASSERT_FALSE(run->points.empty());
    const AutoPoint& end = run->points.back();
    if (c.kind == "HB" && run->end == "BT") continue;
    EXPECT_EQ(run->end, "UZ") << c.label << run->direction << ": AUTO did not reach the box";
    double best = std::numeric_limits<double>::infinity();
    for (const Sample* s : {&c.points.front(), &c.points.back()})
      best = std::min(best, std::max({RelDiff(end.first, s->first),
                                      std::abs(end.second - s->second) / (1 + std::abs(s->second)),
                                      StateDiff(end.x, s->x)}));
    EXPECT_LE(best, kCurveTol) << c.label << run->direction << " ends at " << end.first << ", "
                               << end.second << " in AUTO";
  }
  for (const std::string& e : c.ends) EXPECT_EQ(e, "bound") << c.label;
}

// The codimension-two points of a curve that have closed forms in the case
// against them: both parameters relative, and the state.
void ExpectClosedForms(const std::vector<Special>& found, const Case& c, double tol,
                       double state_tol, const std::string& who) {
  for (const Special& s : found) {
    const auto exact = c.exact.find(s.type);
    if (exact == c.exact.end()) continue;
    double best = std::numeric_limits<double>::infinity(), state = 0;
    for (const auto& [parameters, x] : exact->second) {
      const double d = std::max(RelDiff(s.first, parameters[0]), RelDiff(s.second, parameters[1]));
      if (d < best) {
        best = d;
        state = StateDiff(s.x, x);
      }
    }
    std::printf("  %s %s against the closed form: rel %.2g, state %.2g\n", who.c_str(),
                s.type.c_str(), best, state);
    EXPECT_LE(best, tol) << who << " " << s.type << " at " << s.first << ", " << s.second;
    EXPECT_LE(state, state_tol) << who << " " << s.type << " at " << s.first << ", " << s.second;
  }
}

std::vector<Special> AsSpecials(const std::vector<const AutoPoint*>& points) {
  std::vector<Special> out;
  for (const AutoPoint* p : points) out.push_back({p->type, 0, p->first, p->second, p->x, {}});
  return out;
}

void PrintCoefficients(const std::vector<CurveData>& curves) {
  for (const CurveData& c : curves)
    for (const Special& s : c.codim2) {
      std::printf("  %-4s %-3s at (%.10g, %.10g):", c.label.c_str(), s.type.c_str(), s.first,
                  s.second);
      for (const auto& [name, value] : s.coefficients)
        std::printf(" %s = %.8g", name.c_str(), value);
      std::printf("\n");
    }
}

class Auto07pTwoParameterTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const CommandResult check = RunCommand(Driver() + " --check 2>&1");
    if (check.exit_code != 0) {
      GTEST_SKIP() << "AUTO-07p two-parameter cross-check skipped: "
                   << (check.exit_code == kAutoUnavailable ? check.output
                                                           : "the driver failed: " + check.output);
    }
  }
};

TEST_P(Auto07pTwoParameterTest, LibraryCurvesFromTheSweep) {
  const Case c = GetParam();
  const CaseSetup s = MakeSetup(c);
  const LibraryRun bifctl = RunLibrary(s);
  ASSERT_EQ(bifctl.curves.size(), 3u);  // LP1, LP2, HB1
  std::printf("%s: AUTO-07p's own run\n", c.name.c_str());
  const AutoTwoParameter plain = RunAuto(c, "");
  ExpectSameSweep(plain, SweepSpecials(bifctl.sweep));
  EXPECT_EQ(CountAutoGhAtZh(plain), c.auto_gh_at_zh);
  for (const CurveData& curve : bifctl.curves) {
    ExpectSameCodimTwo(plain, curve);
    ExpectSameEnds(plain, curve);
    ExpectClosedForms(curve.codim2, c, kClosedFormTol, kClosedFormTol, "bifctl " + curve.label);
    // AUTO's cusp lies 1e-7 off in the state (its finite-difference test
    // function), not in the parameters, which are stationary there.
    ExpectClosedForms(AsSpecials(AutoCodimTwo(plain, curve.label)), c, kBtTol, 1e-6,
                      "AUTO " + curve.label);
  }
  const Differences on_bifctl = ExpectAutoPointsOnBifctlCurves(plain, s);
  std::printf(
      "  %d AUTO points on bifctl's curves: parameter %.2g, state %.2g, omega %.2g; l1 against "
      "AUTO's (%d points) %.2g",
      on_bifctl.points, on_bifctl.parameter, on_bifctl.state, on_bifctl.omega, on_bifctl.l1_points,
      on_bifctl.l1_auto);
  if (c.exact_l1) std::printf(", against the exact one %.2g", on_bifctl.l1_exact);
  std::printf("\n");
  EXPECT_GT(on_bifctl.l1_points, 100);

  const std::vector<Pick> picks =
      PickPoints(bifctl.curves, plain.sweep, s.base.p[s.pair.second], 8);
  ASSERT_GE(picks.size(), 20u);
  std::printf("%s: AUTO-07p at %zu of bifctl's points%s\n", c.name.c_str(), picks.size(),
              c.exact_l1 ? " and at l1 = 0" : "");
  const AutoTwoParameter asked =
      RunAuto(c, UzrArguments(picks, c) + (c.exact_l1 ? kAtZeroOfExactL1 : ""));
  const Differences on_auto = ExpectBifctlPointsOnAutoCurves(asked, bifctl.curves, picks);
  std::printf("  %d bifctl points on AUTO's curves: parameter %.2g, state %.2g, omega %.2g\n",
              on_auto.points, on_auto.parameter, on_auto.state, on_auto.omega);
  if (c.exact_l1) ExpectGhAtZeroOfExactL1(asked, *Find(bifctl.curves, "HB1"), c.gh_count);
  int gh = 0;
  for (const Special& p : Find(bifctl.curves, "HB1")->codim2) gh += p.type == "GH";
  EXPECT_EQ(gh, c.gh_count);
  PrintCoefficients(bifctl.curves);
}

TEST_P(Auto07pTwoParameterTest, CurveCommandEndToEnd) {
  const Case c = GetParam();
  const fs::path file =
      fs::temp_directory_path() /
      ("bifctl_auto07p_twoparam_" + std::to_string(::getpid()) + "_" + c.name + ".json");
  std::ostringstream arguments;
  arguments.precision(17);
  arguments << "curve " << Quote(testing::SourcePath(c.model_file)) << " --params " << c.first
            << "," << c.second << " --range " << c.first << "=" << c.first_min << ":" << c.first_max
            << " --range " << c.second << "=" << c.second_min << ":" << c.second_max << " --json "
            << Quote(file.string());
  const testing::CommandResult r = testing::RunBifctl(arguments.str());
  ASSERT_EQ(r.exit_code, 0) << arguments.str() << "\n" << r.output;
  std::ifstream in(file);
  const json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
  fs::remove(file);
  ASSERT_FALSE(j.is_discarded());
  std::vector<CurveData> curves;
  for (const json& curve : j.at("curves")) curves.push_back(FromJson(curve, c));
  ASSERT_EQ(curves.size(), 3u);
  EXPECT_EQ(curves[0].label, "LP1");
  EXPECT_EQ(curves[1].label, "LP2");
  EXPECT_EQ(curves[2].label, "HB1");

  std::printf("bifctl %s\n", arguments.str().c_str());
  const AutoTwoParameter plain = RunAuto(c, "");
  ExpectSameSweep(plain, SweepSpecials(j.at("sweep")));
  for (const CurveData& curve : curves) {
    ExpectSameCodimTwo(plain, curve);
    ExpectSameEnds(plain, curve);
  }
  const CaseSetup s = MakeSetup(c);
  const std::vector<Pick> picks = PickPoints(curves, plain.sweep, s.base.p[s.pair.second], 8);
  ASSERT_GE(picks.size(), 20u);
  const AutoTwoParameter asked =
      RunAuto(c, UzrArguments(picks, c) + (c.exact_l1 ? kAtZeroOfExactL1 : ""));
  const Differences on_auto = ExpectBifctlPointsOnAutoCurves(asked, curves, picks);
  std::printf(
      "  %d points of 'bifctl curve' on AUTO's curves: parameter %.2g, state %.2g, omega "
      "%.2g\n",
      on_auto.points, on_auto.parameter, on_auto.state, on_auto.omega);
  if (c.exact_l1) ExpectGhAtZeroOfExactL1(asked, curves[2], c.gh_count);
  int gh = 0;
  for (const Special& p : curves[2].codim2) gh += p.type == "GH";
  EXPECT_EQ(gh, c.gh_count);
}

// The second Lyapunov coefficient at the GH point of ab in (p1, p2) against
// AUTO's periodic orbits. Near GH the orbits of the subcritical Hopf point
// turn back at a fold of cycles: with rho' = rho (alpha' (mu - mu_H) +
// omega l1 rho^2 + omega l2 rho^4) (bifctl's l1 and l2, both divided by
// omega), it lies at mu_LPC - mu_H = omega l1^2 / (4 l2 alpha') to leading
// order, with a relative error of order l1. AUTO (run_auto_cycles.py ab)
// finds the fold of cycles at three values of p2 above bifctl's GH point;
// the ratio of its distance from the Hopf point to the prediction from
// bifctl's l1, omega, alpha' there and l2 at the GH point tends to 1
// linearly (0.9853, 0.9927, 0.9963 measured), and its extrapolation to the
// GH point (Richardson, from the last two) is 1 to 5e-5: bifctl's l2 is
// AUTO's to about that accuracy.
class Auto07pSecondLyapunovTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandResult check = RunCommand(Driver() + " --check 2>&1");
    if (check.exit_code != 0) {
      GTEST_SKIP() << "AUTO-07p fold-of-cycles cross-check skipped: "
                   << (check.exit_code == kAutoUnavailable ? check.output
                                                           : "the driver failed: " + check.output);
    }
  }
};

TEST_F(Auto07pSecondLyapunovTest, AbFoldOfCyclesNearTheGeneralisedHopfPoint) {
  const CaseSetup s = MakeSetup(AbCase("p2"));
  const LibraryRun bifctl = RunLibrary(s);
  const CurveData* hopf = Find(bifctl.curves, "HB1");
  ASSERT_NE(hopf, nullptr);
  const Special* gh = nullptr;
  for (const Special& p : hopf->codim2)
    if (p.type == "GH") gh = &p;
  ASSERT_NE(gh, nullptr);
  const double l2 = gh->coefficients.at("l2");
  std::string driver = Driver();
  driver.replace(driver.find("run_auto_twoparam.py"), 20, "run_auto_cycles.py");
  std::vector<double> ratios;
  for (double delta : {0.02, 0.01, 0.005}) {
    const double p2 = gh->second + delta;
    OperatingPoint start = s.base;
    start.p[s.pair.first] = 0.0;
    start.p[s.pair.second] = p2;
    ContinuationOptions options;
    options.parameter_min = 0.0;
    options.parameter_max = 0.25;
    const Branch sweep = Continue(s.model, start, s.pair.first, options);
    int index = -1;
    for (int i : sweep.special)
      if (index < 0 && sweep.points[i].type == PointType::kHopf) index = i;
    ASSERT_GE(index, 0) << "no Hopf point at p2 = " << p2;
    const HopfNormalForm h = ComputeHopfNormalForm(*s.model, sweep.At(index), s.pair.first);
    const double predicted = h.omega * h.l1 * h.l1 / (4 * l2 * h.transversality);

    std::ostringstream command;
    command.precision(17);
    // EPSS = 1e-11 (the driver's default is 1e-8): the fold of cycles lies
    // 1.7e-7 from the Hopf point at the last p2, so both must be located
    // far more tightly than that.
    command << driver << " ab --set \"PAR = {2: " << p2 << "}\" --set \"EPSS = 1e-11\" 2>&1";
    const CommandResult r = RunCommand(command.str());
    ASSERT_EQ(r.exit_code, 0) << command.str() << "\n" << r.output;
    std::optional<double> hb, lpc;
    std::istringstream lines(r.output);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream in(line);
      std::string kind, type;
      int run = 0;
      double parameter = 0;
      if (!(in >> kind >> run >> type >> parameter) || kind != "special") continue;
      if (run == 1 && type == "HB" && !hb) hb = parameter;
      if (run == 2 && type == "LP" && !lpc) lpc = parameter;
    }
    ASSERT_TRUE(hb && lpc) << r.output;
    EXPECT_LE(RelDiff(*hb, h.point.p[s.pair.first]), 1e-9);
    const double ratio = (*lpc - *hb) / predicted;
    std::printf("  p2 = GH + %.3g: l1 = %.6g, LPC - HB: AUTO %.6g, predicted %.6g, ratio %.6f\n",
                delta, h.l1, *lpc - *hb, predicted, ratio);
    EXPECT_LE(std::abs(ratio - 1), delta) << "p2 = " << p2;
    ratios.push_back(ratio);
  }
  const double extrapolated = 2 * ratios[2] - ratios[1];
  std::printf("  extrapolated to the GH point: %.6f (l2 = %.8g)\n", extrapolated, l2);
  EXPECT_NEAR(extrapolated, 1.0, 5e-4);
}

INSTANTIATE_TEST_SUITE_P(Models, Auto07pTwoParameterTest,
                         ::testing::Values(AbCase("p2"), AbCase("p3"), Lorenz84Case()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace bifctl
