// Aircraft files (aircraft/aircraft_file.hpp, docs/aircraft-files.md): the
// F-16 written as data against the built-in F-16, the check case, units,
// and an error with file, line and field for every kind of malformed input.
#include "bifctl/aircraft/aircraft_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "bifctl/aircraft/f16.hpp"
#include "bifctl/aircraft/trim.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

const std::string kDataDir = std::string(BIFCTL_SOURCE_DIR) + "/../shared/data/f16";
const std::string kF16File = std::string(BIFCTL_SOURCE_DIR) + "/models/f16.aircraft.toml";

#define REQUIRE_F16_DATA()                            \
  if (!std::filesystem::exists(kDataDir + "/cx.csv")) \
  GTEST_SKIP() << "F-16 data not found at " << kDataDir

struct FormPair {
  AircraftForm file_form;
  F16Form builtin_form;
  Interpolation interpolation;
};

// A state, parameter and input vector drawn over the flight envelope of the
// data (alpha -10..45 deg, |beta| <= 30 deg, controls within their limits),
// kept off the table breakpoints so that the linear tables are
// differentiable there too.
OperatingPoint RandomPoint(const Model& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * unit(*rng); };
  const ModelInfo& i = model.info();
  OperatingPoint at = OperatingPoint::Defaults(model);
  const double deg = M_PI / 180.0;
  auto set_state = [&](const char* name, double value) {
    if (auto k = i.FindState(name)) at.x[*k] = value;
  };
  auto set_parameter = [&](const char* name, double value) {
    if (auto k = i.FindParameter(name)) at.p[*k] = value;
  };
  set_state("V", in(150, 900));
  set_state("alpha", in(-8, 43) * deg);
  set_state("beta", in(-28, 28) * deg);
  set_state("phi", in(-1.5, 1.5));
  set_state("theta", in(-1.2, 1.2));
  set_state("psi", in(-3, 3));
  set_state("p", in(-2, 2));
  set_state("q", in(-1, 1));
  set_state("r", in(-1, 1));
  set_state("north", in(-1e4, 1e4));
  set_state("east", in(-1e4, 1e4));
  set_state("altitude", in(100, 40000));
  set_state("power", in(5, 95));
  set_parameter("throttle", in(0.05, 0.95));
  set_parameter("elevator", in(-23, 23) * deg);
  set_parameter("aileron", in(-19, 19) * deg);
  set_parameter("rudder", in(-28, 28) * deg);
  set_parameter("xcg", in(0.25, 0.45));
  set_parameter("V", in(150, 900));
  set_parameter("altitude", in(100, 40000));
  for (int k = 0; k < i.input_count(); ++k) at.u[k] = in(-0.01, 0.01);
  return at;
}

TEST(AircraftFile, F16FromTheFileHasTheBuiltInRightHandSide) {
  REQUIRE_F16_DATA();
  const FormPair forms[] = {
      {AircraftForm::kFull, F16Form::kFull, Interpolation::kLinear},
      {AircraftForm::kFull, F16Form::kFull, Interpolation::kCubicSpline},
      {AircraftForm::kFlight, F16Form::kFlight, Interpolation::kCubicSpline},
      {AircraftForm::kLongitudinal, F16Form::kLongitudinal, Interpolation::kLinear},
      {AircraftForm::kRollCoupling, F16Form::kRollCoupling, Interpolation::kCubicSpline},
      {AircraftForm::kRollCouplingWithGravity, F16Form::kRollCouplingWithGravity,
       Interpolation::kCubicSpline}};
  std::mt19937 rng(20240611);
  for (const FormPair& form : forms) {
    const auto file = AircraftModel::LoadFile(kF16File, {form.file_form, form.interpolation});
    const F16Model builtin(form.builtin_form, LoadF16Tables(kDataDir, form.interpolation));
    // Same symbols in the same order: one operating point serves both.
    ASSERT_EQ(file->info().state_count(), builtin.info().state_count());
    ASSERT_EQ(file->info().parameter_count(), builtin.info().parameter_count());
    for (int k = 0; k < builtin.info().parameter_count(); ++k) {
      EXPECT_EQ(file->info().parameters[k].name, builtin.info().parameters[k].name);
      // The file's control defaults are the book's trim (-0.7588 deg), the
      // built-in's a rounded value; the mass properties must be the same.
      if (k < 4) continue;
      EXPECT_NEAR(file->info().parameters[k].value, builtin.info().parameters[k].value,
                  1e-12 * std::abs(builtin.info().parameters[k].value))
          << builtin.info().parameters[k].name;
    }
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
      const OperatingPoint at = RandomPoint(builtin, &rng);
      const Eigen::VectorXd expected = Rhs(builtin, at), value = Rhs(*file, at);
      for (int k = 0; k < expected.size(); ++k) {
        worst = std::max(worst, std::abs(value[k] - expected[k]) / std::abs(expected[k]));
      }
      // The exact Jacobians agree too (both are AD through the same tables).
      if (trial % 20 == 0) {
        const Eigen::MatrixXd j = StateJacobian(*file, at), j_builtin = StateJacobian(builtin, at);
        EXPECT_LT((j - j_builtin).norm(), 1e-10 * j_builtin.norm());
      }
    }
    EXPECT_LT(worst, 1e-12) << ToString(form.file_form) << " " << ToString(form.interpolation);
  }
}

TEST(AircraftFile, F16FromTheFileReproducesTheCheckCase) {
  REQUIRE_F16_DATA();
  // Stevens & Lewis Table 3.5-2 (shared/data/f16/check_case.csv), in the
  // book's 13-state form with linear tables.
  const auto model =
      AircraftModel::LoadFile(kF16File, {AircraftForm::kFull, Interpolation::kLinear});
  const ModelInfo& i = model->info();
  OperatingPoint at = OperatingPoint::Defaults(*model);
  const double deg = M_PI / 180.0;
  at.x << 500, 0.5, -0.2, -1, 1, -1, 0.7, -0.8, 0.9, 1000, 900, 10000, 90;
  at.p[i.ParameterIndex("throttle")] = 0.9;
  at.p[i.ParameterIndex("elevator")] = 20 * deg;
  at.p[i.ParameterIndex("aileron")] = -15 * deg;
  at.p[i.ParameterIndex("rudder")] = -20 * deg;
  at.p[i.ParameterIndex("xcg")] = 0.4;
  const Eigen::VectorXd f = Rhs(*model, at);
  const double published[13] = {-75.23724, -0.8813491, -0.4759990, 2.505734,  0.3250820,
                                2.145926,  12.62679,   0.9649671,  0.5809759, 342.4439,
                                -266.7707, 248.1241,   -58.68999};
  for (int k = 0; k < 13; ++k) {
    // p', q', r' carry the known 2e-4 residual of every re-implementation
    // (data README); the rest agree to single precision.
    const double tolerance = (k >= 6 && k <= 8) ? 5e-4 : 1e-6;
    EXPECT_LT(std::abs(f[k] - published[k]) / std::abs(published[k]), tolerance)
        << i.states[k].name << "' = " << f[k];
  }
}

TEST(AircraftFile, LoadModelTakesAnAircraftFileAndTrimsIt) {
  REQUIRE_F16_DATA();
  const ModelPtr model = LoadModel(kF16File);
  ASSERT_NE(std::dynamic_pointer_cast<const AircraftModel>(model), nullptr);
  EXPECT_EQ(model->info().name, "f16_file");
  // The level trim of the built-in f16_flight (cubic tables), from the file.
  const auto trim = std::make_shared<TrimModel>(model, TrimOptions{});
  OperatingPoint at = OperatingPoint::Defaults(*trim);
  at.p[trim->info().ParameterIndex("V")] = 502.0;
  const EquilibriumResult e = SolveEquilibrium(*trim, at);
  ASSERT_TRUE(e.converged()) << e.message;
  const auto builtin = std::make_shared<TrimModel>(MakeF16Model("f16_flight"), TrimOptions{});
  const EquilibriumResult b = SolveEquilibrium(*builtin, at);
  ASSERT_TRUE(b.converged()) << b.message;
  EXPECT_LT((e.point.x - b.point.x).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(e.point.x[trim->info().StateIndex("alpha")], 0.037008163, 1e-8);
}

TEST(AircraftFile, InlineTablesUnitsAndSiSystem) {
  // A small aircraft in SI with inline tables: masses in kg and lbm, angles
  // in deg, speeds in kt all converted; a spline through a quadratic is exact
  // at the nodes and the polynomial term is exact everywhere.
  const std::string text = R"(
[aircraft]
name = "glider"
form = "longitudinal"
units = "si"
interpolation = "spline"
[initial]
V = "60 kt"
alpha = "3 deg"
[mass]
mass = "1000 lbm"
Ixx = "1000 kg m^2"
Iyy = "2000 kg*m^2"
Izz = "2800 kg*m^2"
[geometry]
S = "16 m^2"
b = "1100 cm"
cbar = "4.8 ft"
[environment]
atmosphere = "isa"
gravity = "9.80665 m/s^2"
[controls]
elevator = { unit = "rad", value = "-2 deg" }
[tables.lift]
axes = [{ variable = "alpha", unit = "deg", breakpoints = [-5, 0, 5, 10] }]
values = [-0.3, 0.2, 0.7, 1.2]
[aerodynamics]
CZ = [{ table = "lift", multiplier = "-1" }]
CX = [{ polynomial = { variable = "alpha", coefficients = [-0.02, 0, -0.5] } }]
Cm = [{ expression = "-0.8*alpha - 1.1*elevator" }, { table = "lift", multiplier = "0.01" }]
)";
  const auto model = AircraftModel::LoadString(text, "glider.aircraft.toml", ".");
  const ModelInfo& i = model->info();
  EXPECT_EQ(model->unit_system(), UnitSystem::kSi);
  EXPECT_NEAR(i.states[i.StateIndex("V")].value, 60 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(i.states[i.StateIndex("alpha")].value, 3 * M_PI / 180, 1e-15);
  EXPECT_NEAR(i.parameters[i.ParameterIndex("mass")].value, 453.59237, 1e-9);
  EXPECT_NEAR(i.parameters[i.ParameterIndex("elevator")].value, -2 * M_PI / 180, 1e-15);
  EXPECT_EQ(i.parameters[i.ParameterIndex("g")].unit, "m s^-2");
  // q' = M / Iyy with M = qbar S cbar Cm: check at alpha = 5 deg (a node).
  OperatingPoint at = OperatingPoint::Defaults(*model);
  const double alpha = 5 * M_PI / 180;
  at.x[i.StateIndex("alpha")] = alpha;
  at.x[i.StateIndex("V")] = 50.0;
  at.p[i.ParameterIndex("altitude")] = 0.0;
  const Eigen::VectorXd f = Rhs(*model, at);
  const double qbar = 0.5 * 1.225 * 50.0 * 50.0;  // ISA sea level density
  const double cm = -0.8 * alpha - 1.1 * (-2 * M_PI / 180) + 0.01 * 0.7;
  EXPECT_NEAR(f[i.StateIndex("q")], qbar * 16 * 4.8 * 0.3048 * cm / 2000, 1e-4 * std::abs(f[3]));
}

// ---- errors: file, line, field --------------------------------------------

const char* kMinimal = R"([aircraft]
units = "english"
[initial]
V = "500 ft/s"
[mass]
mass = "600 slug"
Ixx = "9000 slug*ft^2"
Iyy = "50000 slug*ft^2"
Izz = "58000 slug*ft^2"
[geometry]
S = "300 ft^2"
b = "30 ft"
cbar = "11 ft"
[environment]
atmosphere = "stevens_lewis"
gravity = "32.17 ft/s^2"
[controls]
elevator = { unit = "rad" }
[tables.T]
axes = [{ variable = "alpha", unit = "deg", breakpoints = [0, 10, 20] }]
values = [0.1, 0.2, 0.3]
[aerodynamics]
CZ = [{ table = "T" }]
)";

// The message of loading `text`, which must fail.
std::string ErrorOf(const std::string& text) {
  try {
    AircraftModel::LoadString(text, "bad.aircraft.toml", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(AircraftFileErrors, TheMinimalFileLoads) {
  EXPECT_NO_THROW(AircraftModel::LoadString(kMinimal, "ok.aircraft.toml", "."));
}

TEST(AircraftFileErrors, SyntaxError) {
  const std::string e = ErrorOf(Replace(kMinimal, "b = \"30 ft\"", "b = = \"30 ft\""));
  EXPECT_NE(e.find("bad.aircraft.toml:12:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
  // A string its line ends is named as such (the scan before toml++).
  const std::string open = ErrorOf(Replace(kMinimal, "b = \"30 ft\"", "b = \"30 ft"));
  EXPECT_NE(open.find("bad.aircraft.toml:12:5: error: the string is not closed on its line"),
            std::string::npos)
      << open;
}

TEST(AircraftFileErrors, PhysicallyImpossibleValues) {
  const std::string mass = ErrorOf(Replace(kMinimal, "\"600 slug\"", "\"-600 slug\""));
  EXPECT_NE(mass.find("bad.aircraft.toml:6:8: error: mass.mass: must be positive, got -600"),
            std::string::npos)
      << mass;
  const std::string ixx = ErrorOf(Replace(kMinimal, "\"9000 slug*ft^2\"", "\"0 slug*ft^2\""));
  EXPECT_NE(ixx.find("bad.aircraft.toml:7:7: error: mass: Ixx = 0 slug ft^2: a moment of inertia "
                     "must be positive"),
            std::string::npos)
      << ixx;
  const std::string triangle =
      ErrorOf(Replace(kMinimal, "\"58000 slug*ft^2\"", "\"60000 slug*ft^2\""));
  EXPECT_NE(triangle.find("bad.aircraft.toml:9:7: error: mass: no rigid body has these moments"),
            std::string::npos)
      << triangle;
  const std::string nan = ErrorOf(Replace(kMinimal, "\"600 slug\"", "\"nan slug\""));
  EXPECT_NE(nan.find("mass.mass: 'nan' is not a finite number"), std::string::npos) << nan;
  const std::string area = ErrorOf(Replace(kMinimal, "\"300 ft^2\"", "\"0 ft^2\""));
  EXPECT_NE(area.find("geometry.S: must be positive, got 0"), std::string::npos) << area;
  const std::string speed = ErrorOf(Replace(kMinimal, "\"500 ft/s\"", "\"0 kt\""));
  EXPECT_NE(speed.find("initial.V: must be positive"), std::string::npos) << speed;
  const std::string value = ErrorOf(Replace(kMinimal, "[0.1, 0.2, 0.3]", "[0.1, inf, 0.3]"));
  EXPECT_NE(value.find("tables.T.values[1]: inf is not a finite number"), std::string::npos)
      << value;
}

TEST(AircraftFileErrors, MissingRequiredField) {
  const std::string e = ErrorOf(Replace(kMinimal, "Iyy = \"50000 slug*ft^2\"\n", ""));
  EXPECT_NE(e.find("bad.aircraft.toml:5:"), std::string::npos) << e;  // the [mass] table
  EXPECT_NE(e.find("mass.Iyy: missing required field 'Iyy'"), std::string::npos) << e;
}

TEST(AircraftFileErrors, WrongType) {
  const std::string e = ErrorOf(Replace(kMinimal, "S = \"300 ft^2\"", "S = true"));
  EXPECT_NE(e.find("bad.aircraft.toml:11:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("geometry.S: expected a quantity"), std::string::npos) << e;
  const std::string number = ErrorOf(Replace(kMinimal, "S = \"300 ft^2\"", "S = 300"));
  EXPECT_NE(number.find("geometry.S: a length^2 needs a unit"), std::string::npos) << number;
}

TEST(AircraftFileErrors, UnknownFieldWithSuggestion) {
  const std::string e = ErrorOf(Replace(kMinimal, "cbar = \"11 ft\"", "chord = \"11 ft\""));
  EXPECT_NE(e.find("bad.aircraft.toml:13:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("geometry.chord: unknown field 'chord'"), std::string::npos) << e;
  const std::string close = ErrorOf(Replace(kMinimal, "Ixx =", "Ixxx ="));
  EXPECT_NE(close.find("mass.Ixxx: unknown field 'Ixxx' (did you mean 'Ixx'?)"), std::string::npos)
      << close;
}

TEST(AircraftFileErrors, UnknownUnit) {
  const std::string e = ErrorOf(Replace(kMinimal, "\"32.17 ft/s^2\"", "\"32.17 fts/s^2\""));
  EXPECT_NE(e.find("bad.aircraft.toml:16:"), std::string::npos) << e;
  EXPECT_NE(e.find("environment.gravity: unknown unit 'fts' (did you mean 'ft'?)"),
            std::string::npos)
      << e;
  const std::string axis = ErrorOf(Replace(kMinimal, "unit = \"deg\"", "unit = \"dgr\""));
  EXPECT_NE(axis.find("bad.aircraft.toml:20:"), std::string::npos) << axis;
  EXPECT_NE(axis.find("tables.T.axes[0].unit: unknown unit 'dgr'"), std::string::npos) << axis;
  const std::string dimension = ErrorOf(Replace(kMinimal, "\"600 slug\"", "\"600 ft\""));
  EXPECT_NE(dimension.find("bad.aircraft.toml:6:"), std::string::npos) << dimension;
  EXPECT_NE(dimension.find("mass.mass: unit 'ft' is a length, expected a mass"), std::string::npos)
      << dimension;
}

TEST(AircraftFileErrors, TableShapeMismatch) {
  const std::string e = ErrorOf(Replace(kMinimal, "[0.1, 0.2, 0.3]", "[0.1, 0.2]"));
  EXPECT_NE(e.find("bad.aircraft.toml:21:10:"), std::string::npos) << e;
  EXPECT_NE(e.find("tables.T.values: table shape mismatch: expected an array of 3 values"),
            std::string::npos)
      << e;
  const std::string two_d = ErrorOf(Replace(
      Replace(kMinimal, "breakpoints = [0, 10, 20] }]",
              "breakpoints = [0, 10, 20] }, { variable = \"beta\", unit = \"rad\", breakpoints = "
              "[0, 1] }]"),
      "[0.1, 0.2, 0.3]", "[[0.1, 0.2], [0.3, 0.4], [0.5]]"));
  EXPECT_NE(two_d.find("bad.aircraft.toml:21:"), std::string::npos) << two_d;
  EXPECT_NE(two_d.find("tables.T.values[2]: table shape mismatch: expected an array of 2 values "
                       "along axis 1 (beta"),
            std::string::npos)
      << two_d;
}

TEST(AircraftFileErrors, NonMonotoneBreakpoints) {
  const std::string e = ErrorOf(Replace(kMinimal, "[0, 10, 20]", "[0, 20, 10]"));
  EXPECT_NE(e.find("bad.aircraft.toml:20:"), std::string::npos) << e;
  EXPECT_NE(e.find("tables.T.axes[0].breakpoints: breakpoints must increase strictly: [1] = 20 "
                   "then [2] = 10"),
            std::string::npos)
      << e;
}

TEST(AircraftFileErrors, UnknownVariableInABuildUp) {
  const std::string e =
      ErrorOf(Replace(kMinimal, "CZ = [{ table = \"T\" }]",
                      "CZ = [{ table = \"T\", multiplier = \"cbar/(2*V)*qq\" }]"));
  EXPECT_NE(e.find("bad.aircraft.toml:23:"), std::string::npos) << e;
  EXPECT_NE(e.find("aerodynamics.CZ[0].multiplier: unknown variable 'qq' (did you mean 'q'?)"),
            std::string::npos)
      << e;
  const std::string axis =
      ErrorOf(Replace(kMinimal, "variable = \"alpha\"", "variable = \"alfa\""));
  EXPECT_NE(axis.find("bad.aircraft.toml:20:"), std::string::npos) << axis;
  EXPECT_NE(axis.find("tables.T.axes[0].variable: unknown variable 'alfa' (did you mean 'alpha'?)"),
            std::string::npos)
      << axis;
  const std::string table = ErrorOf(Replace(kMinimal, "table = \"T\"", "table = \"U\""));
  EXPECT_NE(table.find("aerodynamics.CZ[0].table: unknown table 'U'"), std::string::npos) << table;
}

TEST(AircraftFileErrors, MissingTableFileNamesTheField) {
  const std::string e =
      ErrorOf(Replace(kMinimal, "values = [0.1, 0.2, 0.3]", "csv = \"no/such/file.csv\""));
  EXPECT_NE(e.find("bad.aircraft.toml:21:"), std::string::npos) << e;
  EXPECT_NE(e.find("tables.T.csv: cannot read 'no/such/file.csv'"), std::string::npos) << e;
}

TEST(AircraftFileCli, TrimAcceptsAnAircraftFileAndBadFilesExitWith2) {
  REQUIRE_F16_DATA();
  const testing::CommandResult ok =
      testing::RunBifctl("trim " + kF16File + " --set V=502 --set altitude=0");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("2.12041 deg"), std::string::npos) << ok.output;
  const std::string bad = ::testing::TempDir() + "/bad.aircraft.toml";
  {
    std::ofstream out(bad);
    out << Replace(kMinimal, "\"600 slug\"", "\"600 slugs\"");
  }
  const testing::CommandResult failed = testing::RunBifctl("info " + bad);
  EXPECT_EQ(failed.exit_code, 2) << failed.output;
  EXPECT_NE(failed.output.find("bad.aircraft.toml:6:"), std::string::npos) << failed.output;
  EXPECT_NE(failed.output.find("mass.mass: unknown unit 'slugs' (did you mean 'slug'?)"),
            std::string::npos)
      << failed.output;
}

}  // namespace
}  // namespace bifctl
