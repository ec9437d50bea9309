#include "bifctl/model/text_model.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <random>

#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using testing::ModelFromText;
using testing::SourcePath;

TEST(TextModel, LoadsSymbolsInFileOrderWithUnits) {
  auto model = ModelFromText(R"toml(
[model]
name = "demo"
description = "a demo"
[states]
zeta = { unit = "m", initial = 0.5, description = "first" }
alpha = 1.5
[parameters]
k = { value = "15deg", unit = "rad" }
c = 2
[inputs]
u = { unit = "N" }
[definitions]
b = "a2 + 1"
a2 = "k*c"
[equations]
alpha = "-alpha + u"
zeta = "b*zeta"
[outputs]
twice = "2*zeta + b"
)toml");
  const ModelInfo& info = model->info();
  EXPECT_EQ(info.name, "demo");
  ASSERT_EQ(info.state_count(), 2);
  EXPECT_EQ(info.states[0].name, "zeta");  // file order, not sorted
  EXPECT_EQ(info.states[0].unit, "m");
  EXPECT_DOUBLE_EQ(info.states[0].value, 0.5);
  EXPECT_DOUBLE_EQ(info.states[1].value, 1.5);
  EXPECT_NEAR(info.parameters[0].value, 15 * M_PI / 180, 1e-15);
  EXPECT_EQ(info.inputs[0].unit, "N");
  const double x[2] = {2.0, 3.0}, p[2] = {0.25, 2.0}, u[1] = {0.75};
  double f[2], y[1];
  model->Evaluate(x, p, u, f);
  EXPECT_DOUBLE_EQ(f[0], (0.25 * 2 + 1) * 2.0);  // definitions in dependency order
  EXPECT_DOUBLE_EQ(f[1], -3.0 + 0.75);
  ASSERT_TRUE(model->has_outputs());
  model->EvaluateOutputs(x, p, u, y);
  EXPECT_DOUBLE_EQ(y[0], 4.0 + 1.5);
}

TEST(TextModel, ParameterCacheFollowsParameterChanges) {
  auto model = ModelFromText(R"toml(
[states]
x = 0
[parameters]
a = 1
[equations]
x = "sin(a)*x"
)toml");
  const double x[1] = {2.0};
  double f[1];
  for (double a : {0.1, 0.2, 0.2, 0.3}) {
    model->Evaluate(x, &a, nullptr, f);
    EXPECT_DOUBLE_EQ(f[0], std::sin(a) * 2.0);
  }
}

// The text HP115 model and the built-in C++ one are the same equations.
TEST(TextModel, Hp115FileMatchesBuiltinModel) {
  auto text = TextModel::LoadFile(SourcePath("models/hp115.toml"));
  auto builtin = LoadModel("hp115");
  ASSERT_EQ(text->info().parameter_count(), builtin->info().parameter_count());
  for (int i = 0; i < text->info().parameter_count(); ++i) {
    EXPECT_EQ(text->info().parameters[i].name, builtin->info().parameters[i].name);
    EXPECT_DOUBLE_EQ(text->info().parameters[i].value, builtin->info().parameters[i].value);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<double> p = text->info().DefaultParameters();
  for (int trial = 0; trial < 20; ++trial) {
    double x[4], u[2] = {0.01 * d(rng), 0.01 * d(rng)}, f1[4], f2[4];
    for (double& v : x) v = d(rng);
    p[0] = 0.3 + 0.2 * d(rng);
    text->Evaluate(x, p.data(), u, f1);
    builtin->Evaluate(x, p.data(), u, f2);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(f1[i], f2[i], 1e-13 * (1 + std::abs(f2[i])));
  }
}

// The built-in models written as equations have a compiled-in model file with the same
// equations (closed-loop models are written from it).
TEST(TextModel, BuiltinModelFilesMatchTheirCppModels) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (const std::string name : {"hp115", "lorenz", "brusselator"}) {
    const auto text = BuiltinModelText(name);
    ASSERT_TRUE(text.has_value()) << name;
    auto from_text = TextModel::LoadString(*text, name + ".toml");
    auto builtin = LoadModel(name);
    const ModelInfo& a = from_text->info();
    const ModelInfo& b = builtin->info();
    ASSERT_EQ(a.state_count(), b.state_count()) << name;
    ASSERT_EQ(a.parameter_count(), b.parameter_count()) << name;
    ASSERT_EQ(a.input_count(), b.input_count()) << name;
    for (int i = 0; i < a.state_count(); ++i) EXPECT_EQ(a.states[i].name, b.states[i].name);
    for (int i = 0; i < a.parameter_count(); ++i) {
      EXPECT_EQ(a.parameters[i].name, b.parameters[i].name);
      EXPECT_DOUBLE_EQ(a.parameters[i].value, b.parameters[i].value);
    }
    for (int trial = 0; trial < 10; ++trial) {
      std::vector<double> x(a.state_count()), u(a.input_count(), 0.01 * d(rng));
      std::vector<double> p = a.DefaultParameters(), f1(x.size()), f2(x.size());
      for (double& v : x) v = d(rng);
      for (double& v : p) v *= 1 + 0.1 * d(rng);
      from_text->Evaluate(x.data(), p.data(), u.data(), f1.data());
      builtin->Evaluate(x.data(), p.data(), u.data(), f2.data());
      for (size_t i = 0; i < x.size(); ++i)
        EXPECT_NEAR(f1[i], f2[i], 1e-13 * (1 + std::abs(f2[i]))) << name;
    }
  }
}

// Each malformed model gets its own message with file, line and column.
struct BadModel {
  const char* name;
  const char* text;
  const char* location;  // "line:column"
  const char* message_part;
};

class TextModelErrors : public ::testing::TestWithParam<BadModel> {};

TEST_P(TextModelErrors, NameFileLineColumnAndText) {
  const BadModel& bad = GetParam();
  try {
    TextModel::LoadString(bad.text, "bad.toml");
    FAIL() << "no error for " << bad.name;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::string("bad.toml:") + bad.location + ":"), std::string::npos)
        << bad.name << ": " << what;
    EXPECT_NE(what.find(bad.message_part), std::string::npos) << bad.name << ": " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Messages, TextModelErrors,
    ::testing::Values(
        BadModel{"toml syntax", "[states]\nx = = 1\n", "2:5", "bad.toml"},
        BadModel{"unknown symbol", "[states]\nbeta = 0\n[equations]\nbeta = \"-bta\"\n", "4:10",
                 "unknown symbol 'bta' (did you mean 'beta'?)"},
        BadModel{"syntax in equation", "[states]\nx = 0\n[equations]\nx = \"1 + * x\"\n", "4:10",
                 "unexpected '*'"},
        BadModel{"wrong arity", "[states]\nx = 0\n[equations]\nx = \"2*atan2(x)\"\n", "4:8",
                 "takes 2 arguments"},
        BadModel{"duplicate name", "[states]\nx = 0\n[parameters]\nx = 1\n[equations]\nx = \"x\"\n",
                 "4:1", "duplicate name 'x': already a state (line 2)"},
        BadModel{"state without equation", "[states]\nx = 0\ny = 0\n[equations]\nx = \"y\"\n",
                 "3:1", "state 'y' has no equation"},
        BadModel{"equation for unknown state",
                 "[states]\nx = 0\n[equations]\nx = \"x\"\nz = \"1\"\n", "5:1",
                 "equation for 'z', which is not a state"},
        BadModel{"non-numeric value",
                 "[states]\nx = 0\n[parameters]\nk = \"fast\"\n[equations]\nx = \"k\"\n", "4:5",
                 "parameter 'k': 'fast' is not a number"},
        BadModel{"definition cycle",
                 "[states]\nx = 0\n[definitions]\na = \"b\"\nb = \"a + x\"\n"
                 "[equations]\nx = \"a\"\n",
                 "4:1", "definitions form a cycle: a -> b -> a"},
        BadModel{"reserved name", "[states]\nsin = 0\n[equations]\nsin = \"1\"\n", "2:1",
                 "reserved"},
        BadModel{"unknown field",
                 "[states]\nx = { initial = 0, unit = \"m\", colour = 1 }\n"
                 "[equations]\nx = \"1\"\n",
                 "2:32", "unknown field 'colour'"},
        BadModel{"unknown section", "[states]\nx = 0\n[equation]\nx = \"1\"\n", "3:2",
                 "unknown section 'equation'"},
        BadModel{"no states", "[parameters]\nk = 1\n", "1:1", "no [states]"},
        BadModel{"multi-line expression",
                 "[states]\nx = 0\n[equations]\nx = \"\"\"\n1 +\n  2 * unknownthing\"\"\"\n", "6:7",
                 "unknown symbol 'unknownthing'"},
        // The caret through escapes: two \t escapes are two characters of
        // the expression and four columns of the line.
        BadModel{"after escapes", "[states]\nx = 0\n[equations]\nx = \"\\t\\t2*y\"\n", "4:12",
                 "unknown symbol 'y'"},
        BadModel{"infinite parameter", "[states]\nx = 0\n[parameters]\nk = inf\n", "4:5",
                 "parameter 'k': inf is not a finite number"},
        BadModel{"nan initial value", "[states]\nx = { initial = nan }\n", "2:17",
                 "state 'x': nan is not a finite number"},
        BadModel{"infinite input", "[states]\nx = 0\n[inputs]\nu = -inf\n", "4:5",
                 "input 'u': -inf is not a finite number"},
        BadModel{"non-ASCII bare key", "[states]\n\xce\xb9 = 0\n", "2:1",
                 "character '\xce\xb9' outside a string or comment"}),
    [](const ::testing::TestParamInfo<BadModel>& info) {
      std::string name;
      for (char c : std::string(info.param.name))
        name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return name;
    });

TEST(TextModel, MissingFileIsAnInputError) {
  EXPECT_THROW(TextModel::LoadFile("/nonexistent/model.toml"), InputError);
  EXPECT_THROW(LoadModel("no-such-model"), InputError);
}

TEST(TextModel, ADirectoryIsNamedAsOne) {
  const std::string dir = ::testing::TempDir();
  for (auto load : {+[](const std::string& p) { TextModel::LoadFile(p); },
                    +[](const std::string& p) { LoadModel(p); }}) {
    try {
      load(dir);
      FAIL() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir + ": error: is a directory, not a model file");
    }
  }
}

TEST(TextModel, LongChainsOfDefinitionsAndLongSumsLoad) {
  std::string text = "[states]\nx = 0.5\n[definitions]\n";
  for (int i = 0; i < 5000; ++i) text += fmt::format("d{} = \"d{} + 1\"\n", i, i + 1);
  text += "d5000 = \"2*x\"\n[equations]\nx = \"d0 - d2\"\n[outputs]\ny = \"d4000\"\n";
  const auto model = testing::ModelFromText(text);
  const double x = 0.5;
  double f, y;
  model->Evaluate(&x, nullptr, nullptr, &f);
  model->EvaluateOutputs(&x, nullptr, nullptr, &y);
  EXPECT_EQ(f, 2.0);
  EXPECT_EQ(y, 1000 + 2 * x);
}

TEST(TextModel, AFiveThousandDefinitionCycleIsShownByItsEnds) {
  std::string text = "[states]\nx = 0.5\n[definitions]\n";
  for (int i = 0; i < 5000; ++i) text += fmt::format("d{} = \"d{} + 1\"\n", i, (i + 1) % 5000);
  try {
    testing::ModelFromText(text + "[equations]\nx = \"d0\"\n");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(),
              "definitions form a cycle: d0 -> d1 -> d2 -> d3 -> d4 -> d5 -> ... (4989 more) -> "
              "d4995 -> d4996 -> d4997 -> d4998 -> d4999 -> d0");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 1);
  }
}

TEST(TextModel, ALongLineIsShownAsAWindowWithTheCaretInPlace) {
  std::string sum;
  for (int i = 0; i < 100000; ++i) sum += "x + ";
  try {
    testing::ModelFromText("[states]\nx = 0\n[equations]\nx = \"" + sum + "q\"\n");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().column, 400006);
    // The first line of the message, then the window and the caret.
    const std::string excerpt = what.substr(what.find('\n') + 1);
    EXPECT_LT(excerpt.size(), 300u);
    const size_t caret = excerpt.rfind('^');
    const size_t line_end = excerpt.find('\n');
    EXPECT_EQ(excerpt[caret - (line_end + 1)], 'q');
  }
}

}  // namespace
}  // namespace bifctl
