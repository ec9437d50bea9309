// Typed access to the fields of an aircraft file: quantities with units
// converted into the file's system, finite values, positions of errors
// inside strings.
#include "bifctl/aircraft/aircraft_document.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace bifctl {
namespace {

class Document {
 public:
  explicit Document(const std::string& text, UnitSystem units = UnitSystem::kEnglish)
      : doc_(text, "d.toml"), root_(doc_.Parse()) {
    doc_.set_units(units);
  }
  const toml::node& operator[](const char* key) const { return *root_.get(key); }
  AircraftDocument& doc() { return doc_; }

 private:
  AircraftDocument doc_;
  toml::table root_;
};

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AircraftDocument, QuantitiesAreConvertedIntoTheFilesUnits) {
  Document d("area = \"27.87 m^2\"\nspeed = \"100 kt\"\nmass = \"1 slug\"\nangle = \"90 deg\"\n");
  EXPECT_NEAR(d.doc().Quantity(d["area"], "area", Dim(2, 0, 0)), 27.87 / (0.3048 * 0.3048), 1e-9);
  EXPECT_NEAR(d.doc().Quantity(d["speed"], "speed", Dim(1, 0, -1)), 100 * 1852.0 / 3600 / 0.3048,
              1e-9);
  EXPECT_EQ(d.doc().Quantity(d["mass"], "mass", Dim(0, 1, 0)), 1.0);
  EXPECT_NEAR(d.doc().Quantity(d["angle"], "angle", Dim(0, 0, 0, 1)), M_PI / 2, 1e-15);
  Document si("mass = \"1 slug\"\n", UnitSystem::kSi);
  EXPECT_NEAR(si.doc().Quantity(si["mass"], "mass", Dim(0, 1, 0)), 14.593902937, 1e-8);
}

TEST(AircraftDocument, NonFiniteValuesAreRefusedWhereTheyAre) {
  Document d("a = \"nan slug\"\nb = inf\nc = \"1e308 nmi\"\nd = \"  \\t inf ft\"\ne = [1, -inf]\n");
  EXPECT_EQ(
      ErrorOf([&] { d.doc().Quantity(d["a"], "a", Dim(0, 1, 0)); }),
      "d.toml:1:6: error: a: 'nan' is not a finite number\n    a = \"nan slug\"\n         ^~~");
  EXPECT_NE(ErrorOf([&] { d.doc().Number(d["b"], "b"); })
                .find("d.toml:2:5: error: b: inf is not "
                      "a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { d.doc().Quantity(d["c"], "c", Dim(1, 0, 0)); })
                .find("d.toml:3:6: error: c: '1e308 nmi' is out of the range of double precision "
                      "in english units"),
            std::string::npos);
  // The caret is through the \t escape: column 6 is the first space.
  EXPECT_NE(ErrorOf([&] { d.doc().Quantity(d["d"], "d", Dim(1, 0, 0)); }).find("d.toml:4:6:"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { d.doc().Numbers(d["e"], "e"); })
                .find("d.toml:5:9: error: e[1]: -inf is "
                      "not a finite number"),
            std::string::npos);
}

TEST(AircraftDocument, UnitErrorsPointAtTheUnit) {
  Document d("m = \"600 slugs\"\nl = \"3 ft^99\"\n");
  EXPECT_NE(ErrorOf([&] {
              d.doc().Quantity(d["m"], "m", Dim(0, 1, 0));
            }).find("d.toml:1:10: error: m: unknown unit 'slugs' (did you mean 'slug'?)"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              d.doc().Quantity(d["l"], "l", Dim(1, 0, 0));
            }).find("d.toml:2:8: error: l: unit 'ft^99': exponent 99 is out of range (-12 to 12)"),
            std::string::npos);
}

TEST(AircraftDocument, PositiveValues) {
  Document d("m = \"-1 slug\"\n");
  EXPECT_EQ(
      ErrorOf([&] { d.doc().RequirePositive(d["m"], "m", -1, "a mass"); }),
      "d.toml:1:5: error: m: must be positive, got -1 (a mass)\n    m = \"-1 slug\"\n        ^");
  EXPECT_EQ(ErrorOf([&] { d.doc().RequirePositive(d["m"], "m", 2, "a mass"); }), "");
}

}  // namespace
}  // namespace bifctl
