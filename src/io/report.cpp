#include "bifctl/io/report.hpp"

#include <fmt/format.h>

#include <cctype>

#include "bifctl/io/report_assets.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

constexpr std::string_view kStyle = R"css(
:root { --ink: #1d2330; --muted: #5b6472; --rule: #d9dde4; --accent: #1f5fa8; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif;
       color: var(--ink); background: #f6f7f9; }
header { background: #fff; border-bottom: 1px solid var(--rule); padding: 18px 32px 10px; }
header h1 { margin: 0 0 4px; font-size: 24px; }
header .subtitle { margin: 0 0 8px; color: var(--muted); font-family: ui-monospace, monospace;
                   font-size: 13px; white-space: pre-wrap; word-break: break-word; }
nav a { margin-right: 14px; color: var(--accent); text-decoration: none; font-size: 14px; }
main { padding: 8px 32px 40px; max-width: 1400px; }
section { background: #fff; border: 1px solid var(--rule); border-radius: 6px;
          margin: 18px 0; padding: 6px 20px 16px; }
section h2 { font-size: 19px; margin: 12px 0 8px; }
p { margin: 6px 0; max-width: 100ch; white-space: pre-wrap; }
pre { background: #f3f4f6; padding: 10px; overflow-x: auto; font-size: 12.5px; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13.5px; }
th, td { border-bottom: 1px solid var(--rule); padding: 3px 12px 3px 0; text-align: left;
         vertical-align: top; }
th { color: var(--muted); font-weight: 600; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 10px 0 14px; }
.plot { width: 100%; height: 460px; }
figcaption { color: var(--muted); font-size: 13px; margin-top: 2px; }
)css";

// Runs once every plot is drawn: marks the page for tools (and tests) that
// wait for it, and reports a failed plot on the console.
constexpr std::string_view kBootScript = R"js(
(function () {
  var data = JSON.parse(document.getElementById('bifctl-report-data').textContent);
  var config = { responsive: true, displaylogo: false };
  var drawn = data.plots.map(function (p) {
    return Plotly.newPlot(p.id, p.traces, p.layout, config);
  });
  Promise.all(drawn).then(function () {
    // Milliseconds from navigation start until every plot is drawn.
    document.documentElement.setAttribute('data-bifctl-render-ms',
                                          String(Math.round(performance.now())));
    document.documentElement.setAttribute('data-bifctl-rendered', String(drawn.length));
  }, function (error) {
    console.error('bifctl report: a plot failed: ' + error);
    document.documentElement.setAttribute('data-bifctl-rendered', 'error');
  });
})();
)js";

// Script text that cannot end its element early: "</script" (any case)
// becomes "<\/script" and "<!--" becomes "<\!--"; both mean the same inside
// JavaScript strings and regular expressions, the only places they occur.
std::string SafeInlineScript(std::string_view code) {
  std::string out;
  out.reserve(code.size() + 64);
  for (size_t i = 0; i < code.size(); ++i) {
    if (code[i] == '<' && i + 1 < code.size()) {
      if (code[i + 1] == '/' && i + 8 <= code.size()) {
        std::string word(code.substr(i + 2, 6));
        for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (word == "script") {
          out += "<\\/";
          ++i;
          continue;
        }
      }
      if (code.substr(i, 4) == "<!--") {
        out += "<\\!";
        ++i;
        continue;
      }
    }
    out += code[i];
  }
  return out;
}

bool LooksNumeric(const std::string& cell) {
  if (cell.empty()) return false;
  size_t digits = 0;
  for (char c : cell) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      ++digits;
    } else if (std::string_view("+-.eE").find(c) == std::string_view::npos) {
      return false;
    }
  }
  return digits > 0;
}

void RenderBlock(const ReportBlock& block, std::string* html) {
  if (const auto* p = std::get_if<ReportParagraph>(&block)) {
    *html += "<p>" + EscapeHtml(p->text) + "</p>\n";
  } else if (const auto* pre = std::get_if<ReportPreformatted>(&block)) {
    *html += "<pre>" + EscapeHtml(pre->text) + "</pre>\n";
  } else if (const auto* t = std::get_if<ReportTable>(&block)) {
    *html += "<table>\n<thead><tr>";
    for (const auto& h : t->header) *html += "<th>" + EscapeHtml(h) + "</th>";
    *html += "</tr></thead>\n<tbody>\n";
    for (const auto& row : t->rows) {
      *html += "<tr>";
      for (const auto& cell : row)
        *html +=
            (LooksNumeric(cell) ? "<td class=\"number\">" : "<td>") + EscapeHtml(cell) + "</td>";
      *html += "</tr>\n";
    }
    *html += "</tbody>\n</table>\n";
  } else if (const auto* plot = std::get_if<ReportPlot>(&block)) {
    *html += "<figure><div class=\"plot\" id=\"" + EscapeHtml(plot->id) + "\"></div>";
    if (!plot->caption.empty())
      *html += "<figcaption>" + EscapeHtml(plot->caption) + "</figcaption>";
    *html += "</figure>\n";
  }
}

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string JsonForScript(const json& value) {
  // '<', '>' and '&' can only occur inside JSON strings, where \u003c etc.
  // mean the same; U+2028/U+2029 (E2 80 A8/A9) are line terminators in
  // older JavaScript and are escaped for the same reason.
  const std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xE2' && i + 2 < text.size() && text[i + 1] == '\x80' &&
               (text[i + 2] == '\xA8' || text[i + 2] == '\xA9')) {
      out += text[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::vector<std::string> PlotIds(const ReportDocument& document) {
  std::vector<std::string> ids;
  for (const auto& section : document.sections)
    for (const auto& block : section.blocks)
      if (const auto* plot = std::get_if<ReportPlot>(&block)) ids.push_back(plot->id);
  return ids;
}

std::string RenderReportHtml(const ReportDocument& document) {
  std::string html;
  const std::string& library = PlotlyLibrary();
  html.reserve(library.size() + (1 << 20));
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"bifctl 0.1.0, plotly.js " +
          EscapeHtml(PlotlyVersion()) + "\">\n";
  html += "<title>" + EscapeHtml(document.title) + "</title>\n<style>";
  html += kStyle;
  html += "</style>\n<script>\n";
  html += SafeInlineScript(library);
  html += "\n</script>\n</head>\n<body>\n<header>\n";
  html += "<h1 id=\"report-title\">" + EscapeHtml(document.title) + "</h1>\n";
  if (!document.subtitle.empty())
    html += "<p class=\"subtitle\">" + EscapeHtml(document.subtitle) + "</p>\n";
  html += "<nav>";
  for (const auto& section : document.sections)
    html += "<a href=\"#" + EscapeHtml(section.id) + "\">" + EscapeHtml(section.heading) + "</a>";
  html += "</nav>\n</header>\n<main>\n";

  json plots = json::array();
  for (const auto& section : document.sections) {
    html += "<section id=\"" + EscapeHtml(section.id) + "\">\n<h2>" + EscapeHtml(section.heading) +
            "</h2>\n";
    for (const auto& block : section.blocks) {
      RenderBlock(block, &html);
      if (const auto* plot = std::get_if<ReportPlot>(&block))
        plots.push_back({{"id", plot->id}, {"traces", plot->traces}, {"layout", plot->layout}});
    }
    html += "</section>\n";
  }
  html += "</main>\n<script type=\"application/json\" id=\"bifctl-report-data\">";
  html += JsonForScript({{"plots", plots}});
  html += "</script>\n<script>";
  html += kBootScript;
  html += "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace bifctl
