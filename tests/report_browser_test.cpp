// The HTML report in a real browser: Debian's headless Chromium, driven by
// web/check_report.mjs (playwright-core, offline), opens the HP115 report of
// the README's main job and the report of a model whose texts are markup
// and script. Every plot must be drawn with the traces it should have, with
// no console error, page error, dialog or network request. Screenshots go
// to report_browser/ in the build's test directory.
//
// Skipped with the reason when chromium, node (>= 20) or the npm packages of
// web/ are not installed (bash scripts/bootstrap.sh test installs them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "report_test_support.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using nlohmann::json;
using testing::RunBifctl;
using testing::SourcePath;

std::string Chromium() {
  const char* path = std::getenv("CHROMIUM");
  return path != nullptr ? path : "/usr/bin/chromium";
}

std::string Run(const std::string& command, int* exit_code) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

// Empty when the browser check can run, else why not.
std::string WhyNoBrowser() {
  if (::access(Chromium().c_str(), X_OK) != 0)
    return Chromium() +
           " not found: install Debian's chromium (apt-get install chromium; "
           "bash scripts/bootstrap.sh test does it)";
  int code = 0;
  const std::string version = Run("node --version 2>/dev/null", &code);
  if (code != 0 || version.size() < 2) return "node not found (apt-get install npm)";
  if (std::atoi(version.c_str() + 1) < 20)
    return "node " + version + " is older than 20, which playwright-core needs";
  if (!std::filesystem::exists(SourcePath("web/node_modules/playwright-core/package.json")))
    return "web/node_modules/playwright-core missing: run npm ci --prefix web";
  return "";
}

std::filesystem::path OutputDir() {
  const auto dir = std::filesystem::current_path() / "report_browser";
  std::filesystem::create_directories(dir);
  return dir;
}

// check_report.mjs's result for the report at `html`.
json OpenInBrowser(const std::filesystem::path& html, const std::filesystem::path& screenshot,
                   const std::filesystem::path& plot_dir) {
  int code = 0;
  const std::string output =
      Run("node " + SourcePath("web/check_report.mjs") + " " + html.string() + " " +
              screenshot.string() + " " + plot_dir.string() + " 2>&1",
          &code);
  EXPECT_EQ(code, 0) << output;
  try {
    return json::parse(output);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "not JSON: " << output;
    return json::object();
  }
}

void ExpectCleanPage(const json& page) {
  EXPECT_EQ(page["console_errors"], json::array()) << page["console_errors"].dump(1);
  EXPECT_EQ(page["page_errors"], json::array()) << page["page_errors"].dump(1);
  EXPECT_EQ(page["dialogs"], json::array()) << page["dialogs"].dump(1);
  EXPECT_EQ(page["requests"], json::array()) << page["requests"].dump(1);
  // The charting library, the plot data, the code that draws them.
  EXPECT_EQ(page["script_elements"], 3);
}

TEST(ReportBrowser, Hp115ReportDrawsEveryPlot) {
  const std::string why = WhyNoBrowser();
  if (!why.empty()) GTEST_SKIP() << why;
  const auto dir = OutputDir();
  const auto html = dir / "hp115-report.html";
  // The README's main job.
  const auto r = RunBifctl(
      "report hp115 --param alpha --from 0.05 --to 0.6 --input dCn --measure beta --terms cubic "
      "--target-beta2 -10.22 --basin phi=-1:1:31 --basin p=-2:2:31 --quiet --out " +
      html.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto screenshot = dir / "hp115-report.png";
  const json page = OpenInBrowser(html, screenshot, dir / "hp115-plots");
  ExpectCleanPage(page);
  EXPECT_EQ(page["rendered"], "11");
  EXPECT_EQ(page["title"], "bifctl report: hp115");
  // Traces per plot (report_data.hpp has the layout): a bifurcation diagram
  // has 2 per equilibrium branch, 4 per orbit branch (max and min, stable
  // and unstable), one for the Hopf point and one for the two branch points
  // of the HP115 orbit branch; the design diagram both loops.
  const std::map<std::string, int> expected = {
      {"open-diagram", 8},       {"open-eigenvalues", 2}, {"open-floquet", 2},
      {"simulation-time", 4},    {"simulation-phase", 3}, {"basin-map", 1},
      {"design-diagram", 16},    {"design-time", 2},      {"closed-diagram", 8},
      {"closed-eigenvalues", 2}, {"closed-floquet", 2}};
  ASSERT_EQ(page["plots"].size(), expected.size()) << page["plots"].dump(1);
  for (const auto& [id, traces] : expected) {
    ASSERT_TRUE(page["plots"].contains(id)) << id;
    const json& plot = page["plots"][id];
    EXPECT_EQ(plot["traces"], traces) << id;
    // Every trace drawn in the SVG (HP115 has unstable orbit segments
    // between its two orbit branch points, so none is empty).
    EXPECT_EQ(plot["drawn"], traces) << id;
  }
  EXPECT_EQ(page["plots"]["open-diagram"]["x_title"], "alpha [rad]");
  EXPECT_EQ(page["plots"]["open-diagram"]["y_title"], "beta [rad]");
  EXPECT_EQ(page["plots"]["simulation-phase"]["x_title"], "p [rad/s]");
  EXPECT_EQ(page["plots"]["simulation-phase"]["y_title"], "phi [rad]");
  EXPECT_EQ(page["plots"]["basin-map"]["x_title"], "phi [rad]");
  const std::string text = page["body_text"];
  EXPECT_NE(text.find("HB1"), std::string::npos);
  EXPECT_NE(text.find("dCn = 11.99673924*beta^3"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(screenshot));
  EXPECT_GT(std::filesystem::file_size(screenshot), 100000u);
  std::cout << "screenshot: " << screenshot.string() << "\n";
}

TEST(ReportBrowser, ModelMarkupAndScriptShowAsText) {
  const std::string why = WhyNoBrowser();
  if (!why.empty()) GTEST_SKIP() << why;
  const auto dir = OutputDir();
  const std::string model = testing::WriteHostileModel(dir / "hostile");
  const auto html = dir / "hostile-report.html";
  const auto r = RunBifctl("report " + model + " --param mu --from -0.5 --to 0.5 --quiet --out " +
                           html.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json page = OpenInBrowser(html, dir / "hostile-report.png", dir / "hostile-plots");
  ExpectCleanPage(page);  // no alert() fired, no injected script element
  EXPECT_EQ(page["rendered"], "5");
  EXPECT_EQ(page["title"], "bifctl report: <script>alert(1)</script>");
  EXPECT_EQ(page["heading"], "bifctl report: <script>alert(1)</script>");
  const std::string text = page["body_text"];
  for (const char* shown : {"</script><script>alert(2)</script> & <img src=x onerror=alert(3)>",
                            "<script>alert(4)</script>", "\"quoted\" & 'single'",
                            "<!-- <script>alert(5)</script>", "x [<b>m</b>]"})
    EXPECT_NE(text.find(shown), std::string::npos) << shown << "\n" << text.substr(0, 2000);
  // The normal form's diagram: equilibria stable and unstable, orbits (max,
  // min; all stable, so the unstable ones are empty), the Hopf point.
  EXPECT_EQ(page["plots"]["open-diagram"]["traces"], 7);
  EXPECT_EQ(page["plots"]["open-diagram"]["drawn"], 5);
}

}  // namespace
}  // namespace bifctl
