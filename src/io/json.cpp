#include "bifctl/io/json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace bifctl {

using nlohmann::json;

json JsonNumber(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json JsonComplex(std::complex<double> z) {
  return {{"re", JsonNumber(z.real())}, {"im", JsonNumber(z.imag())}};
}

json JsonComplexList(const Eigen::VectorXcd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(JsonComplex(v[i]));
  return a;
}

json JsonByName(const std::vector<Symbol>& symbols, const Eigen::VectorXd& v) {
  json o = json::object();
  for (size_t i = 0; i < symbols.size() && i < static_cast<size_t>(v.size()); ++i)
    o[symbols[i].name] = JsonNumber(v[i]);
  return o;
}

namespace {

template <class Vector>
json ByName(const std::vector<Symbol>& symbols, const Vector& v) {
  json o = json::object();
  for (size_t i = 0; i < symbols.size() && i < static_cast<size_t>(v.size()); ++i) {
    if constexpr (std::is_same_v<typename Vector::Scalar, double>) {
      o[symbols[i].name] = JsonNumber(v[i]);
    } else {
      o[symbols[i].name] = JsonComplex(v[i]);
    }
  }
  return o;
}

json SymbolList(const std::vector<Symbol>& symbols, const char* value_key) {
  json a = json::array();
  for (const auto& s : symbols) {
    json o = {{"name", s.name}, {"unit", s.unit}, {"description", s.description}};
    if (value_key) o[value_key] = JsonNumber(s.value);
    a.push_back(o);
  }
  return a;
}

}  // namespace

json ToJson(const ModelInfo& info) {
  return {{"name", info.name},
          {"description", info.description},
          {"source", info.source},
          {"states", SymbolList(info.states, "initial")},
          {"parameters", SymbolList(info.parameters, "value")},
          {"inputs", SymbolList(info.inputs, "value")},
          {"outputs", SymbolList(info.outputs, nullptr)}};
}

json ToJson(const ModelInfo& info, const EquilibriumResult& e) {
  return {{"converged", e.converged()},
          {"termination", ToString(e.termination)},
          {"message", e.message},
          {"state", ByName(info.states, e.point.x)},
          {"parameters", ByName(info.parameters, e.point.p)},
          {"inputs", ByName(info.inputs, e.point.u)},
          {"residual", JsonNumber(e.residual)},
          {"iterations", e.iterations},
          {"eigenvalues", JsonComplexList(e.spectrum.eigenvalues)},
          {"unstable_count", e.spectrum.unstable_count},
          {"stability", ToString(e.spectrum.stability)}};
}

json ToJson(const ModelInfo& info, const Branch& branch) {
  json points = json::array();
  for (const auto& p : branch.points) {
    points.push_back({{"type", ToString(p.type)},
                      {"parameter", JsonNumber(p.parameter)},
                      {"state", ByName(info.states, p.x)},
                      {"norm", JsonNumber(p.x.norm())},
                      {"arclength", JsonNumber(p.arclength)},
                      {"step", p.step},
                      {"eigenvalues", JsonComplexList(p.eigenvalues)},
                      {"unstable_count", p.unstable_count},
                      {"stability", ToString(p.stability)}});
  }
  json special = json::array();
  for (int i : branch.special) {
    const BranchPoint& p = branch.points[i];
    json sp = {{"index", i},
               {"type", ToString(p.type)},
               {"parameter", JsonNumber(p.parameter)},
               {"located", p.located}};
    if (!p.located) {
      sp["bracket"] = {JsonNumber(p.bracket_low), JsonNumber(p.bracket_high)};
      sp["test_function"] = {JsonNumber(p.psi_low), JsonNumber(p.psi_high)};
    }
    if (p.type == PointType::kHopf) {
      sp["multiplicity"] = p.multiplicity;
      sp["tangency"] = p.tangency;
    }
    if (!p.note.empty()) sp["note"] = p.note;
    special.push_back(sp);
  }
  return {{"parameter", branch.parameter_name},
          {"termination", ToString(branch.termination)},
          {"message", branch.message},
          {"fixed_parameters", ByName(info.parameters, branch.base.p)},
          {"inputs", ByName(info.inputs, branch.base.u)},
          {"points", points},
          {"special_points", special},
          {"warnings", branch.warnings}};
}

json ToJson(const ModelInfo& info, const HopfNormalForm& h) {
  json j = {{"type", "HB"},
            {"parameter", h.parameter_name},
            {"mu_c", JsonNumber(h.mu_c)},
            {"state", ByName(info.states, h.point.x)},
            {"omega", JsonNumber(h.omega)},
            {"period", JsonNumber(h.period())},
            {"transversality", JsonNumber(h.transversality)},
            {"frequency_rate", JsonNumber(h.frequency_rate)},
            {"noncritical_eigenvalues", JsonComplexList(h.noncritical_eigenvalues)},
            {"normalise_component", info.states[h.normalise_component].name},
            {"normalise_requested", info.states[h.requested_component].name},
            {"other_unstable_count", h.other_unstable_count},
            {"other_neutral_count", h.other_neutral_count},
            {"r", ByName(info.states, h.r)},
            {"l", ByName(info.states, h.l)},
            {"a", ByName(info.states, h.a)},
            {"b", ByName(info.states, h.b)},
            {"c1", JsonComplex(h.c1)},
            {"beta2", JsonNumber(h.beta2)},
            {"beta2_scale", JsonNumber(h.beta2_scale)},
            {"l1_kuznetsov", JsonNumber(h.l1)},
            {"criticality", ToString(h.criticality())},
            {"nearly_degenerate", h.nearly_degenerate()},
            {"transversal", h.transversal()},
            {"orbit_stability", ToString(h.orbit_stability())},
            {"supercritical", h.supercritical()},
            {"verdict", h.Verdict()},
            {"conventions",
             {{"r", "L0 r = i omega r, r_k = 1 for the normalising state"},
              {"l", "l L0 = i omega l, l r = 1"},
              {"beta2", "2 Re{2 l Q0(r,a) + l Q0(conj r,b) + (3/4) l C0(r,r,conj r)}"},
              {"l1_kuznetsov", "Re(c1)/omega with |q| = 1, <p,q> = 1"},
              {"mu2", "mu - mu_c = mu2 eps^2, mu2 = -beta2/(2 alpha')"},
              {"tau2", "T = (2 pi/omega)(1 + tau2 eps^2)"},
              {"orbit", "x(t) ~ x_c + eps Re(r exp(i omega t))"}}}};
  if (h.predicts_orbits()) {
    j["mu2"] = JsonNumber(h.mu2);
    j["tau2"] = JsonNumber(h.tau2);
    j["orbit_side"] = h.side() > 0 ? "above" : "below";
  }
  return j;
}

json ToJson(const ModelInfo& info, const FoldNormalForm& f) {
  return {{"type", "LP"},
          {"parameter", f.parameter_name},
          {"mu_c", JsonNumber(f.mu_c)},
          {"state", ByName(info.states, f.point.x)},
          {"r", ByName(info.states, f.vectors.r)},
          {"l", ByName(info.states, f.vectors.l)},
          {"noncritical_eigenvalues", JsonComplexList(f.vectors.noncritical_eigenvalues)},
          {"l_Q0_rr", JsonNumber(f.l_q0_rr)},
          {"l_f_mu", JsonNumber(f.l_f_mu)},
          {"curvature", JsonNumber(f.curvature())}};
}

json ToJson(const ModelInfo& info, const BranchPointNormalForm& b) {
  json j = {{"type", "BP"},
            {"kind", ToString(b.kind)},
            {"parameter", b.parameter_name},
            {"mu_c", JsonNumber(b.mu_c)},
            {"state", ByName(info.states, b.point.x)},
            {"r", ByName(info.states, b.vectors.r)},
            {"l", ByName(info.states, b.vectors.l)},
            {"noncritical_eigenvalues", JsonComplexList(b.vectors.noncritical_eigenvalues)},
            {"transversality", JsonNumber(b.transversality)},
            {"beta1", JsonNumber(b.beta1)},
            {"mu1", JsonNumber(b.mu1)}};
  if (b.kind == BranchPointKind::kPitchfork) {
    j["beta2"] = JsonNumber(b.beta2);
    j["mu2"] = JsonNumber(b.mu2);
  }
  return j;
}

json ToJson(const std::vector<HopfSensitivity>& rows) {
  json a = json::array();
  for (const auto& r : rows) {
    a.push_back({{"parameter", r.parameter},
                 {"value", JsonNumber(r.value)},
                 {"dmu_c", JsonNumber(r.dmu_c)},
                 {"dbeta2", JsonNumber(r.dbeta2)},
                 {"d2beta2", JsonNumber(r.d2beta2)}});
  }
  return a;
}

std::string BranchToCsv(const ModelInfo& info, const Branch& branch) {
  std::string out = fmt::format("index,type,{}", branch.parameter_name);
  for (const auto& s : info.states) out += "," + s.name;
  out += ",norm,unstable_count,stability";
  const int n = info.state_count();
  for (int k = 0; k < n; ++k) out += fmt::format(",eig{}_re,eig{}_im", k + 1, k + 1);
  out += "\n";
  for (size_t i = 0; i < branch.points.size(); ++i) {
    const auto& p = branch.points[i];
    out += fmt::format("{},{},{:.17g}", i, ToString(p.type), p.parameter);
    for (int k = 0; k < n; ++k) out += fmt::format(",{:.17g}", p.x[k]);
    out += fmt::format(",{:.17g},{},{}", p.x.norm(), p.unstable_count, ToString(p.stability));
    for (int k = 0; k < n; ++k)
      out += fmt::format(",{:.17g},{:.17g}", p.eigenvalues[k].real(), p.eigenvalues[k].imag());
    out += "\n";
  }
  return out;
}

}  // namespace bifctl
