#include "bifctl/io/cycle_curve_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/io/cycle_json.hpp"
#include "bifctl/io/cycle_text.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"

namespace bifctl {

using nlohmann::json;

namespace {

const CycleCodimTwoPoint* CodimTwoAt(const CycleCurve& curve, int index) {
  for (const CycleCodimTwoPoint& c : curve.codim2)
    if (c.index == index) return &c;
  return nullptr;
}

double LargestAmplitude(const CycleCurvePoint& p) {
  double a = 0.0;
  for (int k = 0; k < p.measures.maximum.size(); ++k) a = std::max(a, p.measures.Amplitude(k));
  return a;
}

std::string CodimTwoLabel(const CycleCurve& curve, const CycleCodimTwoPoint& c) {
  int count = 0;
  for (const CycleCodimTwoPoint& other : curve.codim2) {
    if (other.type == c.type) ++count;
    if (&other == &c) break;
  }
  return fmt::format("{}{}", ToString(c.type), count);
}

}  // namespace

std::string FormatCycleCurve(const ModelInfo& info, const CycleCurve& curve,
                             const std::string& label, int every) {
  const int total = static_cast<int>(curve.points.size());
  if (every <= 0) every = std::max(1, total / 30);
  const bool ns = curve.kind == CycleBifurcationKind::kNeimarkSacker;
  const char* what = curve.kind == CycleBifurcationKind::kFold ? "folds of cycles"
                     : curve.kind == CycleBifurcationKind::kPeriodDoubling
                         ? "period doublings"
                         : "Neimark-Sacker points";
  std::string out = fmt::format("{}: {} in ({}, {}) from {}; {} points\n", label, what,
                                curve.first_name, curve.second_name, curve.origin, total);
  out += fmt::format("  {:>5} {:<5} {:>14} {:>14} {:>12} {:>12}", "index", "type", curve.first_name,
                     curve.second_name, "period", "amplitude");
  const bool pd = curve.kind == CycleBifurcationKind::kPeriodDoubling;
  // "nf": the normal form's coefficient, apart from any parameter "c".
  if (ns) out += fmt::format(" {:>10} {:>12}", "angle", "nf Re d");
  if (pd) out += fmt::format(" {:>12}", "nf c");
  const bool lpc = curve.kind == CycleBifurcationKind::kFold;
  if (lpc) out += fmt::format(" {:>12}", "nf b");
  out += fmt::format(" {:>8}\n", "unstable");
  for (int i = 0; i < total; ++i) {
    const CycleCurvePoint& p = curve.points[i];
    const CycleCodimTwoPoint* c = CodimTwoAt(curve, i);
    if (!c && !p.user_value && i % every != 0 && i != total - 1) continue;
    out += fmt::format("  {:>5} {:<5} {:>14.10g} {:>14.10g} {:>12.8g} {:>12.6g}", i,
                       c ? ToString(c->type) : (p.user_value ? "UZ" : ""), p.first, p.second,
                       p.period, LargestAmplitude(p));
    if (ns)
      out += fmt::format(
          " {:>10.6f} {:>12}", p.theta,
          p.neimark_sacker ? fmt::format("{:.6g}", p.neimark_sacker->d.real()) : std::string("-"));
    if (pd)
      out += p.period_doubling ? fmt::format(" {:>12.6g}", p.period_doubling->c)
                               : fmt::format(" {:>12}", "-");
    if (lpc)
      out += p.fold_of_cycles ? fmt::format(" {:>12.6g}", p.fold_of_cycles->b)
                              : fmt::format(" {:>12}", "-");
    out += fmt::format(" {:>8}\n", p.multipliers.unstable_count);
  }
  if (curve.codim2.empty()) {
    out += "  no codimension-two points on this curve\n";
  } else {
    out += "  codimension-two points:\n";
    for (const CycleCodimTwoPoint& c : curve.codim2) {
      const CycleCurvePoint& p = curve.points[c.index];
      out += fmt::format("    {:<5} {} = {:.10g}, {} = {:.10g}, period {:.8g}; multipliers {}{}\n",
                         CodimTwoLabel(curve, c), curve.first_name, p.first, curve.second_name,
                         p.second, p.period, FormatNontrivialMultipliers(p.multipliers),
                         c.located ? "" : "  (not located: " + c.note + ")");
    }
  }
  for (size_t k = 0; k < curve.ends.size(); ++k) {
    out += fmt::format("  {}: {}\n",
                       curve.ends.size() == 1 ? "end" : (k == 0 ? "first end" : "second end"),
                       curve.ends[k].second);
  }
  (void)info;
  return out;
}

json ToJson(const ModelInfo& info, const CycleCurve& curve, const std::string& label) {
  const bool ns = curve.kind == CycleBifurcationKind::kNeimarkSacker;
  json points = json::array();
  for (size_t i = 0; i < curve.points.size(); ++i) {
    const CycleCurvePoint& p = curve.points[i];
    const CycleCodimTwoPoint* c = CodimTwoAt(curve, static_cast<int>(i));
    json amplitude = json::object();
    for (int k = 0; k < info.state_count() && k < p.measures.maximum.size(); ++k)
      amplitude[info.states[k].name] = JsonNumber(p.measures.Amplitude(k));
    json multipliers = json::array();
    for (int k = 0; k < p.multipliers.values.size(); ++k)
      multipliers.push_back({{"re", JsonNumber(p.multipliers.values[k].real())},
                             {"im", JsonNumber(p.multipliers.values[k].imag())},
                             {"trivial", k == p.multipliers.trivial}});
    json j = {{"type", c ? ToString(c->type) : (p.user_value ? "UZ" : "")},
              {curve.first_name, JsonNumber(p.first)},
              {curve.second_name, JsonNumber(p.second)},
              {"period", JsonNumber(p.period)},
              {"minimum", JsonByName(info.states, p.measures.minimum)},
              {"maximum", JsonByName(info.states, p.measures.maximum)},
              {"amplitude", amplitude},
              {"multipliers", multipliers},
              {"unstable_count", p.multipliers.unstable_count},
              {"arclength", JsonNumber(p.arclength)}};
    if (ns) j["angle"] = JsonNumber(p.theta);
    if (p.fold_of_cycles)
      j["normal_form"] = {{"b", JsonNumber(p.fold_of_cycles->b)},
                          {"verdict", p.fold_of_cycles->Verdict()}};
    if (p.period_doubling)
      j["normal_form"] = {{"c", JsonNumber(p.period_doubling->c)},
                          {"a", JsonNumber(p.period_doubling->a)},
                          {"verdict", p.period_doubling->Verdict()}};
    if (p.neimark_sacker)
      j["normal_form"] = {{"d_re", JsonNumber(p.neimark_sacker->d.real())},
                          {"d_im", JsonNumber(p.neimark_sacker->d.imag())},
                          {"a", JsonNumber(p.neimark_sacker->a)},
                          {"verdict", p.neimark_sacker->Verdict()}};
    if (p.orbit) j["orbit"] = ToJson(info, *p.orbit);
    points.push_back(std::move(j));
  }
  json codim2 = json::array();
  for (const CycleCodimTwoPoint& c : curve.codim2) {
    const CycleCurvePoint& p = curve.points[c.index];
    json j = {{"type", ToString(c.type)},
              {"label", CodimTwoLabel(curve, c)},
              {"index", c.index},
              {curve.first_name, JsonNumber(p.first)},
              {curve.second_name, JsonNumber(p.second)},
              {"period", JsonNumber(p.period)},
              {"located", c.located}};
    if (!c.note.empty()) j["note"] = c.note;
    codim2.push_back(std::move(j));
  }
  json ends = json::array();
  for (const auto& [termination, message] : curve.ends)
    ends.push_back({{"termination", ToString(termination)}, {"message", message}});
  return {{"label", label},
          {"kind", ToString(curve.kind)},
          {"origin", curve.origin},
          {"parameters", {curve.first_name, curve.second_name}},
          {"points", points},
          {"codim2_points", codim2},
          {"ends", ends}};
}

std::string CycleCurvesToCsv(const ModelInfo& info, const std::vector<CycleCurve>& curves,
                             const std::vector<std::string>& labels) {
  const int n = info.state_count();
  const std::string first = curves.empty() ? "first" : curves.front().first_name;
  const std::string second = curves.empty() ? "second" : curves.front().second_name;
  std::string out = fmt::format("curve,kind,index,type,{},{},period,angle", first, second);
  for (const auto& s : info.states) out += ",amplitude_" + s.name;
  out += ",unstable_count";
  for (int k = 0; k < n; ++k) out += fmt::format(",mult{}_re,mult{}_im", k + 1, k + 1);
  out += "\n";
  for (size_t c = 0; c < curves.size(); ++c) {
    const CycleCurve& curve = curves[c];
    for (size_t i = 0; i < curve.points.size(); ++i) {
      const CycleCurvePoint& p = curve.points[i];
      const CycleCodimTwoPoint* cp = CodimTwoAt(curve, static_cast<int>(i));
      out += fmt::format(
          "\"{}\",{},{},{},{:.17g},{:.17g},{:.17g},", labels[c], ToString(curve.kind), i,
          cp ? ToString(cp->type) : (p.user_value ? "UZ" : ""), p.first, p.second, p.period);
      if (curve.kind == CycleBifurcationKind::kNeimarkSacker)
        out += fmt::format("{:.17g}", p.theta);
      for (int k = 0; k < n; ++k)
        out += k < p.measures.maximum.size() ? fmt::format(",{:.17g}", p.measures.Amplitude(k))
                                             : std::string(",");
      out += fmt::format(",{}", p.multipliers.unstable_count);
      for (int k = 0; k < n; ++k) {
        if (k < p.multipliers.values.size()) {
          out += fmt::format(",{:.17g},{:.17g}", p.multipliers.values[k].real(),
                             p.multipliers.values[k].imag());
        } else {
          out += ",,";
        }
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace bifctl
