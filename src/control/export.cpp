#include "bifctl/control/export.hpp"

#include <fmt/format.h>

#include <cctype>

namespace bifctl {

namespace {

std::string Identifier(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) s = "m_" + s;
  return s;
}

// Unit of a gain: input unit per product of measured units.
std::string GainUnit(const DesignedLaw& d, const ModelInfo& open, int k) {
  const Monomial& m = d.law->monomials[k];
  const std::string& input_unit = open.inputs[d.law->inputs[m.input]].unit;
  std::string denominator;
  for (int f : m.factors) {
    const int state = d.washout_states.empty() ? -1 : d.washout_states[f];
    int index = state;
    if (index < 0)
      for (int i = 0; i < d.law->measurements[f].row.size(); ++i)
        if (d.law->measurements[f].row[i] == 1.0) {
          index = i;
          break;
        }
    const std::string u = index >= 0 && index < open.state_count() ? open.states[index].unit : "";
    if (u.empty() || u == "1") continue;
    denominator += (denominator.empty() ? "" : "*") + u;
  }
  const std::string numerator = input_unit.empty() ? "1" : input_unit;
  return denominator.empty() ? numerator : numerator + "/(" + denominator + ")";
}

}  // namespace

std::string LawText(const DesignedLaw& d) {
  std::string out;
  for (size_t j = 0; j < d.law->inputs.size(); ++j)
    out += d.law->input_names[j] + " = " + d.law->Formula(static_cast<int>(j)) + "\n";
  if (!d.washout_states.empty()) {
    out += fmt::format("washout filters (d = {}):", d.washout_d);
    for (size_t k = 0; k < d.law->measurements.size(); ++k) {
      const std::string x = d.law->measurements[k].name.substr(2);
      out += fmt::format(" z_{0}' = {0} - d z_{0}, y_{0} = {0} - d z_{0};", x);
    }
    out += "\n";
  }
  return out;
}

std::string LawLatex(const DesignedLaw& d) {
  std::string out;
  for (size_t j = 0; j < d.law->inputs.size(); ++j)
    out += d.law->LatexFormula(static_cast<int>(j)) + "\n";
  if (!d.washout_states.empty())
    out += fmt::format("y_i = x_i - {} z_i, \\quad \\dot z_i = x_i - {} z_i\n", d.washout_d,
                       d.washout_d);
  return out;
}

std::string LawCFunction(const DesignedLaw& d, const std::string& raw_name) {
  const std::string name = Identifier(raw_name);
  const ModelInfo& info = *d.info;
  const int n = d.washout_states.empty()
                    ? info.state_count()
                    : info.state_count() - static_cast<int>(d.washout_states.size());
  const int m = static_cast<int>(d.law->inputs.size());
  std::string c = fmt::format(
      "/* Purely nonlinear feedback designed by bifctl for {} at the {} {} = {:.17g}.\n"
      " * Closed-loop {} = {:.10g} (open loop {:.10g}).\n"
      " * x: the model's states in order:",
      info.name, d.point, d.parameter_name, d.mu_c, d.coefficient, d.closed_loop, d.open_loop);
  for (int i = 0; i < n; ++i)
    c += fmt::format(" {}{}", info.states[i].name,
                     info.states[i].unit.empty() ? "" : " [" + info.states[i].unit + "]");
  c += ".\n * u: increments of the inputs:";
  for (const auto& input : d.law->input_names) c += " " + input;
  c += ".\n */\n";
  const bool washout = !d.washout_states.empty();
  const int k = static_cast<int>(d.washout_states.size());
  if (washout) {
    c += fmt::format("#define {}_WASHOUT_D {:.17g}\n\n", name, d.washout_d);
    c += fmt::format(
        "/* Washout filters z' = x_i - d z_i for the measured states; integrate\n"
        " * them alongside the aircraft (z = x/d at trim). */\n"
        "void {}_washout_derivative(const double x[{}], const double z[{}], double dz[{}]) {{\n",
        name, n, k, k);
    for (int i = 0; i < k; ++i)
      c += fmt::format("  dz[{0}] = x[{1}] - {2}_WASHOUT_D * z[{0}];\n", i, d.washout_states[i],
                       name);
    c += "}\n\n";
    c += fmt::format("void {}_feedback(const double x[{}], const double z[{}], double u[{}]) {{\n",
                     name, n, k, m);
  } else {
    c += fmt::format("void {}_feedback(const double x[{}], double u[{}]) {{\n", name, n, m);
  }
  for (size_t f = 0; f < d.law->measurements.size(); ++f) {
    const Measurement& meas = d.law->measurements[f];
    std::string expr;
    for (int i = 0; i < meas.row.size(); ++i) {
      if (meas.row[i] == 0.0) continue;
      const std::string var = i < n ? fmt::format("x[{}]", i) : fmt::format("z[{}]", i - n);
      const double c = meas.row[i];
      std::string term = std::abs(c) == 1.0 ? var : fmt::format("{:.17g} * {}", std::abs(c), var);
      expr += expr.empty() ? (c < 0 ? "-" : "") + term : (c < 0 ? " - " : " + ") + term;
      if (i < n && d.law->reference.size() > i && d.law->reference[i] != 0.0)
        expr += fmt::format(" - {:.17g}", d.law->reference[i]);
    }
    c += fmt::format("  const double {} = {};\n", Identifier(meas.name), expr);
  }
  for (int j = 0; j < m; ++j) {
    std::string sum;
    for (size_t t = 0; t < d.law->monomials.size(); ++t) {
      if (d.law->monomials[t].input != j || d.law->gains[t] == 0.0) continue;
      const double g = d.law->gains[t];
      std::string term = fmt::format("{:.17g}", std::abs(g));
      for (int f : d.law->monomials[t].factors)
        term += " * " + Identifier(d.law->measurements[f].name);
      sum += sum.empty() ? (g < 0 ? "-" : "") + term
                         : (g < 0 ? "\n         - " : "\n         + ") + term;
    }
    c += fmt::format("  u[{}] = {}; /* {} */\n", j, sum.empty() ? "0.0" : sum,
                     d.law->input_names[j]);
  }
  c += "}\n";
  return c;
}

nlohmann::json LawJson(const DesignedLaw& d) {
  using nlohmann::json;
  const ModelInfo& info = *d.info;
  json monomials = json::array();
  for (size_t k = 0; k < d.law->monomials.size(); ++k) {
    json factors = json::array();
    for (int f : d.law->monomials[k].factors) factors.push_back(d.law->measurements[f].name);
    monomials.push_back({{"input", d.law->input_names[d.law->monomials[k].input]},
                         {"monomial", d.law->MonomialText(static_cast<int>(k))},
                         {"factors", factors},
                         {"gain_name", d.law->GainName(static_cast<int>(k))},
                         {"gain", d.law->gains[k]},
                         {"unit", GainUnit(d, info, static_cast<int>(k))}});
  }
  json measurements = json::array();
  for (const auto& m : d.law->measurements)
    measurements.push_back({{"name", m.name}, {"expression", m.expression}});
  json state = json::object();
  for (int i = 0; i < d.state.size(); ++i) state[info.states[i].name] = d.state[i];
  json j = {
      {"model", info.name},
      {"inputs", d.law->input_names},
      {"measurements", measurements},
      {"monomials", monomials},
      {"operating_point",
       {{"point", d.point}, {"parameter", d.parameter_name}, {"mu_c", d.mu_c}, {"state", state}}},
      {d.coefficient + "_open_loop", d.open_loop},
      {d.coefficient + "_target", d.target},
      {d.coefficient + "_closed_loop", d.closed_loop},
      {"formula", LawText(d)},
      {"latex", LawLatex(d)}};
  if (!d.washout_states.empty()) {
    json states = json::array();
    for (int i : d.washout_states) states.push_back(info.states[i].name);
    j["washout"] = {{"d", d.washout_d}, {"states", states}};
  }
  return j;
}

DesignedLaw Describe(const HopfDesign& design) {
  DesignedLaw d;
  d.law = &design.law;
  d.info = &design.design_model->info();
  d.washout_states = design.washout_states;
  d.washout_d = design.washout_d;
  d.point = "Hopf point";
  d.parameter_name = design.open_loop.parameter_name;
  d.mu_c = design.open_loop.mu_c;
  d.state = design.open_loop.point.x;
  d.open_loop = design.open_loop.beta2;
  d.target = design.target_beta2;
  d.closed_loop = design.closed_loop_beta2;
  return d;
}

DesignedLaw Describe(const StationaryDesign& design, const ModelInfo& info,
                     const std::string& parameter_name, const OperatingPoint& at) {
  DesignedLaw d;
  d.law = &design.law;
  d.info = &info;
  d.point = ToString(design.kind) + " point";
  d.parameter_name = parameter_name;
  d.mu_c = at.p[info.ParameterIndex(parameter_name)];
  d.state = at.x;
  d.coefficient = design.kind == BranchPointKind::kPitchfork ? "beta2" : "beta1";
  d.open_loop = design.open_loop_coefficient;
  d.target = design.target;
  d.closed_loop = design.closed_loop_coefficient;
  return d;
}

std::string LawText(const HopfDesign& design) { return LawText(Describe(design)); }
std::string LawLatex(const HopfDesign& design) { return LawLatex(Describe(design)); }
std::string LawCFunction(const HopfDesign& design, const std::string& name) {
  return LawCFunction(Describe(design), name);
}
nlohmann::json LawJson(const HopfDesign& design) { return LawJson(Describe(design)); }

}  // namespace bifctl
