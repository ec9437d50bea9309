#include "bifctl/io/saved_point.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>

#include "bifctl/cycles/collocation.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_limits.hpp"

namespace bifctl {

namespace {

using nlohmann::json;

// A point the file offers, before it is read in full.
struct Candidate {
  std::string label;      // as it may be asked for
  std::string qualified;  // K.LABEL, or the same for indexed labels
  SavedPointKind kind = SavedPointKind::kEquilibrium;
  const json* branch = nullptr;  // its branch (fixed parameters, inputs)
  const json* entry = nullptr;   // the point or normal form
  bool indexed = false;          // E<k>.<i> or C<k>.<i>
};

class Reader {
 public:
  Reader(std::string file, std::string label) : file_(std::move(file)), label_(std::move(label)) {}

  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError({file_, 0, 0}, fmt::format("{}: {}", label_, why));
  }

  const json& Field(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) Fail(fmt::format("no \"{}\" in the saved point", key));
    return j[key];
  }

  double Number(const json& j, const std::string& what) const {
    if (!j.is_number()) Fail(fmt::format("{} is not a number", what));
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(fmt::format("{} is not finite", what));
    return v;
  }

  // Values by name (an object) into `out`, every name one of `symbols`.
  void ByName(const json& j, const std::vector<Symbol>& symbols, const char* what,
              Eigen::VectorXd* out) const {
    if (!j.is_object()) Fail(fmt::format("the {} are not an object of values by name", what));
    for (const auto& item : j.items()) {
      const std::string name = item.key();
      const json& value = item.value();
      const auto it = std::find_if(symbols.begin(), symbols.end(),
                                   [&](const Symbol& s) { return s.name == name; });
      if (it == symbols.end()) Fail(fmt::format("\"{}\" is not one of the model's {}", name, what));
      (*out)[it - symbols.begin()] = Number(value, fmt::format("{} \"{}\"", what, name));
    }
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_, label_;
};

// Line and column of byte `offset` of `text` (both from 1).
SourceLocation Locate(const std::string& file, const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  const size_t line_start = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
  const size_t column = offset - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
  return {file, line, static_cast<int>(column)};
}

json ParseSavedRun(const std::string& file, const std::string& text) {
  // Results nest a few levels (branches, points, orbits, states); a deeper
  // document is no output of bifctl and is refused before it costs stack.
  constexpr int kMaxDepth = 64;
  auto depth_limit = [&](int depth, json::parse_event_t, json&) {
    if (depth > kMaxDepth)
      throw InputError(
          {file, 0, 0},
          fmt::format("nested deeper than {} levels: not a result of bifctl", kMaxDepth));
    return true;
  };
  try {
    return json::parse(text, depth_limit);
  } catch (const json::parse_error& e) {
    const SourceLocation where = Locate(file, text, e.byte == 0 ? 0 : e.byte - 1);
    const size_t begin = text.rfind('\n', e.byte == 0 ? 0 : e.byte - 1);
    const size_t from = begin == std::string::npos ? 0 : begin + 1;
    const std::string line = text.substr(from, std::min<size_t>(80, text.find('\n', from) - from));
    std::string what = e.what();
    if (const size_t colon = what.rfind(": "); colon != std::string::npos)
      what = what.substr(colon + 2);
    throw InputError(where, "not JSON: " + what, line);
  } catch (const json::exception& e) {
    // A number out of range (1e400), an invalid escape: no position.
    std::string what = e.what();
    if (const size_t bracket = what.find("] "); bracket != std::string::npos)
      what = what.substr(bracket + 2);
    throw InputError({file, 0, 0}, "not JSON that bifctl reads: " + what);
  }
}

// The file's model must have the states, parameters and inputs of `info`.
void CheckModel(const Reader& r, const json& run, const ModelInfo& info) {
  if (!run.is_object() || !run.contains("model"))
    throw InputError({r.file(), 0, 0}, "not the JSON output of a bifctl run (no \"model\")");
  const json& model = run["model"];
  auto names = [&](const char* key) {
    std::vector<std::string> out;
    if (model.contains(key) && model[key].is_array())
      for (const json& s : model[key])
        if (s.is_object() && s.contains("name") && s["name"].is_string())
          out.push_back(s["name"].get<std::string>());
    return out;
  };
  auto ours = [](const std::vector<Symbol>& symbols) {
    std::vector<std::string> out;
    for (const Symbol& s : symbols) out.push_back(s.name);
    return out;
  };
  for (const auto& [key, symbols] : {std::pair{"states", &info.states},
                                     {"parameters", &info.parameters},
                                     {"inputs", &info.inputs}}) {
    if (names(key) != ours(*symbols))
      throw InputError({r.file(), 0, 0},
                       fmt::format("was written for a model with the {} [{}]; this model ({}) has "
                                   "[{}]",
                                   key, fmt::join(names(key), ", "), info.name,
                                   fmt::join(ours(*symbols), ", ")));
  }
}

std::vector<const json*> Branches(const json& run, const char* array_key, const char* single_key) {
  std::vector<const json*> out;
  if (run.contains(array_key) && run[array_key].is_array())
    for (const json& b : run[array_key]) out.push_back(&b);
  if (single_key != nullptr && run.contains(single_key) && run[single_key].is_object())
    out.push_back(&run[single_key]);
  return out;
}

std::vector<Candidate> Candidates(const json& run) {
  std::vector<Candidate> out;
  const std::vector<const json*> equilibria = Branches(run, "branches", "equilibrium_branch");
  for (size_t k = 0; k < equilibria.size(); ++k) {
    const json& b = *equilibria[k];
    if (b.contains("normal_forms") && b["normal_forms"].is_array())
      for (const json& nf : b["normal_forms"]) {
        if (!nf.is_object() || !nf.contains("label") || !nf["label"].is_string()) continue;
        const std::string label = nf["label"].get<std::string>();
        const bool hopf = nf.contains("type") && nf["type"] == "HB";
        out.push_back({label, fmt::format("{}.{}", k + 1, label),
                       hopf ? SavedPointKind::kHopf : SavedPointKind::kEquilibrium, &b, &nf});
      }
    if (b.contains("points") && b["points"].is_array())
      for (size_t i = 0; i < b["points"].size(); ++i) {
        const std::string label = fmt::format("E{}.{}", k + 1, i);
        out.push_back({label, label, SavedPointKind::kEquilibrium, &b, &b["points"][i], true});
      }
  }
  // `bifctl cycles` writes its Hopf points beside the branch.
  if (run.contains("hopf_points") && run["hopf_points"].is_array() && !equilibria.empty())
    for (const json& h : run["hopf_points"]) {
      if (!h.is_object() || !h.contains("label") || !h["label"].is_string()) continue;
      const std::string label = h["label"].get<std::string>();
      if (std::none_of(out.begin(), out.end(),
                       [&](const Candidate& c) { return c.label == label; }))
        out.push_back({label, "1." + label, SavedPointKind::kHopf, equilibria.front(), &h});
    }
  const std::vector<const json*> cycles = Branches(run, "cycle_branches", nullptr);
  std::map<std::string, int> counts;
  for (size_t k = 0; k < cycles.size(); ++k) {
    const json& b = *cycles[k];
    if (!b.contains("points") || !b["points"].is_array()) continue;
    const json& points = b["points"];
    if (b.contains("special_points") && b["special_points"].is_array())
      for (const json& sp : b["special_points"]) {
        if (!sp.is_object() || !sp.contains("index") || !sp["index"].is_number_unsigned() ||
            !sp.contains("type") || !sp["type"].is_string())
          continue;
        const size_t index = sp["index"].get<size_t>();
        const auto type = CyclePointTypeFromString(sp["type"].get<std::string>());
        if (!type || index >= points.size()) continue;
        const std::string prefix = CycleLabelPrefix(*type);
        const std::string label = fmt::format("{}{}", prefix, ++counts[prefix]);
        out.push_back({label, label, SavedPointKind::kOrbit, &b, &points[index]});
      }
    for (size_t i = 0; i < points.size(); ++i) {
      const std::string label = fmt::format("C{}.{}", k + 1, i);
      out.push_back({label, label, SavedPointKind::kOrbit, &b, &points[i], true});
    }
  }
  return out;
}

PeriodicOrbit ReadOrbit(const Reader& r, const json& j, const ModelInfo& info) {
  PeriodicOrbit o;
  const json& mesh = r.Field(j, "mesh");
  if (!mesh.is_array() || mesh.size() < 3) r.Fail("the orbit's mesh is not an array of 3 or more");
  if (mesh.size() - 1 > static_cast<size_t>(1) << 28) r.Fail("the orbit's mesh is too large");
  o.mesh.resize(static_cast<Eigen::Index>(mesh.size()));
  for (size_t i = 0; i < mesh.size(); ++i) o.mesh[i] = r.Number(mesh[i], "a mesh point");
  if (o.mesh[0] != 0.0 || o.mesh[o.mesh.size() - 1] != 1.0)
    r.Fail("the orbit's mesh does not run from 0 to 1");
  for (Eigen::Index i = 1; i < o.mesh.size(); ++i)
    if (!(o.mesh[i] > o.mesh[i - 1])) r.Fail("the orbit's mesh is not increasing");
  const json& ncol = r.Field(j, "ncol");
  if (!ncol.is_number_integer() || ncol.get<int64_t>() < CollocationScheme::kMinColumns ||
      ncol.get<int64_t>() > CollocationScheme::kMaxColumns)
    r.Fail(fmt::format("the orbit's ncol is not an integer from {} to {}",
                       CollocationScheme::kMinColumns, CollocationScheme::kMaxColumns));
  o.ncol = ncol.get<int>();
  o.period = r.Number(r.Field(j, "period"), "the period");
  if (!(o.period > 0)) r.Fail("the orbit's period is not positive");
  const size_t nodes = static_cast<size_t>(o.ntst()) * o.ncol + 1;
  const json& states = r.Field(j, "states");
  if (!states.is_object()) r.Fail("the orbit's states are not an object of arrays by name");
  // Every state's values checked before anything of their size is made.
  for (const Symbol& state : info.states) {
    if (!states.contains(state.name))
      r.Fail(fmt::format("the orbit has no values of \"{}\"", state.name));
    const json& values = states[state.name];
    if (!values.is_array() || values.size() != nodes)
      r.Fail(
          fmt::format("the orbit's \"{}\" has not NTST NCOL + 1 = {} values", state.name, nodes));
  }
  o.nodes.resize(info.state_count(), static_cast<Eigen::Index>(nodes));
  for (int s = 0; s < info.state_count(); ++s) {
    const json& values = states[info.states[s].name];
    for (size_t c = 0; c < nodes; ++c)
      o.nodes(s, static_cast<Eigen::Index>(c)) = r.Number(values[c], "an orbit value");
  }
  return o;
}

}  // namespace

std::string CycleLabelPrefix(CyclePointType type) {
  return type == CyclePointType::kBranchPoint ? "BPC" : ToString(type);
}

std::string SavedPoint::Describe() const {
  std::string what = "the equilibrium";
  if (kind == SavedPointKind::kHopf) {
    what = "the Hopf point";
  } else if (kind == SavedPointKind::kEquilibrium) {
    if (type == "LP") what = "the fold";
    if (type == "BP") what = "the branch point";
  } else {
    switch (orbit_type) {
      case CyclePointType::kFold:
        what = "the fold of cycles";
        break;
      case CyclePointType::kPeriodDoubling:
        what = "the period doubling";
        break;
      case CyclePointType::kNeimarkSacker:
        what = "the Neimark-Sacker point";
        break;
      case CyclePointType::kBranchPoint:
        what = "the branch point of cycles";
        break;
      default:
        what = "the periodic orbit";
    }
  }
  return fmt::format("{}:{} ({} at {} = {:.10g})", file, label, what, parameter,
                     at.p.size() > 0 && parameter_index >= 0 ? at.p[parameter_index] : 0.0);
}

SavedPoint ReadSavedPoint(const std::string& spec, const ModelInfo& info) {
  const size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size())
    throw InputError(fmt::format(
        "--start {}: expected FILE:LABEL (a JSON result of bifctl and a label in it, e.g. "
        "run.json:HB1)",
        spec));
  const std::string file = spec.substr(0, colon);
  return ParseSavedPoint(ReadInputFile(file, "saved run", kMaxSavedRunBytes), file,
                         spec.substr(colon + 1), info);
}

SavedPoint ParseSavedPoint(const std::string& text, const std::string& file,
                           const std::string& label, const ModelInfo& info) {
  SavedPoint saved;
  saved.file = file;
  saved.label = label;
  const Reader r(saved.file, saved.label);
  const json run = ParseSavedRun(saved.file, text);
  CheckModel(r, run, info);

  const std::vector<Candidate> candidates = Candidates(run);
  std::vector<const Candidate*> matches;
  for (const Candidate& c : candidates)
    if (c.qualified == saved.label) matches.push_back(&c);
  if (matches.empty())
    for (const Candidate& c : candidates)
      if (c.label == saved.label) matches.push_back(&c);
  if (matches.empty()) {
    std::vector<std::string> labels;
    for (const Candidate& c : candidates)
      if (!c.indexed && std::find(labels.begin(), labels.end(), c.label) == labels.end())
        labels.push_back(c.label);
    r.Fail(fmt::format("no such label in the file; its labels: {}{}",
                       labels.empty() ? "none" : fmt::format("{}", fmt::join(labels, ", ")),
                       ", and E<branch>.<index> or C<branch>.<index> for any point"));
  }
  if (matches.size() > 1) {
    std::vector<std::string> choices;
    for (const Candidate* c : matches) choices.push_back(c->qualified);
    r.Fail(fmt::format("on several branches: say which, {}", fmt::join(choices, " or ")));
  }
  const Candidate& c = *matches.front();
  const json& branch = *c.branch;
  const json& entry = *c.entry;
  saved.kind = c.kind;
  saved.at.x = Eigen::Map<const Eigen::VectorXd>(info.DefaultStates().data(), info.state_count());
  saved.at.p =
      Eigen::Map<const Eigen::VectorXd>(info.DefaultParameters().data(), info.parameter_count());
  saved.at.u = Eigen::Map<const Eigen::VectorXd>(info.DefaultInputs().data(), info.input_count());
  r.ByName(r.Field(branch, "fixed_parameters"), info.parameters, "parameters", &saved.at.p);
  if (info.input_count() > 0)
    r.ByName(r.Field(branch, "inputs"), info.inputs, "inputs", &saved.at.u);
  if (entry.contains("type") && entry["type"].is_string()) saved.type = entry["type"];
  // The continuation parameter and its value at the point: "parameter" is
  // its name on a branch and on a normal form (with the value in "mu_c"),
  // its value on a point.
  const json& name = r.Field(branch, "parameter");
  if (!name.is_string()) r.Fail("the branch's \"parameter\" is not a name");
  saved.parameter = name.get<std::string>();
  const auto index = info.FindParameter(saved.parameter);
  if (!index) r.Fail(fmt::format("\"{}\" is not a parameter of the model", saved.parameter));
  saved.parameter_index = *index;
  const bool normal_form = entry.contains("mu_c");
  saved.at.p[*index] =
      r.Number(normal_form ? entry["mu_c"] : r.Field(entry, "parameter"), "the parameter value");
  if (c.kind == SavedPointKind::kOrbit) {
    if (!entry.contains("orbit"))
      r.Fail("the file holds no orbit for this point (written with --no-orbits?)");
    saved.orbit = ReadOrbit(r, entry["orbit"], info);
    saved.at.x = saved.orbit.nodes.col(0);
    if (const auto type = CyclePointTypeFromString(saved.type)) saved.orbit_type = *type;
  } else {
    r.ByName(r.Field(entry, "state"), info.states, "states", &saved.at.x);
  }
  return saved;
}

void LabelCycleSpecialPoints(nlohmann::json* cycle_branches) {
  std::map<std::string, int> counts;
  for (json& b : *cycle_branches) {
    if (!b.contains("special_points")) continue;
    for (json& sp : b["special_points"]) {
      const auto type = CyclePointTypeFromString(sp["type"].get<std::string>());
      if (!type) continue;
      const std::string prefix = CycleLabelPrefix(*type);
      sp["label"] = fmt::format("{}{}", prefix, ++counts[prefix]);
    }
  }
}

}  // namespace bifctl
