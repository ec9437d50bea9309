// Self-contained HTML reports: headings, text, tables and interactive
// plots (plotly.js, compiled in: report_assets.hpp), in one file that opens
// offline in any browser.
//
// Everything that can come from a model file (names, descriptions, units)
// is treated as text: it is HTML-escaped in the page, and the plot
// specifications travel as JSON inside a <script type="application/json">
// element with '<', '>', '&', U+2028 and U+2029 written as \uXXXX escapes,
// so no string can end the element or be read as markup. Plot labels are
// HTML-escaped too, because plotly.js interprets a subset of HTML in them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace bifctl {

// Text with &, <, >, " and ' replaced by entities.
std::string EscapeHtml(std::string_view text);

// `value` serialised for a <script> element: valid JSON in which '<', '>',
// '&', U+2028 and U+2029 appear only as \u escapes.
std::string JsonForScript(const nlohmann::json& value);

// One interactive chart: plotly traces and layout (plotly.js JSON schema).
// Strings inside are plotly labels: build them with EscapeHtml.
struct ReportPlot {
  std::string id;  // unique DOM id, e.g. "bifurcation"
  nlohmann::json traces = nlohmann::json::array();
  nlohmann::json layout = nlohmann::json::object();
  std::string caption;  // plain text under the chart
};

struct ReportParagraph {
  std::string text;  // plain text
};

struct ReportPreformatted {
  std::string text;  // plain text shown in a monospaced block (command output)
};

struct ReportTable {
  std::vector<std::string> header;             // plain text
  std::vector<std::vector<std::string>> rows;  // plain text cells
};

using ReportBlock = std::variant<ReportParagraph, ReportPreformatted, ReportTable, ReportPlot>;

struct ReportSection {
  std::string id;       // DOM id of the section
  std::string heading;  // plain text
  std::vector<ReportBlock> blocks;
};

struct ReportDocument {
  std::string title;     // plain text (the model's name may be in it)
  std::string subtitle;  // plain text: the command that made it
  std::vector<ReportSection> sections;
};

// The ids of every plot, in page order.
std::vector<std::string> PlotIds(const ReportDocument& document);

// The complete HTML page with plotly.js inlined.
std::string RenderReportHtml(const ReportDocument& document);

}  // namespace bifctl
