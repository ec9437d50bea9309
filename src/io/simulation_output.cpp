#include "bifctl/io/simulation_output.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/io/json.hpp"

namespace bifctl {

using nlohmann::json;

namespace {

std::string Names(const std::vector<Symbol>& symbols) {
  std::string s;
  for (const auto& x : symbols) s += "," + x.name;
  return s;
}

std::string Row(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += fmt::format(",{}", v[i]);  // shortest exact
  return s;
}

}  // namespace

json ToJson(const ModelInfo& info, const SteadyState& s) {
  json j = {{"kind", ToString(s.kind)}, {"message", s.message}};
  j["window"] = {JsonNumber(s.window_begin), JsonNumber(s.window_end)};
  switch (s.kind) {
    case SteadyStateKind::kEquilibrium: {
      j["equilibrium"] = JsonByName(info.states, s.equilibrium);
      j["newton_converged"] = s.newton_converged;
      if (s.newton_converged) {
        j["stability"] = ToString(s.stability);
        json e = json::array();
        for (int k = 0; k < s.eigenvalues.size(); ++k)
          e.push_back({{"re", JsonNumber(s.eigenvalues[k].real())},
                       {"im", JsonNumber(s.eigenvalues[k].imag())}});
        j["eigenvalues"] = e;
      }
      break;
    }
    case SteadyStateKind::kPeriodic:
      j["period"] = JsonNumber(s.period);
      j["period_spread"] = JsonNumber(s.period_spread);
      j["orbit_mismatch"] = JsonNumber(s.orbit_mismatch);
      j["cycles"] = s.cycles;
      j["section_state"] = info.states[s.section_state].name;
      j["section_level"] = JsonNumber(s.section_level);
      j["section_time"] = JsonNumber(s.section_time);
      j["section_point"] = JsonByName(info.states, s.section_point);
      j["minimum"] = JsonByName(info.states, s.minimum);
      j["maximum"] = JsonByName(info.states, s.maximum);
      j["amplitude"] = JsonByName(info.states, s.amplitude);
      break;
    default:
      j["time"] = JsonNumber(s.time);
      break;
  }
  return j;
}

json ToJson(const ModelInfo& info, const SimulationResult& r, bool samples) {
  json j;
  j["termination"] = ToString(r.termination);
  j["message"] = r.message;
  j["t_final"] = JsonNumber(r.t_final);
  j["x_final"] = JsonByName(info.states, r.x_final);
  j["steady_state"] = ToJson(info, r.steady_state);
  j["stats"] = {{"accepted_steps", r.stats.accepted_steps},
                {"rejected_steps", r.stats.rejected_steps},
                {"rhs_evaluations", r.stats.rhs_evaluations},
                {"jacobian_evaluations", r.stats.jacobian_evaluations}};
  json events = json::array();
  for (const auto& e : r.events)
    events.push_back({{"name", e.name},
                      {"t", JsonNumber(e.t)},
                      {"state", JsonByName(info.states, e.x)},
                      {"stopped", e.stopped}});
  j["events"] = events;
  if (samples) {
    json columns = json::object();
    json t = json::array();
    for (double v : r.times) t.push_back(JsonNumber(v));
    columns["t"] = t;
    for (int i = 0; i < info.state_count(); ++i) {
      json c = json::array();
      for (Eigen::Index k = 0; k < r.states.rows(); ++k) c.push_back(JsonNumber(r.states(k, i)));
      columns[info.states[i].name] = c;
    }
    for (int i = 0; i < info.input_count(); ++i) {
      json c = json::array();
      for (Eigen::Index k = 0; k < r.inputs.rows(); ++k) c.push_back(JsonNumber(r.inputs(k, i)));
      columns[info.inputs[i].name] = c;
    }
    j["samples"] = columns;
  }
  return j;
}

json ToJson(const ModelInfo& info, const BasinResult& r) {
  json axes = json::array();
  for (const auto& a : r.axes)
    axes.push_back({{"state", a.name},
                    {"lower", a.lower},
                    {"upper", a.upper},
                    {"count", r.random ? json(nullptr) : json(a.count)}});
  json classes = json::array();
  for (const auto& c : r.classes)
    classes.push_back({{"label", c.label},
                       {"kind", ToString(c.kind)},
                       {"count", c.count},
                       {"fraction", c.fraction},
                       {"attractor", ToJson(info, c.representative)}});
  json boundary = json::array();
  for (const auto& b : r.boundary) {
    json p = {{r.axes[0].name, b.a}};
    if (r.axes.size() == 2) p[r.axes[1].name] = b.b;
    p["between"] = {r.classes[b.label_a].label, r.classes[b.label_b].label};
    boundary.push_back(p);
  }
  return {
      {"axes", axes},
      {"sampling", r.random ? "random" : "grid"},
      {"points", r.points.size()},
      {"classes", classes},
      {"boundary", boundary},
      {"stats",
       {{"accepted_steps", r.stats.accepted_steps}, {"rhs_evaluations", r.stats.rhs_evaluations}}}};
}

std::string SamplesToCsv(const SimulationProblem& problem, const SimulationResult& r) {
  const DrivenModel& model = *problem.model;
  const ModelInfo& info = model.base().info();
  const int n = info.state_count(), m = info.input_count();
  const bool outputs = model.has_outputs();
  std::string csv =
      "t" + Names(info.states) + Names(info.inputs) + (outputs ? Names(info.outputs) : "") + "\n";
  Eigen::VectorXd p(problem.start.p.size() + 1);
  p << problem.start.p, 0.0;
  std::vector<double> y(info.outputs.size());
  for (size_t k = 0; k < r.times.size(); ++k) {
    const Eigen::VectorXd x = r.states.row(k).transpose();
    const Eigen::VectorXd u = r.inputs.row(k).transpose();
    csv += fmt::format("{}", r.times[k]) + Row(x.data(), n) + Row(u.data(), m);
    if (outputs) {
      p[p.size() - 1] = r.times[k];
      // The inputs in effect are passed as constants to the base model.
      model.base().EvaluateOutputs(x.data(), p.data(), u.data(), y.data());
      csv += Row(y.data(), static_cast<int>(y.size()));
    }
    csv += "\n";
  }
  return csv;
}

std::string EventsToCsv(const ModelInfo& info, const SimulationResult& r) {
  std::string csv = "event,t" + Names(info.states) + "\n";
  for (const auto& e : r.events) {
    std::string name = e.name;
    if (name.find_first_of(",\"") != std::string::npos) {
      std::string quoted = "\"";
      for (char c : name) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
      name = quoted + "\"";
    }
    csv += name + fmt::format(",{}", e.t) + Row(e.x.data(), info.state_count()) + "\n";
  }
  return csv;
}

std::string FormatSteadyState(const ModelInfo& info, const SteadyState& s) {
  std::string text;
  switch (s.kind) {
    case SteadyStateKind::kEquilibrium: {
      text += fmt::format("  equilibrium ({})\n",
                          s.newton_converged ? ToString(s.stability) : "not refined by Newton");
      for (int i = 0; i < info.state_count(); ++i)
        text += fmt::format("    {:<12} {:.10g}\n", info.states[i].name, s.equilibrium[i]);
      break;
    }
    case SteadyStateKind::kPeriodic: {
      text += fmt::format(
          "  periodic orbit: period {:.10g} (mean of {} cycles, spread {:.2g}, mismatch "
          "{:.2g})\n",
          s.period, s.cycles, s.period_spread, s.orbit_mismatch);
      text += fmt::format("    {:<12} {:>16} {:>16} {:>16}\n", "state", "minimum", "maximum",
                          "amplitude");
      for (int i = 0; i < info.state_count(); ++i)
        text += fmt::format("    {:<12} {:>16.10g} {:>16.10g} {:>16.10g}\n", info.states[i].name,
                            s.minimum[i], s.maximum[i], s.amplitude[i]);
      break;
    }
    default:
      break;  // the message says it all
  }
  return text;
}

std::string FormatBasin(const ModelInfo& info, const BasinResult& r) {
  std::string text;
  std::string axes;
  for (const auto& a : r.axes)
    axes += fmt::format("{}{} in [{}, {}]{}", axes.empty() ? "" : " x ", a.name, a.lower, a.upper,
                        r.random ? "" : fmt::format(" ({} points)", a.count));
  text += fmt::format("Basin of {} over {}: {} {} initial conditions\n", info.name, axes,
                      r.points.size(), r.random ? "random" : "grid");
  text += fmt::format("  {:<14} {:<12} {:>9} {:>8}  {}\n", "class", "kind", "fraction", "count",
                      "where");
  for (const auto& c : r.classes) {
    std::string where;
    const SteadyState& s = c.representative;
    if (c.kind == SteadyStateKind::kEquilibrium) {
      for (int i = 0; i < info.state_count(); ++i)
        where += fmt::format("{}{}={:.6g}", i ? " " : "", info.states[i].name, s.equilibrium[i]);
      if (s.newton_converged) where += " (" + ToString(s.stability) + ")";
    } else if (c.kind == SteadyStateKind::kPeriodic) {
      where = fmt::format("period {:.6g}, amplitude", s.period);
      for (int i = 0; i < info.state_count(); ++i)
        where += fmt::format(" {}={:.4g}", info.states[i].name, s.amplitude[i]);
    } else {
      where = s.message;
    }
    text += fmt::format("  {:<14} {:<12} {:>9.4f} {:>8}  {}\n", c.label, ToString(c.kind),
                        c.fraction, c.count, where);
  }
  text += fmt::format(
      "  boundary: {} points between neighbouring initial conditions of different "
      "classes\n",
      r.boundary.size());
  return text;
}

}  // namespace bifctl
