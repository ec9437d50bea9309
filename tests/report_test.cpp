// The HTML report: escaping of everything that comes from a model file,
// the trace layout of the bifurcation diagram, `bifctl report` and the
// --report option of the analysis commands, and progress bars that show on
// a terminal only.
#include "bifctl/io/report.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "bifctl/io/report_assets.hpp"
#include "bifctl/io/report_data.hpp"
#include "report_test_support.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

using nlohmann::json;
using testing::ReadFile;
using testing::RunBifctl;

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("bifctl_report_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The plot specifications embedded in a report.
json EmbeddedPlots(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"bifctl-report-data\">";
  const size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t end = html.find("</script>", begin);
  return json::parse(html.substr(begin + open.size(), end - begin - open.size()))["plots"];
}

json PlotById(const json& plots, const std::string& id) {
  for (const auto& p : plots)
    if (p["id"] == id) return p;
  ADD_FAILURE() << "no plot " << id;
  return json::object();
}

TEST(ReportEscaping, HtmlEntities) {
  EXPECT_EQ(EscapeHtml("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(EscapeHtml("plain beta [rad]"), "plain beta [rad]");
}

TEST(ReportEscaping, JsonForScriptHasNoMarkupCharactersAndParsesBack) {
  const json value = {{"name", "</script><!-- <b>&amp;\u2028\u2029"}, {"x", {1.5, -2}}};
  const std::string text = JsonForScript(value);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA8"), std::string::npos);
  EXPECT_EQ(text.find("\xE2\x80\xA9"), std::string::npos);
  EXPECT_NE(text.find("\\u003c/script\\u003e"), std::string::npos);
  EXPECT_NE(text.find("\\u2028\\u2029"), std::string::npos);
  EXPECT_EQ(json::parse(text), value);
}

TEST(ReportEscaping, PageShowsModelTextOnlyEscaped) {
  ReportDocument doc;
  doc.title = "bifctl report: <script>alert(1)</script>";
  ReportSection s{"model", "Model </script><img src=x onerror=alert(2)>", {}};
  s.blocks.push_back(ReportParagraph{"<!-- <script>alert(3)</script>"});
  s.blocks.push_back(ReportTable{{"state", "<i>unit</i>"}, {{"x", "<script>alert(4)</script>"}}});
  ReportPlot plot;
  plot.id = "p";
  plot.traces = json::array({{{"name", "</script><script>alert(5)</script>"}}});
  s.blocks.push_back(plot);
  doc.sections.push_back(s);
  const std::string html = RenderReportHtml(doc);
  for (const char* raw : {"<script>alert", "<img src=x", "<!-- <script", "<i>unit"})
    EXPECT_EQ(html.find(raw), std::string::npos) << raw;
  EXPECT_NE(html.find("<title>bifctl report: &lt;script&gt;alert(1)&lt;/script&gt;</title>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>&lt;script&gt;alert(4)&lt;/script&gt;</td>"), std::string::npos);
  // The plot's name travels in the JSON, escaped, and parses back intact.
  EXPECT_EQ(EmbeddedPlots(html)[0]["traces"][0]["name"], "</script><script>alert(5)</script>");
  EXPECT_EQ(PlotIds(doc), std::vector<std::string>{"p"});
}

// A branch along x = parameter with the given stability at each point.
Branch BranchWith(const std::vector<Stability>& stability) {
  Branch b;
  b.parameter = 0;
  b.parameter_name = "mu";
  for (size_t i = 0; i < stability.size(); ++i) {
    BranchPoint p;
    p.parameter = static_cast<double>(i);
    p.x = Eigen::VectorXd::Constant(1, 10.0 * i);
    p.stability = stability[i];
    p.eigenvalues = Eigen::VectorXcd::Constant(1, std::complex<double>(i - 2.0, 1.0));
    b.points.push_back(p);
  }
  return b;
}

BifurcationStudy OneStateStudy() {
  BifurcationStudy study;
  study.info.name = "line";
  study.info.states = {{"x", "m", "position", 0.0}};
  study.info.parameters = {{"mu", "1/s", "parameter", 0.0}};
  return study;
}

TEST(ReportDiagram, StableSolidUnstableDashedBrokenWhereStabilityChanges) {
  using S = Stability;
  BifurcationStudy study = OneStateStudy();
  study.branches.push_back(
      BranchWith({S::kStable, S::kStable, S::kUnstable, S::kUnstable, S::kStable, S::kStable}));
  study.normal_forms.push_back({{"label", "HB1"},
                                {"index", 2},
                                {"branch", 0},
                                {"type", "HB"},
                                {"mu_c", 2.0},
                                {"beta2", -1.5},
                                {"verdict", "supercritical"}});
  const ReportPlot plot = BifurcationDiagramPlot({study}, "diagram");
  ASSERT_EQ(plot.traces.size(), 3u);  // stable, unstable, the special point
  // Segment [i-1, i] is stable when neither end is unstable.
  EXPECT_EQ(plot.traces[0]["x"], json::parse("[0, 1, null, 4, 5]"));
  EXPECT_EQ(plot.traces[0]["y"], json::parse("[0, 10, null, 40, 50]"));
  EXPECT_EQ(plot.traces[0]["line"]["dash"], "solid");
  EXPECT_EQ(plot.traces[1]["x"], json::parse("[1, 2, 3, 4]"));
  EXPECT_EQ(plot.traces[1]["line"]["dash"], "dash");
  EXPECT_EQ(plot.traces[2]["x"], json::parse("[2]"));
  EXPECT_EQ(plot.traces[2]["y"], json::parse("[20]"));
  EXPECT_EQ(plot.traces[2]["text"], json::parse(R"(["HB1"])"));
  EXPECT_EQ(plot.traces[2]["marker"]["symbol"], json::parse(R"(["diamond"])"));
  EXPECT_EQ(plot.traces[2]["hovertext"][0], "HB1<br>mu_c = 2<br>beta2 = -1.5<br>supercritical");
  EXPECT_EQ(plot.layout["xaxis"]["title"]["text"], "mu [1/s]");
  EXPECT_EQ(plot.layout["yaxis"]["title"]["text"], "x [m]");
  // The menu: the state, then the norm; each sets the y of all three traces.
  const json& buttons = plot.layout["updatemenus"][0]["buttons"];
  ASSERT_EQ(buttons.size(), 2u);
  EXPECT_EQ(buttons[1]["label"], "norm");
  EXPECT_EQ(buttons[1]["args"][0]["y"].size(), 3u);
  EXPECT_EQ(buttons[1]["args"][0]["y"][2], json::parse("[20]"));  // |x| at the point
}

TEST(ReportDiagram, NeutralPointsJoinStableSegments) {
  using S = Stability;
  BifurcationStudy study = OneStateStudy();
  study.branches.push_back(BranchWith({S::kStable, S::kNeutral, S::kUnstable}));
  const ReportPlot plot = BifurcationDiagramPlot({study}, "diagram");
  ASSERT_EQ(plot.traces.size(), 2u);
  EXPECT_EQ(plot.traces[0]["x"], json::parse("[0, 1]"));
  EXPECT_EQ(plot.traces[1]["x"], json::parse("[1, 2]"));
}

TEST(ReportDiagram, EigenvalueLocusOneTracePerBranchPlusSpecialPoints) {
  using S = Stability;
  Branch b = BranchWith({S::kStable, S::kStable, S::kUnstable});
  b.points[1].type = PointType::kHopf;
  const ReportPlot plot = EigenvalueLocusPlot(OneStateStudy().info, {b}, "eig");
  ASSERT_EQ(plot.traces.size(), 2u);
  EXPECT_EQ(plot.traces[0]["x"], json::parse("[-2, -1, 0]"));
  EXPECT_EQ(plot.traces[0]["marker"]["color"], json::parse("[0, 1, 2]"));
  EXPECT_EQ(plot.traces[1]["x"], json::parse("[-1]"));
}

const std::string kMainJob =
    "report hp115 --param alpha --from 0.05 --to 0.6 --input dCn --measure beta --terms cubic "
    "--target-beta2 -10.22 --basin phi=-1:1:11 --basin p=-2:2:11";

TEST(ReportCommand, Hp115OpenAndClosedLoop) {
  const auto dir = TempDir("hp115");
  const std::string path = (dir / "hp115.html").string();
  const auto r = RunBifctl(kMainJob + " --out " + path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("HB1   alpha = 0.275301497181"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("closed-loop beta2 = -10.22 (target -10.22), at the design point "
                          "verified"),
            std::string::npos)
      << r.output;
  // The range check: the designed orbits lose stability at the closed
  // loop's branch point of cycles, the open loop's at its own; so the law
  // is verified at the design point only.
  EXPECT_NE(r.output.find("range check, open loop:   a branch point of cycles (BP) at alpha = "
                          "0.1211111088"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("range check, closed loop: a branch point of cycles (BP) at alpha = "
                          "0.1938125307"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("verification passed at the design point only: over the range the "
                          "law does its job between 0.2753014972 and 0.1938125307"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("verification passed:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Report: " + path + " ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("11 plots"), std::string::npos) << r.output;
  // A redirected stderr gets no progress bar.
  EXPECT_EQ(r.output.find('\r'), std::string::npos);

  const std::string html = ReadFile(path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // plotly.js inlined whole (no network), and named.
  EXPECT_NE(html.find(PlotlyLibrary().substr(0, 2000)), std::string::npos);
  EXPECT_GT(html.size(), PlotlyLibrary().size());
  EXPECT_NE(html.find("plotly.js " + std::string(PlotlyVersion())), std::string::npos);
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  const json plots = EmbeddedPlots(html);
  ASSERT_EQ(plots.size(), 11u);
  // One equilibrium branch (2 traces), one orbit branch (4), the Hopf point,
  // the orbit branch points: 8; open and closed loop together 16.
  EXPECT_EQ(PlotById(plots, "open-diagram")["traces"].size(), 8u);
  EXPECT_EQ(PlotById(plots, "design-diagram")["traces"].size(), 16u);
  EXPECT_EQ(PlotById(plots, "simulation-time")["traces"].size(), 4u);
  const json basin = PlotById(plots, "basin-map")["traces"];
  ASSERT_EQ(basin.size(), 1u);
  EXPECT_EQ(basin[0]["type"], "heatmap");
  EXPECT_EQ(basin[0]["z"].size(), 11u);
  // The Hopf point's hover shows its coefficients.
  const json marker = PlotById(plots, "open-diagram")["traces"][6];
  EXPECT_EQ(marker["text"][0], "HB1");
  EXPECT_NE(marker["hovertext"][0].get<std::string>().find("beta2 = -2.55483"), std::string::npos);
  const json closed_marker = PlotById(plots, "closed-diagram")["traces"][6];
  EXPECT_NE(closed_marker["hovertext"][0].get<std::string>().find("beta2 = -10.22"),
            std::string::npos);
}

TEST(ReportCommand, BadInputIsExitCodeTwoAndWritesNothing) {
  const auto dir = TempDir("bad");
  const std::string path = (dir / "r.html").string();
  auto r = RunBifctl("report hp115 --param alpha --from 0.05 --to 0.6 --input dCn --out " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--input needs a design goal"), std::string::npos) << r.output;
  r = RunBifctl("report hp115 --param alpha --from 0.05 --to 0.6 --basin phi=-1:1 --out " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = RunBifctl("report hp115 --param nope --from 0.05 --to 0.6 --out " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ReportCommand, HostileModelTextIsEscapedAndTheDefaultFileNameIsSafe) {
  const auto dir = TempDir("hostile");
  const std::string model = testing::WriteHostileModel(dir);
  const std::string command = "cd " + dir.string() + " && " + BIFCTL_BINARY + " report " + model +
                              " --param mu --from -0.5 --to 0.5 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  ASSERT_EQ(pclose(pipe), 0) << output;
  const auto path = dir / "_script_alert_1___script_-report.html";
  ASSERT_TRUE(std::filesystem::exists(path)) << output;
  const std::string html = ReadFile(path.string());
  for (const char* raw : {"<script>alert", "<img src=x", "<!-- <script", "<b>m</b>"})
    EXPECT_EQ(html.find(raw), std::string::npos) << raw;
  EXPECT_NE(
      html.find("<h1 id=\"report-title\">bifctl report: &lt;script&gt;alert(1)&lt;/script&gt;"),
      std::string::npos);
  EXPECT_NE(
      html.find("<p>&lt;/script&gt;&lt;script&gt;alert(2)&lt;/script&gt; &amp; &lt;img src=x"),
      std::string::npos);
  // The Hopf point of the normal form at mu = 0 with beta2 = -2.
  const json plots = EmbeddedPlots(html);
  const json marker = PlotById(plots, "open-diagram")["traces"][6];
  EXPECT_EQ(marker["text"][0], "HB1");
  EXPECT_NEAR(marker["x"][0].get<double>(), 0.0, 1e-10);
  EXPECT_NE(marker["hovertext"][0].get<std::string>().find("beta2 = -2<br>"), std::string::npos);
  // Units are plotly labels: escaped, so that plotly shows them as text.
  EXPECT_EQ(PlotById(plots, "open-diagram")["layout"]["yaxis"]["title"]["text"],
            "x [&lt;b&gt;m&lt;/b&gt;]");
}

TEST(ReportOption, AnalysisCommandsWriteTheirReport) {
  const auto dir = TempDir("option");
  struct Case {
    std::string arguments;
    std::vector<std::string> plot_ids;
  };
  const std::vector<Case> cases = {
      {"continue hp115 --param alpha --from 0.05 --to 0.6 --cycles",
       {"continue-diagram", "continue-eigenvalues", "continue-floquet"}},
      {"hopf hp115 --param alpha --from 0.05 --to 0.6", {"hopf-diagram", "hopf-eigenvalues"}},
      {"cycles hp115 --param alpha --from 0.05 --to 0.6",
       {"cycles-diagram", "cycles-eigenvalues", "cycles-floquet"}},
      {"simulate hp115 --set alpha=0.25 --x0 beta=0.05 --t 30",
       {"simulation-time", "simulation-phase"}},
      {"basin hp115 --set alpha=0.25 --grid phi=-0.5:0.5:5 --grid p=-1:1:5 --t 100", {"basin-map"}},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string path = (dir / ("r" + std::to_string(k) + ".html")).string();
    const auto r = RunBifctl(cases[k].arguments + " --report " + path);
    ASSERT_EQ(r.exit_code, 0) << cases[k].arguments << "\n" << r.output;
    EXPECT_NE(r.output.find("Report: " + path), std::string::npos) << r.output;
    const json plots = EmbeddedPlots(ReadFile(path));
    std::vector<std::string> ids;
    for (const auto& p : plots) ids.push_back(p["id"]);
    EXPECT_EQ(ids, cases[k].plot_ids) << cases[k].arguments;
  }
}

// `script` (util-linux, in every Debian) runs the command on a
// pseudo-terminal: there the bars show; --quiet or a redirected stderr
// silences them.
std::string OnTerminal(const std::string& arguments) {
  const std::string command =
      "script -qec \"" + std::string(BIFCTL_BINARY) + " " + arguments + " >/dev/null\" /dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  pclose(pipe);
  return output;
}

TEST(ProgressBars, OnATerminalUnlessQuiet) {
  if (std::system("command -v script >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no `script` (util-linux) to run bifctl on a pseudo-terminal";
  const auto dir = TempDir("progress");
  const std::string report =
      "report hp115 --param alpha --from 0.05 --to 0.6 --out " + (dir / "r.html").string();
  const std::string shown = OnTerminal(report);
  EXPECT_NE(shown.find("\rcontinuation ["), std::string::npos) << shown;
  EXPECT_NE(shown.find("\rorbits ["), std::string::npos) << shown;
  EXPECT_NE(shown.find("100% 1000/1000"), std::string::npos) << shown;
  EXPECT_EQ(OnTerminal(report + " --quiet"), "");
  const std::string cycles = "cycles hp115 --param alpha --from 0.05 --to 0.6";
  EXPECT_NE(OnTerminal(cycles).find("\rorbits ["), std::string::npos);
  EXPECT_EQ(OnTerminal(cycles + " --quiet"), "");
  const std::string branch = "continue hp115 --param alpha --from 0.05 --to 0.6";
  EXPECT_NE(OnTerminal(branch).find("\rcontinuation ["), std::string::npos);
  EXPECT_EQ(OnTerminal(branch + " --quiet"), "");
  // Redirected: nothing on stderr at all.
  const std::string redirected =
      "cd " + dir.string() + " && " + BIFCTL_BINARY + " " + report + " 2>stderr.txt >/dev/null";
  ASSERT_EQ(std::system(redirected.c_str()), 0);
  EXPECT_EQ(ReadFile((dir / "stderr.txt").string()), "");
}

}  // namespace
}  // namespace bifctl
