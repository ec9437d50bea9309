#include "bifctl/io/cycle_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/io/json.hpp"

namespace bifctl {

using nlohmann::json;

json ToJson(const ModelInfo& info, const PeriodicOrbit& orbit) {
  json times = json::array(), states = json::object();
  for (int c = 0; c < orbit.node_count(); ++c) times.push_back(orbit.NodeTime(c) * orbit.period);
  for (int k = 0; k < orbit.dimension(); ++k) {
    json values = json::array();
    for (int c = 0; c < orbit.node_count(); ++c) values.push_back(JsonNumber(orbit.nodes(k, c)));
    states[info.states[k].name] = values;
  }
  json mesh = json::array();
  for (int j = 0; j < orbit.mesh.size(); ++j) mesh.push_back(orbit.mesh[j]);
  return {{"period", JsonNumber(orbit.period)},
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
      amplitude[info.states[k].name] = JsonNumber(p.Amplitude(k));
    json multipliers = json::array();
    for (int k = 0; k < p.multipliers.values.size(); ++k)
      multipliers.push_back({{"re", JsonNumber(p.multipliers.values[k].real())},
                             {"im", JsonNumber(p.multipliers.values[k].imag())},
                             {"abs", JsonNumber(std::abs(p.multipliers.values[k]))},
                             {"trivial", k == p.multipliers.trivial}});
    json j = {{"type", ToString(p.type)},
              {"parameter", JsonNumber(p.parameter)},
              {"period", JsonNumber(p.period())},
              {"minimum", JsonByName(info.states, p.measures.minimum)},
              {"maximum", JsonByName(info.states, p.measures.maximum)},
              {"amplitude", amplitude},
              {"l2_norm", JsonNumber(p.measures.l2_norm)},
              {"multipliers", multipliers},
              {"trivial_multiplier_error", JsonNumber(p.multipliers.trivial_error)},
              {"unstable_count", p.multipliers.unstable_count},
              {"stability", ToString(p.multipliers.stability)},
              {"parameter_rate", JsonNumber(p.parameter_rate)},
              {"arclength", JsonNumber(p.arclength)},
              {"step", p.step}};
    if (with_orbits) j["orbit"] = ToJson(info, p.orbit);
    points.push_back(j);
  }
  json special = json::array();
  for (int i : branch.special) {
    json sp = {{"index", i},
               {"type", ToString(branch.points[i].type)},
               {"parameter", JsonNumber(branch.points[i].parameter)},
               {"period", JsonNumber(branch.points[i].period())}};
    if (const auto& nf = branch.points[i].fold_of_cycles) {
      sp["normal_form"] = {{"b", JsonNumber(nf->b)},
                           {"degenerate", nf->degenerate()},
                           {"verdict", nf->Verdict()},
                           {"conventions",
                            "d xi/dt = b xi^2, d tau/dt = 1 - xi on the centre manifold, v' = A v "
                            "+ f (periodic normalisation)"}};
    }
    if (const auto& nf = branch.points[i].period_doubling) {
      sp["normal_form"] = {{"c", JsonNumber(nf->c)},
                           {"a", JsonNumber(nf->a)},
                           {"degenerate", nf->degenerate()},
                           {"verdict", nf->Verdict()},
                           {"conventions",
                            "d xi/dt = c xi^3, d tau/dt = 1 + a xi^2 on the centre manifold, "
                            "int_0^T |v|^2 dt = 1 (periodic normalisation)"}};
    }
    if (const auto& nf = branch.points[i].neimark_sacker) {
      sp["normal_form"] = {{"d_re", JsonNumber(nf->d.real())},
                           {"d_im", JsonNumber(nf->d.imag())},
                           {"a", JsonNumber(nf->a)},
                           {"theta", JsonNumber(nf->theta)},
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
          {"fixed_parameters", JsonByName(info.parameters, branch.base.p)},
          {"inputs", JsonByName(info.inputs, branch.base.u)},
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
