#include "bifctl/control/export.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "bifctl/model/builtin.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

HopfDesign Hp115Design(bool washout) {
  auto model = LoadModel("hp115");
  DesignOptions o;
  o.inputs = {"dCn", "dCl"};
  o.measured = {"beta", "p", "r"};
  o.goal.beta2 = -9.0;
  if (washout) o.washout = 0.8;
  return DesignHopfControl(model, testing::DefaultsWith(*model, "alpha", 0.275), 0, o);
}

TEST(Export, FormulasNameEveryNonzeroTerm) {
  const HopfDesign d = Hp115Design(false);
  const std::string text = LawText(d);
  EXPECT_EQ(text.rfind("dCn = ", 0), 0u) << text;
  EXPECT_NE(text.find("\ndCl = "), std::string::npos);
  EXPECT_NE(text.find("beta^3"), std::string::npos);
  const std::string latex = LawLatex(d);
  EXPECT_NE(latex.find("\\beta^{3}"), std::string::npos) << latex;
  const auto j = LawJson(d);
  EXPECT_EQ(j["monomials"].size(), d.law.monomials.size());
  EXPECT_NEAR(j["beta2_closed_loop"].get<double>(), -9.0, 1e-9);
  EXPECT_EQ(j["operating_point"]["parameter"], "alpha");
}

// The C function, compiled by the system C compiler, computes the same
// inputs as the law inside bifctl.
TEST(Export, CFunctionCompilesAndMatchesTheLaw) {
  if (std::system("cc --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc)";
  for (bool washout : {false, true}) {
    const HopfDesign d = Hp115Design(washout);
    const fs::path dir =
        fs::temp_directory_path() / ("bifctl_export_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "law.c") << LawCFunction(d, "hp115");
    const double x[4] = {0.05, -0.2, 0.03, 0.1}, z[4] = {0.02, 0.1, -0.04, 0.3};
    std::ofstream(dir / "main.c")
        << "#include <stdio.h>\n"
        << (washout ? "void hp115_feedback(const double*, const double*, double*);\n"
                    : "void hp115_feedback(const double*, double*);\n")
        << "int main(void) { double x[4] = {0.05, -0.2, 0.03, 0.1}, z[4] = {0.02, 0.1, -0.04, "
           "0.3}, u[2];\n"
        << (washout ? "hp115_feedback(x, z, u);\n" : "hp115_feedback(x, u); (void)z;\n")
        << "printf(\"%.17g %.17g\\n\", u[0], u[1]); return 0; }\n";
    const std::string exe = (dir / "law").string();
    const std::string build = "cc -std=c99 -Wall -Werror -o " + exe + " " +
                              (dir / "law.c").string() + " " + (dir / "main.c").string();
    ASSERT_EQ(std::system(build.c_str()), 0) << LawCFunction(d, "hp115");
    FILE* pipe = popen(exe.c_str(), "r");
    double u_c[2] = {0, 0};
    ASSERT_EQ(fscanf(pipe, "%lf %lf", &u_c[0], &u_c[1]), 2);
    pclose(pipe);
    std::vector<double> state(x, x + 4);
    if (washout) state.insert(state.end(), z, z + 4);
    double u[2] = {0, 0};
    d.law.AddTo(state.data(), u);
    // The C function's u is in the law's input order (dCn, dCl).
    for (int j = 0; j < 2; ++j) {
      const double expected = u[d.law.inputs[j]];
      EXPECT_NEAR(u_c[j], expected, 1e-14 * (1 + std::abs(expected)));
      EXPECT_NE(expected, 0.0);
    }
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace bifctl
