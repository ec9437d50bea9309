#include "bifctl/io/cycle_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace bifctl {

using nlohmann::json;

namespace {

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json ByName(const std::vector<Symbol>& symbols, const Eigen::VectorXd& v) {
  json o = json::object();
  for (size_t i = 0; i < symbols.size() && i < static_cast<size_t>(v.size()); ++i)
    o[symbols[i].name] = Number(v[i]);
  return o;
}

}  // namespace

json ToJson(const ModelInfo& info, const PeriodicOrbit& orbit) {
  json times = json::array(), states = json::object();
  for (int c = 0; c < orbit.node_count(); ++c) times.push_back(orbit.NodeTime(c) * orbit.period);
  for (int k = 0; k < orbit.dimension(); ++k) {
    json values = json::array();
    for (int c = 0; c < orbit.node_count(); ++c) values.push_back(Number(orbit.nodes(k, c)));
    states[info.states[k].name] = values;
  }
  json mesh = json::array();
  for (int j = 0; j < orbit.mesh.size(); ++j) mesh.push_back(orbit.mesh[j]);
  return {{"period", Number(orbit.period)},
          {"ntst", orbit.ntst()},
          {"ncol", orbit.ncol},
          {"mesh", mesh},
          {"times", times},
          {"states", states},
          {"conventions",
           "x(t) at t = times[c]; scaled time s = t / period; mesh points in s; "
           "NCOL + 1 equally spaced nodes per interval (shared ends), the solution a "
           "polynomial of degree NCOL between them"}};
}

json ToJson(const ModelInfo& info, const CycleBranch& branch, bool with_orbits) {
  json points = json::array();
  for (const CyclePoint& p : branch.points) {
    json amplitude = json::object();
    for (int k = 0; k < info.state_count(); ++k)
      amplitude[info.states[k].name] = Number(p.Amplitude(k));
    json multipliers = json::array();
    for (int k = 0; k < p.multipliers.values.size(); ++k)
      multipliers.push_back({{"re", Number(p.multipliers.values[k].real())},
                             {"im", Number(p.multipliers.values[k].imag())},
                             {"abs", Number(std::abs(p.multipliers.values[k]))},
                             {"trivial", k == p.multipliers.trivial}});
    json j = {{"type", ToString(p.type)},
              {"parameter", Number(p.parameter)},
              {"period", Number(p.period())},
              {"minimum", ByName(info.states, p.measures.minimum)},
              {"maximum", ByName(info.states, p.measures.maximum)},
              {"amplitude", amplitude},
              {"l2_norm", Number(p.measures.l2_norm)},
              {"multipliers", multipliers},
              {"trivial_multiplier_error", Number(p.multipliers.trivial_error)},
              {"unstable_count", p.multipliers.unstable_count},
              {"stability", ToString(p.multipliers.stability)},
              {"parameter_rate", Number(p.parameter_rate)},
              {"arclength", Number(p.arclength)},
              {"step", p.step}};
    if (with_orbits) j["orbit"] = ToJson(info, p.orbit);
    points.push_back(j);
  }
  json special = json::array();
  for (int i : branch.special) {
    json sp = {{"index", i},
               {"type", ToString(branch.points[i].type)},
               {"parameter", Number(branch.points[i].parameter)},
               {"period", Number(branch.points[i].period())}};
    if (const auto& nf = branch.points[i].fold_of_cycles) {
      sp["normal_form"] = {{"b", Number(nf->b)},
                           {"degenerate", nf->degenerate()},
                           {"verdict", nf->Verdict()},
                           {"conventions",
                            "d xi/dt = b xi^2, d tau/dt = 1 - xi on the centre manifold, v' = A v "
                            "+ f (periodic normalisation)"}};
    }
    if (const auto& nf = branch.points[i].period_doubling) {
      sp["normal_form"] = {{"c", Number(nf->c)},
                           {"a", Number(nf->a)},
                           {"degenerate", nf->degenerate()},
                           {"verdict", nf->Verdict()},
                           {"conventions",
                            "d xi/dt = c xi^3, d tau/dt = 1 + a xi^2 on the centre manifold, "
                            "int_0^T |v|^2 dt = 1 (periodic normalisation)"}};
    }
    if (const auto& nf = branch.points[i].neimark_sacker) {
      sp["normal_form"] = {{"d_re", Number(nf->d.real())},
                           {"d_im", Number(nf->d.imag())},
                           {"a", Number(nf->a)},
                           {"theta", Number(nf->theta)},
                           {"degenerate", nf->degenerate()},
                           {"verdict", nf->Verdict()},
                           {"conventions",
                            "d xi/dt = (i theta/T) xi + d xi |xi|^2, d tau/dt = 1 + a |xi|^2 on "
                            "the centre manifold, int_0^T |v|^2 dt = 1 (periodic normalisation)"}};
    }
    special.push_back(std::move(sp));
  }
  return {{"parameter", branch.parameter_name},
          {"origin", branch.origin},
          {"termination", ToString(branch.termination)},
          {"message", branch.message},
          {"warnings", branch.warnings},
          {"fixed_parameters", ByName(info.parameters, branch.base.p)},
          {"inputs", ByName(info.inputs, branch.base.u)},
          {"conventions",
           {{"amplitude", "(max - min) / 2 of each state over the orbit"},
            {"l2_norm", "sqrt(int_0^1 |x(s T)|^2 ds), as AUTO-07p"},
            {"multipliers",
             "Floquet multipliers, by decreasing modulus; stability from the "
             "nontrivial ones"},
            {"parameter_rate", "d parameter / d arclength (changes sign at an LPC)"}}},
          {"points", points},
          {"special_points", special}};
}

std::string CycleBranchesToCsv(const ModelInfo& info, const std::vector<CycleBranch>& branches) {
  const int n = info.state_count();
  const std::string parameter = branches.empty() ? "parameter" : branches.front().parameter_name;
  std::string out = fmt::format("branch,index,type,{},period,l2_norm", parameter);
  for (const auto& s : info.states) out += ",amplitude_" + s.name;
  for (const auto& s : info.states) out += ",min_" + s.name + ",max_" + s.name;
  out += ",unstable_count,stability,trivial_multiplier_error";
  for (int k = 0; k < n; ++k) out += fmt::format(",mult{}_re,mult{}_im", k + 1, k + 1);
  out += "\n";
  for (size_t b = 0; b < branches.size(); ++b) {
    for (size_t i = 0; i < branches[b].points.size(); ++i) {
      const CyclePoint& p = branches[b].points[i];
      out += fmt::format("{},{},{},{:.17g},{:.17g},{:.17g}", b, i, ToString(p.type), p.parameter,
                         p.period(), p.measures.l2_norm);
      for (int k = 0; k < n; ++k) out += fmt::format(",{:.17g}", p.Amplitude(k));
      for (int k = 0; k < n; ++k)
        out += fmt::format(",{:.17g},{:.17g}", p.measures.minimum[k], p.measures.maximum[k]);
      out += fmt::format(",{},{},{:.3g}", p.multipliers.unstable_count,
                         ToString(p.multipliers.stability), p.multipliers.trivial_error);
      for (int k = 0; k < n; ++k) {
        const auto mu = k < p.multipliers.values.size() ? p.multipliers.values[k]
                                                        : std::complex<double>(NAN, NAN);
        out += fmt::format(",{:.17g},{:.17g}", mu.real(), mu.imag());
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace bifctl
