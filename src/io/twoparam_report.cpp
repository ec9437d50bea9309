#include "bifctl/io/twoparam_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/twoparam/boundary_map.hpp"

namespace bifctl {

using nlohmann::json;

namespace {

struct Style {
  const char* colour;
  const char* dash;
  double width;
  const char* words;
};

Style StyleOf(BoundaryKind kind) {
  switch (kind) {
    case BoundaryKind::kSafe:
      return {"#1a9850", "solid", 3.0, "Hopf, safe (supercritical)"};
    case BoundaryKind::kDangerous:
      return {"#d73027", "dash", 3.0, "Hopf, dangerous (subcritical)"};
    case BoundaryKind::kDegenerate:
      return {"#fdae61", "dot", 3.0, "Hopf, degenerate"};
    case BoundaryKind::kFold:
      return {"#2c7bb6", "solid", 2.5, "fold"};
    case BoundaryKind::kNotBoundary:
      return {"#999999", "solid", 1.2, "no stability boundary"};
    case BoundaryKind::kNeutralSaddle:
      return {"#bbbbbb", "dot", 1.2, "neutral saddle"};
  }
  return {"#000000", "solid", 1.0, ""};
}

std::string Prefixed(const std::string& prefix, const std::string& text) {
  return prefix.empty() ? text : prefix + ": " + text;
}

}  // namespace

ReportPlot TwoParameterDiagramPlot(const std::vector<TwoParameterPicture>& pictures,
                                   const std::string& id) {
  ReportPlot plot;
  plot.id = id;
  std::string first, second;
  for (const TwoParameterPicture& picture : pictures) {
    json codim_x = json::array(), codim_y = json::array(), codim_text = json::array();
    int curve_number = 0;
    for (const TwoParameterCurve& curve : picture.curves) {
      ++curve_number;
      first = curve.first_name;
      second = curve.second_name;
      for (const BoundaryStretch& s : Stretches(curve)) {
        const Style style = StyleOf(s.kind);
        json x = json::array(), y = json::array();
        for (int i = s.begin; i <= s.end; ++i) {
          x.push_back(curve.points[i].first);
          y.push_back(curve.points[i].second);
        }
        plot.traces.push_back(
            {{"type", "scatter"},
             {"mode", "lines"},
             {"name",
              EscapeHtml(Prefixed(picture.name, fmt::format("{} curve {}: {}", ToString(curve.kind),
                                                            curve_number, style.words)))},
             {"x", x},
             {"y", y},
             {"line", {{"color", style.colour}, {"width", style.width}, {"dash", style.dash}}},
             {"hovertemplate", EscapeHtml(curve.first_name) + " = %{x:.6g}<br>" +
                                   EscapeHtml(curve.second_name) + " = %{y:.6g}<extra>" +
                                   EscapeHtml(style.words) + "</extra>"}});
      }
      for (const CodimTwoPoint& c : curve.codim2) {
        const CurveSample& p = curve.points[c.index];
        codim_x.push_back(p.first);
        codim_y.push_back(p.second);
        std::string text =
            fmt::format("{} on {} curve {}<br>{} = {:.10g}<br>{} = {:.10g}", ToString(c.type),
                        ToString(curve.kind), curve_number, EscapeHtml(curve.first_name), p.first,
                        EscapeHtml(curve.second_name), p.second);
        for (const auto& [name, value] : c.coefficients)
          text += fmt::format("<br>{} = {:.8g}", EscapeHtml(name), value);
        if (!c.located) text += "<br>not located";
        codim_text.push_back(text);
      }
    }
    for (const CycleCurve& curve : picture.cycle_curves) {
      const bool fold = curve.kind == CycleBifurcationKind::kFold;
      const bool doubling = curve.kind == CycleBifurcationKind::kPeriodDoubling;
      const char* colour = fold ? "#7b3294" : doubling ? "#a6611a" : "#018571";
      const std::string words = fold       ? "folds of cycles (LPC)"
                                : doubling ? "period doublings (PD)"
                                           : "Neimark-Sacker (NS)";
      json x = json::array(), y = json::array();
      for (const CycleCurvePoint& p : curve.points) {
        x.push_back(p.first);
        y.push_back(p.second);
      }
      first = curve.first_name;
      second = curve.second_name;
      plot.traces.push_back(
          {{"type", "scatter"},
           {"mode", "lines"},
           {"name", EscapeHtml(Prefixed(picture.name, words))},
           {"x", x},
           {"y", y},
           {"line", {{"color", colour}, {"width", 2.5}, {"dash", "dashdot"}}},
           {"hovertemplate", EscapeHtml(curve.first_name) + " = %{x:.6g}<br>" +
                                 EscapeHtml(curve.second_name) + " = %{y:.6g}<extra>" +
                                 EscapeHtml(words) + "</extra>"}});
      for (const CycleCodimTwoPoint& c : curve.codim2) {
        const CycleCurvePoint& p = curve.points[c.index];
        codim_x.push_back(p.first);
        codim_y.push_back(p.second);
        codim_text.push_back(fmt::format("{} on the {} curve<br>{} = {:.10g}<br>{} = {:.10g}",
                                         ToString(c.type), ToString(curve.kind),
                                         EscapeHtml(curve.first_name), p.first,
                                         EscapeHtml(curve.second_name), p.second));
      }
    }
    if (!codim_x.empty()) {
      plot.traces.push_back(
          {{"type", "scatter"},
           {"mode", "markers"},
           {"name", EscapeHtml(Prefixed(picture.name, "codimension-two points"))},
           {"x", codim_x},
           {"y", codim_y},
           {"text", codim_text},
           {"marker", {{"size", 10}, {"color", "#000000"}, {"symbol", "diamond"}}},
           {"hovertemplate", "%{text}<extra></extra>"}});
    }
  }
  plot.layout = {{"xaxis", {{"title", {{"text", EscapeHtml(first)}}}}},
                 {"yaxis", {{"title", {{"text", EscapeHtml(second)}}}}},
                 {"hovermode", "closest"},
                 {"legend", {{"orientation", "h"}}}};
  plot.caption =
      "Curves of Hopf points and folds in the plane of the two parameters: where the equilibrium "
      "loses stability through a supercritical Hopf point (small stable orbits: safe, solid "
      "green), a subcritical one (dangerous, dashed red) or a fold (blue); grey stretches are no "
      "stability boundary (other eigenvalues are unstable there) or neutral saddles. Dash-dotted "
      "lines, where drawn, are curves of cycle bifurcations: folds of cycles (purple; with a "
      "dangerous Hopf stretch they bound the region where a large orbit coexists with the "
      "stable equilibrium), period doublings (brown), Neimark-Sacker points (teal). Diamonds "
      "mark the codimension-two points; hover for their coefficients.";
  return plot;
}

ReportTable CodimTwoTable(const TwoParameterPicture& picture) {
  ReportTable t;
  if (picture.curves.empty()) return t;
  t.header = {"curve", "type", picture.curves.front().first_name,
              picture.curves.front().second_name, "coefficients"};
  int curve_number = 0;
  for (const TwoParameterCurve& curve : picture.curves) {
    ++curve_number;
    for (const CodimTwoPoint& c : curve.codim2) {
      const CurveSample& p = curve.points[c.index];
      std::string coefficients;
      for (const auto& [name, value] : c.coefficients)
        coefficients += fmt::format("{}{} = {:.8g}", coefficients.empty() ? "" : ", ", name, value);
      if (!c.located)
        coefficients += (coefficients.empty() ? "" : "; ") + std::string("not located");
      t.rows.push_back({fmt::format("{} curve {}", ToString(curve.kind), curve_number),
                        ToString(c.type), fmt::format("{:.10g}", p.first),
                        fmt::format("{:.10g}", p.second), coefficients});
    }
  }
  return t;
}

}  // namespace bifctl
