// The F-16 model against the published check case (Stevens & Lewis Table
// 3.5-2) and the derived look-up values in shared/data/f16, read at test time.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bifctl/aircraft/atmosphere.hpp"
#include "bifctl/aircraft/csv_grid.hpp"
#include "bifctl/aircraft/f16.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

const std::string kDataDir = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";

#define REQUIRE_F16_DATA()                                    \
  if (!std::filesystem::exists(kDataDir + "/check_case.csv")) \
  GTEST_SKIP() << "F-16 data not found at " << kDataDir << " (shared/ missing)"

std::vector<std::vector<std::string>> ReadRows(const std::string& file) {
  std::ifstream in(kDataDir + "/" + file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

double RelativeError(double value, double expected) {
  return std::abs(value - expected) / std::abs(expected);
}

struct CheckCase {
  OperatingPoint at;
  std::vector<double> published, recomputed;
};

CheckCase MakeCheckCase(const F16Model& model) {
  const ModelInfo& info = model.info();
  CheckCase c;
  c.at = OperatingPoint::Defaults(model);
  const double deg = M_PI / 180.0;
  for (const auto& row : ReadRows("check_case.csv")) {
    const std::string& kind = row[0];
    const std::string& name = row[2];
    const double value = std::stod(row[3]);
    if (kind == "control") {
      const double v = name == "throttle" ? value : value * deg;
      c.at.p[info.ParameterIndex(name == "throttle" ? "throttle" : name)] = v;
    } else if (kind == "parameter") {
      c.at.p[info.ParameterIndex(name)] = value;
    } else {
      const int index = std::stoi(row[1]) - 1;
      c.at.x[index] = value;
      c.published.push_back(std::stod(row[5]));
      c.recomputed.push_back(std::stod(row[7]));
    }
  }
  return c;
}

TEST(F16CheckCase, ReproducesPublishedStateDerivatives) {
  REQUIRE_F16_DATA();
  const F16Model model(F16Form::kFull, LoadF16Tables(kDataDir, Interpolation::kLinear));
  const CheckCase c = MakeCheckCase(model);
  ASSERT_EQ(c.published.size(), 13u);
  EXPECT_NEAR(c.at.p[model.info().ParameterIndex("mass")], 636.94, 0.01);  // W/g, README
  const Eigen::VectorXd f = Rhs(model, c.at);
  for (int i = 0; i < 13; ++i) {
    // README: 5e-4 relative on p', q', r' (the published values carry a
    // residual every re-implementation shows), 1e-6 on the rest.
    const bool rate = i >= 6 && i <= 8;
    EXPECT_LT(RelativeError(f[i], c.published[i]), rate ? 5e-4 : 1e-6)
        << model.info().states[i].name << "' = " << f[i] << ", published " << c.published[i];
    EXPECT_LT(RelativeError(f[i], c.recomputed[i]), 1e-6)
        << model.info().states[i].name << "' = " << f[i] << ", recomputed " << c.recomputed[i];
  }
  EXPECT_NEAR(f[0], -75.23724, 2e-5);
  EXPECT_NEAR(f[6], 12.62427, 2e-5);
}

TEST(F16CheckCase, BuiltinModelGivesTheSameDerivatives) {
  REQUIRE_F16_DATA();
  const F16Model reference(F16Form::kFull, LoadF16Tables(kDataDir, Interpolation::kLinear));
  const ModelPtr builtin = LoadModel("f16");
  const CheckCase c = MakeCheckCase(reference);
  EXPECT_LT((Rhs(*builtin, c.at) - Rhs(reference, c.at)).norm(), 1e-12);
}

TEST(F16CheckCase, IntermediateValuesMatchDerivedTable) {
  REQUIRE_F16_DATA();
  const auto tables = LoadF16Tables(kDataDir, Interpolation::kLinear);
  std::map<std::string, double> d;
  for (const auto& row : ReadRows("check_case_derived.csv")) d[row[0]] = std::stod(row[1]);
  const double alpha = d["alpha_deg"], beta = d["beta_deg"];
  const AirData<double> air = StevensLewisAtmosphere(500.0, 10000.0);
  EXPECT_LT(RelativeError(air.mach, d["mach"]), 1e-8);
  EXPECT_LT(RelativeError(air.dynamic_pressure, d["qbar"]), 1e-8);
  EXPECT_LT(RelativeError(F16CommandedPower(0.9), d["power_command"]), 1e-9);
  EXPECT_LT(RelativeError(F16Thrust(*tables, 90.0, 10000.0, air.mach), d["thrust"]), 1e-8);
  EXPECT_LT(RelativeError(tables->cx(alpha, 20.0), d["CX_table"]), 1e-8);
  EXPECT_LT(RelativeError(tables->cz0(alpha), d["CZ0_table"]), 1e-8);
  EXPECT_LT(RelativeError(tables->cm(alpha, 20.0), d["CM_table"]), 1e-8);
  EXPECT_LT(RelativeError(tables->cl(alpha, beta), d["CL_table_signed"]), 1e-8);
  EXPECT_LT(RelativeError(tables->cn(alpha, beta), d["CN_table_signed"]), 1e-8);
  EXPECT_LT(RelativeError(tables->dlda(alpha, beta), d["DLDA"]), 1e-8);
  EXPECT_LT(RelativeError(tables->dldr(alpha, beta), d["DLDR"]), 1e-6);
  EXPECT_LT(RelativeError(tables->dnda(alpha, beta), d["DNDA"]), 1e-8);
  EXPECT_LT(RelativeError(tables->dndr(alpha, beta), d["DNDR"]), 1e-8);
  const F16Coefficients<double> c =
      F16Aerodynamics(*tables, 500.0, alpha, beta, 20.0, -15.0, -20.0, 0.7, -0.8, 0.9, 0.4);
  EXPECT_LT(RelativeError(c.cx, d["CX_total"]), 1e-7);
  EXPECT_LT(RelativeError(c.cy, d["CY_total"]), 1e-7);
  EXPECT_LT(RelativeError(c.cz, d["CZ_total"]), 1e-7);
  EXPECT_LT(RelativeError(c.cl, d["Cl_total"]), 1e-7);
  EXPECT_LT(RelativeError(c.cm, d["Cm_total"]), 1e-7);
  EXPECT_LT(RelativeError(c.cn, d["Cn_total"]), 1e-6);
}

// Every reference point, including the linear extrapolation beyond the
// table edges (the book's rule).
TEST(F16Tables, LinearInterpolationMatchesReferencePoints) {
  REQUIRE_F16_DATA();
  const auto t = LoadF16Tables(kDataDir, Interpolation::kLinear);
  std::map<std::string, const GriddedTable*> by_file = {
      {"cx.csv", &t->cx},     {"cm.csv", &t->cm},     {"cz.csv:CZ0", &t->cz0},
      {"dlda.csv", &t->dlda}, {"dldr.csv", &t->dldr}, {"dnda.csv", &t->dnda},
      {"dndr.csv", &t->dndr}};
  for (const auto& d : t->damp) by_file["damp.csv:" + d.name()] = &d;
  int checked = 0;
  for (const auto& row : ReadRows("interp_reference_points.csv")) {
    const std::string& table = row[0];
    const double expected = std::stod(row[7]);
    double value = 0.0;
    if (table.starts_with("thrust")) {
      value = F16Thrust(*t, std::stod(row[2]), std::stod(row[4]), std::stod(row[6]));
    } else if (table.starts_with("cl.csv")) {
      value = t->cl(std::stod(row[2]), std::stod(row[4]));
    } else if (table.starts_with("cn.csv")) {
      value = t->cn(std::stod(row[2]), std::stod(row[4]));
    } else {
      ASSERT_TRUE(by_file.count(table)) << table;
      const GriddedTable& g = *by_file[table];
      value = g.rank() == 1 ? g(std::stod(row[2])) : g(std::stod(row[2]), std::stod(row[4]));
    }
    EXPECT_NEAR(value, expected, 1e-8 * std::max(1.0, std::abs(expected)))
        << table << " at " << row[2] << ", " << row[4] << " (" << row[8] << ")";
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

// Exact (AD) Jacobian of the smooth model against central differences, at
// a point away from the breakpoints (the test, not the analysis, uses FD).
TEST(F16Derivatives, JacobianMatchesFiniteDifferencesAwayFromBreakpoints) {
  REQUIRE_F16_DATA();
  for (Interpolation interpolation : {Interpolation::kLinear, Interpolation::kCubicSpline}) {
    const F16Model model(F16Form::kFlight, LoadF16Tables(kDataDir, interpolation));
    OperatingPoint at = OperatingPoint::Defaults(model);
    at.x << 420.0, 0.31, -0.07, 0.2, 0.15, 0.12, -0.05, 0.09;  // alpha 17.8, beta -4.0 deg
    at.p[model.info().ParameterIndex("elevator")] = -0.1;      // -5.7 deg
    at.p[model.info().ParameterIndex("aileron")] = 0.05;
    at.p[model.info().ParameterIndex("altitude")] = 12000.0;
    at.p[model.info().ParameterIndex("throttle")] = 0.4;
    ASSERT_FALSE(model.NonSmoothAt(at).has_value());
    const Eigen::MatrixXd jacobian = StateJacobian(model, at);
    for (int j = 0; j < 8; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(at.x[j]));
      OperatingPoint plus = at, minus = at;
      plus.x[j] += h;
      minus.x[j] -= h;
      const Eigen::VectorXd fd = (Rhs(model, plus) - Rhs(model, minus)) / (2 * h);
      for (int i = 0; i < 8; ++i) {
        EXPECT_NEAR(jacobian(i, j), fd[i], 1e-6 * std::max(1.0, std::abs(fd[i])))
            << ToString(interpolation) << " d f_" << i << " / d x_" << j;
      }
    }
  }
}

TEST(F16Derivatives, OneVectorModePassEqualsOneDualPassPerColumn) {
  REQUIRE_F16_DATA();
  for (Interpolation interpolation : {Interpolation::kLinear, Interpolation::kCubicSpline}) {
    for (F16Form form : {F16Form::kFull, F16Form::kFlight}) {
      const F16Model model(form, LoadF16Tables(kDataDir, interpolation));
      OperatingPoint at = OperatingPoint::Defaults(model);
      at.x[0] = 420.0;
      at.x[1] = 0.31;  // alpha 17.8 deg
      at.x[2] = -0.07;
      const int n = static_cast<int>(at.x.size());
      const int elevator = model.info().ParameterIndex("elevator");
      at.p[elevator] = -0.1;
      Eigen::VectorXd f(n);
      Eigen::MatrixXd vector_mode(n, n + 1);
      ASSERT_TRUE(model.EvaluateJacobian(at.x.data(), at.p.data(), at.u.data(), elevator, f.data(),
                                         vector_mode.data()));
      // Column by column with dual numbers, as without the capability.
      std::vector<Dual> x(at.x.data(), at.x.data() + n), p(at.p.data(), at.p.data() + at.p.size()),
          u(at.u.data(), at.u.data() + at.u.size()), out(n);
      for (int j = 0; j <= n; ++j) {
        Dual& seeded = j < n ? x[j] : p[elevator];
        seeded[1] = 1.0;
        model.Evaluate(x.data(), p.data(), u.data(), out.data());
        seeded[1] = 0.0;
        for (int i = 0; i < n; ++i) {
          EXPECT_EQ(vector_mode(i, j), out[i][1])
              << ToString(interpolation) << " " << i << ", " << j;
          EXPECT_EQ(f[i], out[i][0]);
        }
      }
      // The plain double evaluation takes a few shortcuts of its own.
      EXPECT_LT((f - Rhs(model, at)).norm(), 1e-12 * f.norm());
    }
  }
}

TEST(F16Derivatives, LinearTablesReportTheBreakpointWhereTheDerivativeJumps) {
  REQUIRE_F16_DATA();
  const F16Model model(F16Form::kFlight, LoadF16Tables(kDataDir, Interpolation::kLinear));
  OperatingPoint at = OperatingPoint::Defaults(model);
  at.x[1] = 15.0 / F16Geometry::kBookDegPerRad;  // alpha exactly on a breakpoint
  const auto why = model.NonSmoothAt(at);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("alpha_deg = 15"), std::string::npos) << *why;
  const F16Model smooth(F16Form::kFlight, LoadF16Tables(kDataDir, Interpolation::kCubicSpline));
  EXPECT_FALSE(smooth.NonSmoothAt(at).has_value());
}

// The reduced forms are the full equations with the stated states held.
TEST(F16Forms, ReducedFormsAgreeWithTheFullModel) {
  REQUIRE_F16_DATA();
  const auto tables = LoadF16Tables(kDataDir, Interpolation::kCubicSpline);
  const F16Model full(F16Form::kFull, tables), flight(F16Form::kFlight, tables),
      roll(F16Form::kRollCoupling, tables), lon(F16Form::kLongitudinal, tables);
  OperatingPoint a = OperatingPoint::Defaults(full);
  a.x << 480.0, 0.21, 0.05, 0.3, 0.1, 0.0, 0.4, -0.1, 0.2, 0.0, 0.0, 8000.0, 0.0;
  a.p[0] = 0.5;
  a.x[12] = F16CommandedPower(0.5);
  const Eigen::VectorXd ff = Rhs(full, a);
  OperatingPoint b = OperatingPoint::Defaults(flight);
  b.x << 480.0, 0.21, 0.05, 0.3, 0.1, 0.4, -0.1, 0.2;
  b.p.head(17) = a.p.head(17);
  b.p[17] = 8000.0;
  const Eigen::VectorXd fb = Rhs(flight, b);
  const int map[8] = {0, 1, 2, 3, 4, 6, 7, 8};
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(fb[i], ff[map[i]], 1e-12 * (1 + std::abs(ff[map[i]])));
  EXPECT_NEAR(ff[12], 0.0, 1e-12);  // engine at its commanded power
  // Roll coupling with gravity off: the alpha, beta, p, q, r equations.
  OperatingPoint gravity_off = a;
  gravity_off.p[16] = 0.0;
  const Eigen::VectorXd fg = Rhs(full, gravity_off);
  OperatingPoint c = OperatingPoint::Defaults(roll);
  c.x << 0.21, 0.05, 0.4, -0.1, 0.2;
  c.p.head(17) = a.p.head(17);
  c.p[17] = 480.0;
  c.p[18] = 8000.0;
  const Eigen::VectorXd fc = Rhs(roll, c);
  const int roll_map[5] = {1, 2, 6, 7, 8};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(fc[i], fg[roll_map[i]], 1e-12 * (1 + std::abs(fc[i])));
  // Longitudinal: beta = p = r = phi = 0 in the full model.
  OperatingPoint d = a;
  d.x[2] = d.x[3] = d.x[6] = d.x[8] = 0.0;
  d.p[15] = 0.0;
  const Eigen::VectorXd fd = Rhs(full, d);
  OperatingPoint e = OperatingPoint::Defaults(lon);
  e.x << 480.0, 0.21, 0.1, -0.1;
  e.p.head(17) = a.p.head(17);
  e.p[17] = 8000.0;
  const Eigen::VectorXd fe = Rhs(lon, e);
  EXPECT_NEAR(fe[0], fd[0], 1e-10);
  EXPECT_NEAR(fe[1], fd[1], 1e-12);
  EXPECT_NEAR(fe[2], fd[4], 1e-12);
  // q' of the full model has the product-of-inertia terms (zero here) only.
  EXPECT_NEAR(fe[3], fd[7], 1e-12);
}

TEST(F16Data, MalformedFileNamesFileLineAndField) {
  try {
    ParseCsvGrid("alpha_deg\\elevator_deg,-24,-12\n-10,0.1,0.2\n-5,0.3,x7\n", "cx.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "cx.csv");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 8);
    EXPECT_NE(std::string(e.what()).find("column '-12'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadF16Tables("/nonexistent", Interpolation::kLinear), InputError);
}

}  // namespace
}  // namespace bifctl
