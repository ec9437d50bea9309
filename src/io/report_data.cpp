#include "bifctl/io/report_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <map>

#include "bifctl/io/json.hpp"

namespace bifctl {
namespace {

using nlohmann::json;

// Colours per study (equilibria, orbits): the first study blue and red,
// the second green and purple, ...
constexpr const char* kEquilibriumColours[] = {"#1f5fa8", "#2a9d3c", "#8c564b", "#17becf"};
constexpr const char* kOrbitColours[] = {"#c62828", "#7b3fa0", "#e377c2", "#bcbd22"};
constexpr const char* kRunColours[] = {"#1f5fa8", "#c62828", "#2a9d3c", "#7b3fa0",
                                       "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};

const char* Pick(const char* const* colours, size_t count, size_t k) { return colours[k % count]; }

std::string Format(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "none"; }

std::string FormatComplexOrNone(std::complex<double> z) {
  if (z.imag() == 0.0) return Format(z.real());
  return fmt::format("{} {} {}i", Format(z.real()), z.imag() < 0 ? "-" : "+",
                     Format(std::abs(z.imag())));
}

// A plotly marker symbol per special-point type.
const char* MarkerSymbol(const std::string& type) {
  if (type == "HB") return "diamond";
  if (type == "LP") return "square";
  if (type == "BP") return "triangle-up";
  if (type == "LPC") return "square-open";
  if (type == "PD") return "star";
  if (type == "NS") return "hexagon";
  return "x";  // UZ
}

std::string WithPrefix(const std::string& prefix, const std::string& text) {
  return prefix.empty() ? text : prefix + ": " + text;
}

// The coefficients of a normal form (json.hpp's object) as "key = value"
// lines: mu_c first, the verdict last, vectors and conventions left out.
std::vector<std::string> NormalFormLines(const json& nf) {
  std::vector<std::string> lines;
  auto value_text = [](const json& v) -> std::string {
    if (v.is_number()) return Format(v.get<double>());
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_string()) return v.get<std::string>();
    if (v.is_object() && v.contains("re") && v.contains("im") && v["re"].is_number() &&
        v["im"].is_number())
      return FormatComplexOrNone({v["re"].get<double>(), v["im"].get<double>()});
    return "";
  };
  if (nf.contains("mu_c")) lines.push_back(fmt::format("mu_c = {}", value_text(nf["mu_c"])));
  for (const auto& [key, value] : nf.items()) {
    if (key == "mu_c" || key == "type" || key == "parameter" || key == "label" || key == "index" ||
        key == "branch" || key == "verdict" || key == "normalise_component" ||
        key == "orbit_side" || key == "normalise_requested" || key == "beta2_scale" ||
        key == "transversal" || key == "nearly_degenerate")
      continue;
    const std::string text = value_text(value);
    if (!text.empty()) lines.push_back(fmt::format("{} = {}", key, text));
  }
  if (nf.contains("verdict")) lines.push_back(value_text(nf["verdict"]));
  return lines;
}

std::string JoinHover(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += (out.empty() ? "" : "<br>") + EscapeHtml(line);
  return out;
}

// Splits a curve into the runs of segments of one kind, for a trace of
// that kind: indices of points, -1 where the line breaks. A segment is
// stable when neither end is unstable (neutral points sit at the
// bifurcations themselves).
std::vector<int> RunsOf(const std::vector<Stability>& stability, bool stable_trace) {
  std::vector<int> indices;
  bool in_run = false;
  for (size_t i = 1; i < stability.size(); ++i) {
    const bool stable =
        stability[i - 1] != Stability::kUnstable && stability[i] != Stability::kUnstable;
    if (stable == stable_trace) {
      if (!in_run) {
        if (!indices.empty()) indices.push_back(-1);
        indices.push_back(static_cast<int>(i - 1));
        in_run = true;
      }
      indices.push_back(static_cast<int>(i));
    } else {
      in_run = false;
    }
  }
  if (stability.size() == 1 && (stability[0] != Stability::kUnstable) == stable_trace)
    indices.push_back(0);
  return indices;
}

json Pick(const std::vector<int>& indices, const std::function<double(int)>& value) {
  json out = json::array();
  for (int i : indices) out.push_back(i < 0 ? json(nullptr) : JsonNumber(value(i)));
  return out;
}

// The choices of the vertical axis of a bifurcation diagram.
struct AxisChoice {
  std::string label;       // menu entry
  std::string title;       // axis title (escaped)
  int state = -1;          // -1: the norm
  std::string state_name;  // looked up by name in every study
};

std::optional<int> StateIn(const ModelInfo& info, const AxisChoice& c) {
  if (c.state < 0) return std::nullopt;
  return info.FindState(c.state_name);
}

double EquilibriumValue(const ModelInfo& info, const BranchPoint& p, const AxisChoice& c) {
  if (c.state < 0) return p.x.norm();
  const auto k = StateIn(info, c);
  return k ? p.x[*k] : NAN;
}

double OrbitValue(const ModelInfo& info, const CyclePoint& p, const AxisChoice& c, bool maximum) {
  if (c.state < 0) return maximum ? p.measures.l2_norm : NAN;
  const auto k = StateIn(info, c);
  if (!k) return NAN;
  return maximum ? p.measures.maximum[*k] : p.measures.minimum[*k];
}

json BaseLayout(const std::string& title, const std::string& x_title, const std::string& y_title) {
  return {{"title", {{"text", title}, {"x", 0.02}}},
          {"xaxis", {{"title", {{"text", x_title}}}, {"zeroline", false}}},
          {"yaxis", {{"title", {{"text", y_title}}}}},
          {"hovermode", "closest"},
          {"margin", {{"l", 70}, {"r", 30}, {"t", 60}, {"b", 60}}},
          {"legend", {{"orientation", "v"}}}};
}

std::string ParameterTitle(const ModelInfo& info, int parameter, const std::string& name) {
  if (parameter >= 0 && parameter < info.parameter_count())
    return AxisTitle(info.parameters[parameter]);
  return EscapeHtml(name);
}

std::vector<std::string> CyclePointLines(const ModelInfo& info, const CycleBranch& branch,
                                         int index) {
  const CyclePoint& p = branch.points[index];
  std::vector<std::string> lines = {
      fmt::format("{} = {}", branch.parameter_name, Format(p.parameter)),
      fmt::format("period = {}", Format(p.period())),
      fmt::format("L2 norm = {}", Format(p.measures.l2_norm))};
  for (int k = 0; k < info.state_count() && k < p.measures.maximum.size(); ++k)
    lines.push_back(
        fmt::format("amplitude of {} = {}", info.states[k].name, Format(p.Amplitude(k))));
  const Eigen::VectorXcd multipliers = p.multipliers.Nontrivial();
  for (int k = 0; k < multipliers.size(); ++k)
    lines.push_back(fmt::format("multiplier {} = {} (|mu| = {})", k + 1,
                                FormatComplexOrNone(multipliers[k]),
                                Format(std::abs(multipliers[k]))));
  return lines;
}

}  // namespace

std::string AxisTitle(const Symbol& symbol) {
  if (symbol.unit.empty() || symbol.unit == "1") return EscapeHtml(symbol.name);
  return EscapeHtml(fmt::format("{} [{}]", symbol.name, symbol.unit));
}

ReportSection ModelSection(const ModelInfo& info, const OperatingPoint& at) {
  ReportSection s;
  s.id = "model";
  s.heading = "Model " + info.name;
  if (!info.description.empty()) s.blocks.push_back(ReportParagraph{info.description});
  s.blocks.push_back(
      ReportParagraph{fmt::format("Source: {}. {} states, {} parameters, {} inputs.", info.source,
                                  info.state_count(), info.parameter_count(), info.input_count())});
  auto table = [](const std::vector<Symbol>& symbols, const Eigen::VectorXd& values,
                  const std::string& kind, const std::string& value_name) {
    ReportTable t;
    t.header = {kind, "unit", value_name, "description"};
    for (size_t i = 0; i < symbols.size(); ++i) {
      const double v = static_cast<Eigen::Index>(i) < values.size() ? values[i] : symbols[i].value;
      t.rows.push_back(
          {symbols[i].name, symbols[i].unit, fmt::format("{:.10g}", v), symbols[i].description});
    }
    return t;
  };
  s.blocks.push_back(table(info.states, at.x, "state", "initial guess"));
  s.blocks.push_back(table(info.parameters, at.p, "parameter", "value"));
  if (!info.inputs.empty()) s.blocks.push_back(table(info.inputs, at.u, "input", "value"));
  return s;
}

ReportPlot BifurcationDiagramPlot(const std::vector<BifurcationStudy>& studies,
                                  const std::string& id) {
  ReportPlot plot;
  plot.id = id;
  if (studies.empty()) return plot;
  const ModelInfo& info = studies.front().info;
  std::vector<AxisChoice> choices;
  for (int k = 0; k < info.state_count(); ++k)
    choices.push_back({info.states[k].name, AxisTitle(info.states[k]), k, info.states[k].name});
  choices.push_back({"norm", "|x| (equilibria), L2 norm (orbits)", -1, ""});
  const AxisChoice& shown = choices.front();

  // For every trace: how to compute its y values for a choice.
  std::vector<std::function<json(const AxisChoice&)>> y_of;
  std::string parameter_name;
  int parameter = -1;
  for (size_t s = 0; s < studies.size(); ++s) {
    const BifurcationStudy& study = studies[s];
    const char* eq_colour = Pick(kEquilibriumColours, std::size(kEquilibriumColours), s);
    const char* orbit_colour = Pick(kOrbitColours, std::size(kOrbitColours), s);
    for (size_t b = 0; b < study.branches.size(); ++b) {
      const Branch& branch = study.branches[b];
      if (parameter_name.empty()) {
        parameter_name = branch.parameter_name;
        parameter = branch.parameter;
      }
      std::vector<Stability> stability;
      for (const auto& p : branch.points) stability.push_back(p.stability);
      const std::string suffix = b == 0 ? "" : fmt::format(" (branch {})", b + 1);
      for (bool stable : {true, false}) {
        const std::vector<int> indices = RunsOf(stability, stable);
        auto y = [&study, &branch, indices](const AxisChoice& c) {
          return Pick(indices,
                      [&](int i) { return EquilibriumValue(study.info, branch.points[i], c); });
        };
        plot.traces.push_back(
            {{"type", "scatter"},
             {"mode", "lines"},
             {"name",
              EscapeHtml(WithPrefix(
                  study.name, (stable ? "stable equilibria" : "unstable equilibria") + suffix))},
             {"legendgroup", fmt::format("eq{}-{}", s, b)},
             {"x", Pick(indices, [&](int i) { return branch.points[i].parameter; })},
             {"y", y(shown)},
             {"connectgaps", false},
             {"line", {{"color", eq_colour}, {"width", 2.5}, {"dash", stable ? "solid" : "dash"}}},
             {"hovertemplate",
              EscapeHtml(branch.parameter_name) + " = %{x:.6g}<br>%{y:.6g}<extra>" +
                  EscapeHtml(WithPrefix(study.name, stable ? "stable" : "unstable")) +
                  "</extra>"}});
        y_of.push_back(y);
      }
    }
    for (size_t b = 0; b < study.cycles.size(); ++b) {
      const CycleBranch& cycles = study.cycles[b];
      std::vector<Stability> stability;
      for (const auto& p : cycles.points) stability.push_back(p.multipliers.stability);
      const std::string suffix = study.cycles.size() == 1 ? "" : fmt::format(" {}", b + 1);
      for (bool maximum : {true, false}) {
        for (bool stable : {true, false}) {
          const std::vector<int> indices = RunsOf(stability, stable);
          auto y = [&study, &cycles, indices, maximum](const AxisChoice& c) {
            return Pick(indices, [&](int i) {
              return OrbitValue(study.info, cycles.points[i], c, maximum);
            });
          };
          plot.traces.push_back(
              {{"type", "scatter"},
               {"mode", "lines"},
               {"name",
                EscapeHtml(WithPrefix(
                    study.name, fmt::format("{} orbits{} ({})", stable ? "stable" : "unstable",
                                            suffix, maximum ? "max" : "min")))},
               {"legendgroup", fmt::format("orbit{}-{}", s, b)},
               {"showlegend", maximum},
               {"x", Pick(indices, [&](int i) { return cycles.points[i].parameter; })},
               {"y", y(shown)},
               {"connectgaps", false},
               {"line",
                {{"color", orbit_colour}, {"width", 2}, {"dash", stable ? "solid" : "dash"}}},
               {"hovertemplate",
                EscapeHtml(cycles.parameter_name) + " = %{x:.6g}<br>%{y:.6g}<extra>" +
                    EscapeHtml(WithPrefix(
                        study.name, fmt::format("{} orbit ({})", stable ? "stable" : "unstable",
                                                maximum ? "max" : "min"))) +
                    "</extra>"}});
          y_of.push_back(y);
        }
      }
    }
    // Equilibrium special points with their normal-form coefficients.
    if (!study.normal_forms.empty()) {
      json x = json::array(), text = json::array(), hover = json::array(), symbols = json::array();
      std::vector<std::pair<int, int>> where;
      for (const json& nf : study.normal_forms) {
        const int b = nf.value("branch", 0), i = nf.value("index", 0);
        const Branch& branch = study.branches.at(b);
        where.emplace_back(b, i);
        const std::string label = nf.value("label", "");
        x.push_back(JsonNumber(branch.points.at(i).parameter));
        text.push_back(EscapeHtml(label));
        std::vector<std::string> lines = {WithPrefix(study.name, label)};
        for (auto& line : NormalFormLines(nf)) lines.push_back(std::move(line));
        hover.push_back(JoinHover(lines));
        symbols.push_back(MarkerSymbol(nf.value("type", "")));
      }
      auto y = [&study, where](const AxisChoice& c) {
        json out = json::array();
        for (const auto& [b, i] : where)
          out.push_back(JsonNumber(EquilibriumValue(study.info, study.branches[b].points[i], c)));
        return out;
      };
      plot.traces.push_back({{"type", "scatter"},
                             {"mode", "markers+text"},
                             {"name", EscapeHtml(WithPrefix(study.name, "bifurcation points"))},
                             {"x", x},
                             {"y", y(shown)},
                             {"text", text},
                             {"textposition", "top center"},
                             {"hovertext", hover},
                             {"hoverinfo", "text"},
                             {"marker",
                              {{"symbol", symbols},
                               {"size", 12},
                               {"color", "#111"},
                               {"line", {{"color", "#fff"}, {"width", 1}}}}}});
      y_of.push_back(y);
    }
    // Orbit special points (LPC, PD, NS, BP, UZ) with their multipliers.
    std::vector<std::pair<int, int>> orbit_points;
    for (size_t b = 0; b < study.cycles.size(); ++b)
      for (int i : study.cycles[b].special) orbit_points.emplace_back(static_cast<int>(b), i);
    if (!orbit_points.empty()) {
      json x = json::array(), text = json::array(), hover = json::array(), symbols = json::array();
      std::map<std::string, int> counts;
      for (const auto& [b, i] : orbit_points) {
        const CycleBranch& cycles = study.cycles[b];
        const std::string type = ToString(cycles.points[i].type);
        const std::string label = fmt::format("{}{}", type, ++counts[type]);
        x.push_back(JsonNumber(cycles.points[i].parameter));
        text.push_back(EscapeHtml(label));
        std::vector<std::string> lines = {WithPrefix(study.name, label)};
        for (auto& line : CyclePointLines(study.info, cycles, i)) lines.push_back(std::move(line));
        hover.push_back(JoinHover(lines));
        symbols.push_back(MarkerSymbol(type));
      }
      auto y = [&study, orbit_points](const AxisChoice& c) {
        json out = json::array();
        for (const auto& [b, i] : orbit_points)
          out.push_back(JsonNumber(OrbitValue(study.info, study.cycles[b].points[i], c, true)));
        return out;
      };
      plot.traces.push_back(
          {{"type", "scatter"},
           {"mode", "markers+text"},
           {"name", EscapeHtml(WithPrefix(study.name, "orbit bifurcations"))},
           {"x", x},
           {"y", y(shown)},
           {"text", text},
           {"textposition", "bottom center"},
           {"hovertext", hover},
           {"hoverinfo", "text"},
           {"marker", {{"symbol", symbols}, {"size", 11}, {"color", orbit_colour}}}});
      y_of.push_back(y);
    }
  }

  std::string title = "Bifurcation diagram";
  if (studies.size() > 1)
    title += ": " + EscapeHtml(studies[0].name) + " and " + EscapeHtml(studies[1].name);
  plot.layout = BaseLayout(title, ParameterTitle(info, parameter, parameter_name), shown.title);
  json buttons = json::array();
  for (const AxisChoice& c : choices) {
    json ys = json::array();
    for (const auto& y : y_of) ys.push_back(y(c));
    buttons.push_back({{"label", EscapeHtml(c.label)},
                       {"method", "update"},
                       {"args", json::array({{{"y", ys}}, {{"yaxis.title.text", c.title}}})}});
  }
  plot.layout["updatemenus"] = json::array({{{"buttons", buttons},
                                             {"direction", "down"},
                                             {"showactive", true},
                                             {"x", 1.0},
                                             {"xanchor", "right"},
                                             {"y", 1.12},
                                             {"yanchor", "top"}}});
  plot.layout["annotations"] = json::array({{{"text", "vertical axis:"},
                                             {"showarrow", false},
                                             {"xref", "paper"},
                                             {"yref", "paper"},
                                             {"x", 0.9},
                                             {"xanchor", "right"},
                                             {"y", 1.1},
                                             {"yanchor", "top"}}});
  plot.caption =
      "Solid: stable, dashed: unstable. Orbits are drawn by the maximum and minimum of the chosen "
      "state over the period. Hover over a marked point for its coefficients; the menu chooses "
      "the state or norm on the vertical axis.";
  return plot;
}

ReportTable SpecialPointTable(const BifurcationStudy& study) {
  ReportTable t;
  t.header = {"point", "parameter", "coefficients"};
  for (const json& nf : study.normal_forms) {
    const int b = nf.value("branch", 0), i = nf.value("index", 0);
    std::string coefficients;
    for (const auto& line : NormalFormLines(nf)) {
      if (line.rfind("mu_c =", 0) == 0) continue;
      coefficients += (coefficients.empty() ? "" : "; ") + line;
    }
    t.rows.push_back({WithPrefix(study.name, nf.value("label", "")),
                      fmt::format("{} = {:.10g}", study.branches.at(b).parameter_name,
                                  study.branches.at(b).points.at(i).parameter),
                      coefficients});
  }
  // Numbered per type over all orbit branches, as in the diagram.
  std::map<std::string, int> counts;
  for (const CycleBranch& cycles : study.cycles) {
    for (int i : cycles.special) {
      const CyclePoint& p = cycles.points[i];
      const std::string type = ToString(p.type);
      t.rows.push_back({WithPrefix(study.name, fmt::format("{}{} (orbits)", type, ++counts[type])),
                        fmt::format("{} = {:.10g}", cycles.parameter_name, p.parameter),
                        fmt::format("period = {}; L2 norm = {}", Format(p.period()),
                                    Format(p.measures.l2_norm))});
    }
  }
  return t;
}

ReportTable CycleBranchTable(const BifurcationStudy& study) {
  ReportTable t;
  t.header = {"orbits from", "points", "parameter range", "period range", "end"};
  for (const CycleBranch& c : study.cycles) {
    if (c.points.empty()) continue;
    double p_lo = INFINITY, p_hi = -INFINITY, t_lo = INFINITY, t_hi = -INFINITY;
    for (const auto& p : c.points) {
      p_lo = std::min(p_lo, p.parameter);
      p_hi = std::max(p_hi, p.parameter);
      t_lo = std::min(t_lo, p.period());
      t_hi = std::max(t_hi, p.period());
    }
    t.rows.push_back({WithPrefix(study.name, c.origin), fmt::format("{}", c.points.size()),
                      fmt::format("{:.6g} .. {:.6g}", p_lo, p_hi),
                      fmt::format("{:.6g} .. {:.6g}", t_lo, t_hi), c.message});
  }
  return t;
}

ReportPlot EigenvalueLocusPlot(const ModelInfo& info, const std::vector<Branch>& branches,
                               const std::string& id) {
  ReportPlot plot;
  plot.id = id;
  std::string parameter_name;
  int parameter = -1;
  json special_re = json::array(), special_im = json::array(), special_hover = json::array();
  for (size_t b = 0; b < branches.size(); ++b) {
    const Branch& branch = branches[b];
    parameter_name = branch.parameter_name;
    parameter = branch.parameter;
    json re = json::array(), im = json::array(), colour = json::array(), hover = json::array();
    for (const BranchPoint& p : branch.points) {
      for (int k = 0; k < p.eigenvalues.size(); ++k) {
        re.push_back(JsonNumber(p.eigenvalues[k].real()));
        im.push_back(JsonNumber(p.eigenvalues[k].imag()));
        colour.push_back(JsonNumber(p.parameter));
        hover.push_back(
            EscapeHtml(fmt::format("{} = {}<br>lambda = {}", branch.parameter_name,
                                   Format(p.parameter), FormatComplexOrNone(p.eigenvalues[k]))));
        if (p.type == PointType::kFold || p.type == PointType::kHopf ||
            p.type == PointType::kBranchPoint) {
          special_re.push_back(JsonNumber(p.eigenvalues[k].real()));
          special_im.push_back(JsonNumber(p.eigenvalues[k].imag()));
          special_hover.push_back(EscapeHtml(
              fmt::format("{} at {} = {}<br>lambda = {}", ToString(p.type), branch.parameter_name,
                          Format(p.parameter), FormatComplexOrNone(p.eigenvalues[k]))));
        }
      }
    }
    json marker = {
        {"size", 7}, {"color", colour}, {"colorscale", "Viridis"}, {"showscale", b == 0}};
    if (b == 0)
      marker["colorbar"] = {{"title", {{"text", ParameterTitle(info, parameter, parameter_name)}}}};
    plot.traces.push_back({{"type", "scatter"},
                           {"mode", "markers"},
                           {"name", b == 0 ? std::string("eigenvalues")
                                           : fmt::format("eigenvalues, branch {}", b + 1)},
                           {"x", re},
                           {"y", im},
                           {"hovertext", hover},
                           {"hoverinfo", "text"},
                           {"marker", marker}});
  }
  if (!special_re.empty()) {
    plot.traces.push_back({{"type", "scatter"},
                           {"mode", "markers"},
                           {"name", "at bifurcation points"},
                           {"x", special_re},
                           {"y", special_im},
                           {"hovertext", special_hover},
                           {"hoverinfo", "text"},
                           {"marker",
                            {{"size", 14},
                             {"symbol", "circle-open"},
                             {"color", "#c62828"},
                             {"line", {{"width", 2}}}}}});
  }
  plot.layout =
      BaseLayout("Eigenvalues along the branch", "Re(lambda) [1/time]", "Im(lambda) [1/time]");
  plot.layout["shapes"] =
      json::array({{{"type", "line"},
                    {"xref", "x"},
                    {"yref", "paper"},
                    {"x0", 0},
                    {"x1", 0},
                    {"y0", 0},
                    {"y1", 1},
                    {"line", {{"color", "#888"}, {"width", 1}, {"dash", "dot"}}}}});
  plot.layout["legend"] = {{"orientation", "h"}, {"y", -0.15}};
  plot.caption = fmt::format(
      "Every eigenvalue of the Jacobian at every point of the branch, coloured by {}; the "
      "dotted line is the imaginary axis, circled eigenvalues belong to bifurcation points.",
      parameter_name);
  return plot;
}

ReportPlot FloquetPlot(const ModelInfo& info, const std::vector<CycleBranch>& cycles,
                       const std::string& id) {
  ReportPlot plot;
  plot.id = id;
  json cx = json::array(), cy = json::array();
  for (int k = 0; k <= 360; k += 3) {
    cx.push_back(std::cos(k * M_PI / 180));
    cy.push_back(std::sin(k * M_PI / 180));
  }
  plot.traces.push_back({{"type", "scatter"},
                         {"mode", "lines"},
                         {"name", "unit circle"},
                         {"x", cx},
                         {"y", cy},
                         {"hoverinfo", "skip"},
                         {"line", {{"color", "#888"}, {"width", 1}}}});
  std::string parameter_name;
  int parameter = -1;
  for (size_t b = 0; b < cycles.size(); ++b) {
    const CycleBranch& c = cycles[b];
    parameter_name = c.parameter_name;
    parameter = c.parameter;
    json re = json::array(), im = json::array(), colour = json::array(), hover = json::array();
    for (const CyclePoint& p : c.points) {
      const Eigen::VectorXcd m = p.multipliers.Nontrivial();
      for (int k = 0; k < m.size(); ++k) {
        // Infinite multipliers (a singular pencil) are stored as 1e300.
        if (!std::isfinite(std::abs(m[k])) || std::abs(m[k]) > 1e6) continue;
        re.push_back(m[k].real());
        im.push_back(m[k].imag());
        colour.push_back(JsonNumber(p.parameter));
        hover.push_back(EscapeHtml(fmt::format(
            "{} = {}, period {}<br>mu = {} (|mu| = {})", c.parameter_name, Format(p.parameter),
            Format(p.period()), FormatComplexOrNone(m[k]), Format(std::abs(m[k])))));
      }
    }
    json marker = {
        {"size", 7}, {"color", colour}, {"colorscale", "Cividis"}, {"showscale", b == 0}};
    if (b == 0)
      marker["colorbar"] = {{"title", {{"text", ParameterTitle(info, parameter, parameter_name)}}}};
    plot.traces.push_back(
        {{"type", "scatter"},
         {"mode", "markers"},
         {"name", cycles.size() == 1 ? std::string("multipliers")
                                     : fmt::format("multipliers, branch {}", b + 1)},
         {"x", re},
         {"y", im},
         {"hovertext", hover},
         {"hoverinfo", "text"},
         {"marker", marker}});
  }
  plot.layout = BaseLayout("Floquet multipliers of the periodic orbits", "Re(mu)", "Im(mu)");
  plot.layout["yaxis"]["scaleanchor"] = "x";
  plot.layout["legend"] = {{"orientation", "h"}, {"y", -0.15}};
  plot.caption = fmt::format(
      "The nontrivial Floquet multipliers of every orbit on the branch (the trivial multiplier 1 "
      "left out), coloured by {}: an orbit is stable when all lie inside the unit circle.",
      parameter_name);
  return plot;
}

ReportPlot TimeHistoryPlot(const ModelInfo& info, const SimulationResult& run,
                           const std::string& id, const std::string& title) {
  ReportPlot plot;
  plot.id = id;
  for (int k = 0; k < info.state_count() && k < run.states.cols(); ++k) {
    json y = json::array();
    for (Eigen::Index r = 0; r < run.states.rows(); ++r) y.push_back(JsonNumber(run.states(r, k)));
    plot.traces.push_back(
        {{"type", "scatter"},
         {"mode", "lines"},
         {"name", AxisTitle(info.states[k])},
         {"x", run.times},
         {"y", y},
         {"line", {{"color", Pick(kRunColours, std::size(kRunColours), k)}, {"width", 1.5}}}});
  }
  plot.layout = BaseLayout(EscapeHtml(title), "time t", "state");
  plot.caption = "Every state over time; click a legend entry to hide or show it. Steady state: " +
                 run.steady_state.message + ".";
  return plot;
}

std::pair<int, int> MostActiveStates(const SimulationResult& run) {
  const int n = static_cast<int>(run.states.cols());
  if (n < 2 || run.states.rows() == 0) return {0, n > 1 ? 1 : 0};
  std::vector<double> range(n);
  for (int k = 0; k < n; ++k)
    range[k] = run.states.col(k).maxCoeff() - run.states.col(k).minCoeff();
  std::vector<int> order(n);
  for (int k = 0; k < n; ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return range[a] > range[b]; });
  return {std::min(order[0], order[1]), std::max(order[0], order[1])};
}

ReportPlot PhasePortraitPlot(const ModelInfo& info, const SimulationResult& run, int a, int b,
                             const std::string& id, const std::string& title) {
  ReportPlot plot;
  plot.id = id;
  json x = json::array(), y = json::array();
  for (Eigen::Index r = 0; r < run.states.rows(); ++r) {
    x.push_back(JsonNumber(run.states(r, a)));
    y.push_back(JsonNumber(run.states(r, b)));
  }
  const Eigen::Index last = run.states.rows() - 1;
  plot.traces.push_back({{"type", "scatter"},
                         {"mode", "lines"},
                         {"name", "trajectory"},
                         {"x", x},
                         {"y", y},
                         {"line", {{"color", "#1f5fa8"}, {"width", 1.2}}}});
  if (last >= 0) {
    plot.traces.push_back({{"type", "scatter"},
                           {"mode", "markers"},
                           {"name", fmt::format("start (t = {})", Format(run.times.front()))},
                           {"x", json::array({JsonNumber(run.states(0, a))})},
                           {"y", json::array({JsonNumber(run.states(0, b))})},
                           {"marker", {{"size", 10}, {"color", "#2a9d3c"}, {"symbol", "circle"}}}});
    plot.traces.push_back({{"type", "scatter"},
                           {"mode", "markers"},
                           {"name", fmt::format("end (t = {})", Format(run.times.back()))},
                           {"x", json::array({JsonNumber(run.states(last, a))})},
                           {"y", json::array({JsonNumber(run.states(last, b))})},
                           {"marker", {{"size", 10}, {"color", "#c62828"}, {"symbol", "x"}}}});
  }
  plot.layout = BaseLayout(EscapeHtml(title), AxisTitle(info.states[a]), AxisTitle(info.states[b]));
  plot.caption = fmt::format("Phase portrait in ({}, {}), the two states that vary most.",
                             info.states[a].name, info.states[b].name);
  return plot;
}

ReportPlot BasinPlot(const ModelInfo& info, const BasinResult& basin, const std::string& id,
                     const std::string& title) {
  ReportPlot plot;
  plot.id = id;
  const int classes = static_cast<int>(basin.classes.size());
  // A discrete colour scale: class k takes the band [k, k + 1) / classes.
  json scale = json::array();
  json tickvals = json::array(), ticktext = json::array();
  for (int k = 0; k < classes; ++k) {
    const char* colour = Pick(kRunColours, std::size(kRunColours), k);
    const double lo = static_cast<double>(k) / classes, hi = static_cast<double>(k + 1) / classes;
    scale.push_back(json::array({lo, colour}));
    scale.push_back(json::array({hi, colour}));
    tickvals.push_back(k);
    const BasinClass& c = basin.classes[k];
    ticktext.push_back(
        EscapeHtml(fmt::format("{} ({}, {:.0f}%)", c.label, ToString(c.kind), 100 * c.fraction)));
  }
  if (classes == 0) scale = json::array({json::array({0, "#888"}), json::array({1, "#888"})});
  json colorbar = {
      {"tickvals", tickvals}, {"ticktext", ticktext}, {"title", {{"text", "ends at"}}}};
  const BasinAxis& a = basin.axes.at(0);
  const Symbol& sa = info.states.at(a.state);
  std::string y_title = "class";
  if (basin.axes.size() == 2 && !basin.random) {
    const BasinAxis& b = basin.axes[1];
    json xs = json::array(), ys = json::array(), z = json::array(), text = json::array();
    for (int i = 0; i < a.count; ++i) xs.push_back(a.Value(i));
    for (int j = 0; j < b.count; ++j) {
      ys.push_back(b.Value(j));
      json row = json::array(), row_text = json::array();
      for (int i = 0; i < a.count; ++i) {
        const BasinPoint& p = basin.points.at(static_cast<size_t>(j) * a.count + i);
        row.push_back(p.label);
        row_text.push_back(p.label >= 0 ? EscapeHtml(basin.classes[p.label].label) : "");
      }
      z.push_back(row);
      text.push_back(row_text);
    }
    plot.traces.push_back({{"type", "heatmap"},
                           {"name", "basin"},
                           {"x", xs},
                           {"y", ys},
                           {"z", z},
                           {"text", text},
                           {"zmin", -0.5},
                           {"zmax", classes - 0.5},
                           {"colorscale", scale},
                           {"colorbar", colorbar},
                           {"hovertemplate", "%{x:.4g}, %{y:.4g}: %{text}<extra></extra>"}});
    y_title = AxisTitle(info.states.at(b.state));
  } else {
    json xs = json::array(), ys = json::array(), colour = json::array(), text = json::array();
    for (const BasinPoint& p : basin.points) {
      xs.push_back(p.a);
      ys.push_back(basin.axes.size() == 2 ? p.b : static_cast<double>(p.label));
      colour.push_back(p.label);
      text.push_back(p.label >= 0 ? EscapeHtml(basin.classes[p.label].label) : "");
    }
    plot.traces.push_back({{"type", "scatter"},
                           {"mode", "markers"},
                           {"name", "basin"},
                           {"x", xs},
                           {"y", ys},
                           {"text", text},
                           {"hovertemplate", "%{x:.4g}, %{y:.4g}: %{text}<extra></extra>"},
                           {"marker",
                            {{"color", colour},
                             {"cmin", -0.5},
                             {"cmax", classes - 0.5},
                             {"colorscale", scale},
                             {"colorbar", colorbar},
                             {"size", 6}}}});
    if (basin.axes.size() == 2) y_title = AxisTitle(info.states.at(basin.axes[1].state));
  }
  plot.layout = BaseLayout(EscapeHtml(title), AxisTitle(sa), y_title);
  std::string caption = "Where each initial condition ends up:";
  for (const BasinClass& c : basin.classes)
    caption +=
        fmt::format(" {} = {} ({:.1f}%);", c.label, c.representative.message, 100 * c.fraction);
  plot.caption = caption;
  return plot;
}

ReportPlot ComparisonTimePlot(const std::vector<std::string>& names,
                              const std::vector<const SimulationResult*>& runs,
                              const std::vector<int>& state, const std::string& axis_title,
                              const std::string& id, const std::string& title) {
  ReportPlot plot;
  plot.id = id;
  for (size_t r = 0; r < runs.size(); ++r) {
    const SimulationResult& run = *runs[r];
    json y = json::array();
    for (Eigen::Index k = 0; k < run.states.rows(); ++k)
      y.push_back(JsonNumber(run.states(k, state[r])));
    plot.traces.push_back(
        {{"type", "scatter"},
         {"mode", "lines"},
         {"name", EscapeHtml(names[r])},
         {"x", run.times},
         {"y", y},
         {"line", {{"color", Pick(kRunColours, std::size(kRunColours), r)}, {"width", 1.5}}}});
  }
  plot.layout = BaseLayout(EscapeHtml(title), "time t", axis_title);
  return plot;
}

std::vector<ReportSection> StudySections(const BifurcationStudy& study, const std::string& prefix,
                                         const std::string& heading_suffix) {
  std::vector<ReportSection> sections;
  if (study.branches.empty() && study.cycles.empty()) return sections;
  ReportSection diagram{prefix + "-bifurcations", "Bifurcation diagram" + heading_suffix, {}};
  diagram.blocks.push_back(BifurcationDiagramPlot({study}, prefix + "-diagram"));
  for (const Branch& b : study.branches)
    diagram.blocks.push_back(ReportParagraph{
        fmt::format("Equilibrium branch in {}: {} points, {} special point(s); {}.",
                    b.parameter_name, b.points.size(), b.special.size(), b.message)});
  const ReportTable special = SpecialPointTable(study);
  if (!special.rows.empty()) diagram.blocks.push_back(special);
  sections.push_back(std::move(diagram));
  if (!study.branches.empty()) {
    ReportSection eigen{prefix + "-spectrum", "Eigenvalues" + heading_suffix, {}};
    eigen.blocks.push_back(
        EigenvalueLocusPlot(study.info, study.branches, prefix + "-eigenvalues"));
    sections.push_back(std::move(eigen));
  }
  if (!study.cycles.empty()) {
    ReportSection orbits{prefix + "-orbits", "Periodic orbits" + heading_suffix, {}};
    orbits.blocks.push_back(CycleBranchTable(study));
    orbits.blocks.push_back(FloquetPlot(study.info, study.cycles, prefix + "-floquet"));
    sections.push_back(std::move(orbits));
  }
  return sections;
}

ReportSection SimulationSection(const ModelInfo& info, const SimulationResult& run,
                                const std::string& prefix, const std::string& heading,
                                const std::string& description) {
  ReportSection s{prefix, heading, {}};
  if (!description.empty()) s.blocks.push_back(ReportParagraph{description});
  s.blocks.push_back(ReportParagraph{run.message + ". Steady state: " + run.steady_state.message});
  s.blocks.push_back(TimeHistoryPlot(info, run, prefix + "-time", "Time history"));
  if (info.state_count() >= 2) {
    const auto [a, b] = MostActiveStates(run);
    s.blocks.push_back(PhasePortraitPlot(info, run, a, b, prefix + "-phase", "Phase portrait"));
  }
  return s;
}

ReportSection BasinSection(const ModelInfo& info, const BasinResult& basin,
                           const std::string& prefix, const std::string& description) {
  ReportSection s{prefix, "Basin of attraction", {}};
  if (!description.empty()) s.blocks.push_back(ReportParagraph{description});
  s.blocks.push_back(
      BasinPlot(info, basin, prefix + "-map", "Where the initial conditions end up"));
  ReportTable t;
  t.header = {"class", "kind", "share", "attractor"};
  for (const BasinClass& c : basin.classes)
    t.rows.push_back({c.label, ToString(c.kind), fmt::format("{:.1f}%", 100 * c.fraction),
                      c.representative.message});
  s.blocks.push_back(t);
  return s;
}

}  // namespace bifctl
