#include "bifctl/io/twoparam_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/io/json.hpp"

namespace bifctl {

using nlohmann::json;

namespace {

std::string Cell(double v, int digits = 8) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string("-");
}

// The codimension-two point at each point index, if any.
const CodimTwoPoint* CodimTwoAt(const TwoParameterCurve& curve, int index) {
  for (const CodimTwoPoint& c : curve.codim2)
    if (c.index == index) return &c;
  return nullptr;
}

std::string Coefficients(const CodimTwoPoint& c) {
  std::string out;
  for (const auto& [name, value] : c.coefficients)
    out += fmt::format("{}{} = {}", out.empty() ? "" : ", ", name, Cell(value, 10));
  return out;
}

std::string CriticalityOf(const CurveSample& p) {
  if (p.hopf) return ToString(p.hopf->criticality());
  return p.kappa <= 0 ? "neutral saddle" : "-";
}

}  // namespace

std::string FormatTwoParameterCurve(const ModelInfo& info, const TwoParameterCurve& curve,
                                    const std::string& label, int every) {
  const int total = static_cast<int>(curve.points.size());
  if (every <= 0) every = std::max(1, total / 30);
  const bool hopf = curve.kind == CodimOneKind::kHopf;
  std::string out = fmt::format("{}: {} in ({}, {}) from {}; {} points{}\n", label,
                                hopf ? "Hopf points" : "folds", curve.first_name, curve.second_name,
                                curve.origin, total, curve.closed() ? "; a closed curve" : "");
  out += fmt::format("  {:>5} {:<4} {:>14} {:>14}", "index", "type", curve.first_name,
                     curve.second_name);
  if (hopf) {
    out += fmt::format(" {:>11} {:>12} {:>12} {:<14}", "omega", "beta2", "l1", "criticality");
  } else {
    out += fmt::format(" {:>12}", "l Q0(r,r)");
  }
  out += fmt::format(" {:>8}\n", "unstable");
  for (int i = 0; i < total; ++i) {
    const CurveSample& p = curve.points[i];
    const CodimTwoPoint* c = CodimTwoAt(curve, i);
    if (!c && i % every != 0 && i != total - 1) continue;
    out += fmt::format("  {:>5} {:<4} {:>14.10g} {:>14.10g}", i, c ? ToString(c->type) : "",
                       p.first, p.second);
    if (hopf) {
      const double omega = p.kappa > 0 ? std::sqrt(p.kappa) : std::nan("");
      out += fmt::format(" {:>11} {:>12} {:>12} {:<14}", Cell(omega, 7),
                         p.hopf ? Cell(p.hopf->beta2, 6) : "-", p.hopf ? Cell(p.hopf->l1, 6) : "-",
                         CriticalityOf(p));
    } else {
      out += fmt::format(" {:>12}", p.fold ? Cell(p.fold->l_q0_rr, 6) : "-");
    }
    out += fmt::format(" {:>8}\n", p.unstable_count);
  }
  if (curve.codim2.empty()) {
    out += "  no codimension-two points on this curve\n";
  } else {
    out += "  codimension-two points:\n";
    for (const CodimTwoPoint& c : curve.codim2) {
      const CurveSample& p = curve.points[c.index];
      out += fmt::format("    {:<3} {} = {:.10g}, {} = {:.10g}", ToString(c.type), curve.first_name,
                         p.first, curve.second_name, p.second);
      if (!c.coefficients.empty()) out += "  " + Coefficients(c);
      if (!c.located) out += "  (not located: " + c.note + ")";
      out += "\n";
    }
  }
  out += "  stretches:\n";
  for (const BoundaryStretch& s : Stretches(curve)) {
    out += fmt::format("    {:<15} {} {:.8g} .. {:.8g}, {} {:.8g} .. {:.8g} (points {} .. {})\n",
                       ToString(s.kind), curve.first_name, s.first_min, s.first_max,
                       curve.second_name, s.second_min, s.second_max, s.begin, s.end);
  }
  for (const std::string& note : curve.notes) out += "  note: " + note + "\n";
  for (size_t k = 0; k < curve.ends.size(); ++k) {
    out += fmt::format("  {}: {}\n",
                       curve.ends.size() == 1 ? "end" : (k == 0 ? "first end" : "second end"),
                       curve.ends[k].second);
  }
  (void)info;
  return out;
}

json ToJson(const BoundaryStretch& s, const TwoParameterCurve& curve) {
  return {{"kind", ToString(s.kind)},
          {"begin", s.begin},
          {"end", s.end},
          {curve.first_name, {JsonNumber(s.first_min), JsonNumber(s.first_max)}},
          {curve.second_name, {JsonNumber(s.second_min), JsonNumber(s.second_max)}}};
}

json ToJson(const ModelInfo& info, const TwoParameterCurve& curve, const std::string& label) {
  json points = json::array();
  for (const CurveSample& p : curve.points) {
    json j = {
        {curve.first_name, JsonNumber(p.first)},         {curve.second_name, JsonNumber(p.second)},
        {"state", JsonByName(info.states, p.point.x)},   {"arclength", JsonNumber(p.arclength)},
        {"eigenvalues", JsonComplexList(p.eigenvalues)}, {"unstable_count", p.unstable_count}};
    if (curve.kind == CodimOneKind::kHopf) {
      j["kappa"] = JsonNumber(p.kappa);
      if (p.kappa > 0) j["omega"] = JsonNumber(std::sqrt(p.kappa));
      if (p.hopf) {
        j["beta2"] = JsonNumber(p.hopf->beta2);
        j["l1"] = JsonNumber(p.hopf->l1);
        j["criticality"] = ToString(p.hopf->criticality());
        j["orbit_stability"] = ToString(p.hopf->orbit_stability());
        j["verdict"] = p.hopf->Verdict();
        if (p.hopf->predicts_orbits()) j["mu2"] = JsonNumber(p.hopf->mu2);
      }
    } else if (p.fold) {
      j["l_Q0_rr"] = JsonNumber(p.fold->l_q0_rr);
      j["l_f_mu"] = JsonNumber(p.fold->l_f_mu);
    }
    if (!p.note.empty()) j["note"] = p.note;
    points.push_back(std::move(j));
  }
  json codim2 = json::array();
  for (const CodimTwoPoint& c : curve.codim2) {
    json coefficients = json::object();
    for (const auto& [name, value] : c.coefficients) coefficients[name] = JsonNumber(value);
    json tests = json::array();
    for (double t : c.tests) tests.push_back(JsonNumber(t));
    const CurveSample& p = curve.points[c.index];
    json j = {{"type", ToString(c.type)},
              {"index", c.index},
              {curve.first_name, JsonNumber(p.first)},
              {curve.second_name, JsonNumber(p.second)},
              {"state", JsonByName(info.states, p.point.x)},
              {"located", c.located},
              {"coefficients", coefficients},
              {"test_functions", tests}};
    if (!c.note.empty()) j["note"] = c.note;
    codim2.push_back(std::move(j));
  }
  json stretches = json::array();
  for (const BoundaryStretch& s : Stretches(curve)) stretches.push_back(ToJson(s, curve));
  json ends = json::array();
  for (const auto& [termination, message] : curve.ends)
    ends.push_back({{"termination", ToString(termination)}, {"message", message}});
  return {{"label", label},
          {"kind", ToString(curve.kind)},
          {"parameters", {curve.first_name, curve.second_name}},
          {"origin", curve.origin},
          {"closed", curve.closed()},
          {"points", points},
          {"codim2_points", codim2},
          {"stretches", stretches},
          {"ends", ends},
          {"notes", curve.notes},
          {"conventions",
           {{"kappa", "omega^2 on a Hopf curve (negative: a neutral saddle, +-sqrt(-kappa))"},
            {"beta2", "as at one-parameter Hopf points, with respect to the first parameter"},
            {"test_functions", curve.kind == CodimOneKind::kHopf
                                   ? "BT: kappa, GH: l1, ZH, HH (docs/two-parameter.md)"
                                   : "BT: w.v, CP: w.B(v,v), ZH"}}}};
}

std::string TwoParameterCurvesToCsv(const ModelInfo& info,
                                    const std::vector<TwoParameterCurve>& curves,
                                    const std::vector<std::string>& labels) {
  if (curves.empty()) return "curve\n";
  std::string out =
      fmt::format("curve,kind,index,{},{}", curves.front().first_name, curves.front().second_name);
  for (const Symbol& s : info.states) out += "," + s.name;
  out += ",kappa,omega,beta2,l1,criticality,l_Q0_rr,unstable_count,codim2\n";
  for (size_t k = 0; k < curves.size(); ++k) {
    const TwoParameterCurve& c = curves[k];
    for (size_t i = 0; i < c.points.size(); ++i) {
      const CurveSample& p = c.points[i];
      out += fmt::format("{},{},{},{:.17g},{:.17g}", labels[k], ToString(c.kind), i, p.first,
                         p.second);
      for (int s = 0; s < p.point.x.size(); ++s) out += fmt::format(",{:.17g}", p.point.x[s]);
      const bool hopf = c.kind == CodimOneKind::kHopf;
      auto number = [](double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : ""; };
      out += "," + (hopf ? number(p.kappa) : "");
      out += "," + (hopf && p.kappa > 0 ? number(std::sqrt(p.kappa)) : "");
      out += "," + (p.hopf ? number(p.hopf->beta2) : "");
      out += "," + (p.hopf ? number(p.hopf->l1) : "");
      out += "," + (p.hopf ? ToString(p.hopf->criticality()) : "");
      out += "," + (p.fold ? number(p.fold->l_q0_rr) : "");
      const CodimTwoPoint* codim2 = CodimTwoAt(c, static_cast<int>(i));
      out += fmt::format(",{},{}\n", p.unstable_count, codim2 ? ToString(codim2->type) : "");
    }
  }
  return out;
}

}  // namespace bifctl
