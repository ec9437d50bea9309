#include "bifctl/model/model_writer.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace bifctl {
namespace {

TEST(ModelWriter, Hp115RoundTripsThroughTheWriter) {
  auto original = TextModel::LoadFile(testing::SourcePath("models/hp115.toml"));
  const std::string text = WriteModelToml(original->source(), "written back\nby a test");
  EXPECT_EQ(text.rfind("# written back\n# by a test\n", 0), 0u);
  auto again = TextModel::LoadString(text, "again.toml");
  const ModelInfo& a = original->info();
  const ModelInfo& b = again->info();
  ASSERT_EQ(a.state_count(), b.state_count());
  for (int i = 0; i < a.state_count(); ++i) {
    EXPECT_EQ(a.states[i].name, b.states[i].name);
    EXPECT_EQ(a.states[i].unit, b.states[i].unit);
    EXPECT_EQ(a.states[i].description, b.states[i].description);
  }
  ASSERT_EQ(a.parameter_count(), b.parameter_count());
  for (int i = 0; i < a.parameter_count(); ++i) {
    EXPECT_EQ(a.parameters[i].name, b.parameters[i].name);
    EXPECT_EQ(a.parameters[i].value, b.parameters[i].value);  // exact digits
  }
  EXPECT_EQ(a.input_count(), b.input_count());
  EXPECT_EQ(a.outputs.size(), b.outputs.size());
  EXPECT_EQ(original->source().definitions.size(), again->source().definitions.size());
  const double x[4] = {0.1, -0.2, 0.3, 0.05}, u[2] = {0.01, -0.02};
  const std::vector<double> p = a.DefaultParameters();
  double f1[4], f2[4];
  original->Evaluate(x, p.data(), u, f1);
  again->Evaluate(x, p.data(), u, f2);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f1[i], f2[i]);
}

TEST(ModelWriter, EscapesStrings) {
  EXPECT_EQ(TomlString("a \"b\" \\ c\n"), "\"a \\\"b\\\" \\\\ c\\n\"");
}

}  // namespace
}  // namespace bifctl
