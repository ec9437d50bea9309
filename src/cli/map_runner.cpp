#include "bifctl/cli/map_runner.hpp"

#include <fmt/format.h>

#include <cmath>

#include "bifctl/cli/common.hpp"
#include "bifctl/io/twoparam_output.hpp"
#include "bifctl/io/twoparam_report.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

using nlohmann::json;

void AddMapOptions(CLI::App* cmd, MapArgs* args) {
  cmd->add_option("--map", args->spec,
                  "also the stability boundary in two parameters, NAME=LOW:HIGH: the "
                  "continuation's parameter over its range against NAME (open and closed loop)");
  cmd->add_option("--map-sweeps", args->sweeps,
                  "sweeps of the map, at evenly spaced values of its second parameter")
      ->capture_default_str()
      ->check(IsCount(1, 1000));
}

std::optional<MapRequest> ParseMapArgs(const ModelInfo& info, int first, double from, double to,
                                       const MapArgs& args) {
  if (args.spec.empty()) return std::nullopt;
  const size_t equals = args.spec.find('=');
  const size_t colon = args.spec.find(':', equals == std::string::npos ? 0 : equals);
  if (equals == std::string::npos || colon == std::string::npos)
    throw InputError(fmt::format("--map {}: expected NAME=LOW:HIGH", args.spec));
  MapRequest r;
  r.first = info.parameters.at(first).name;
  r.second = args.spec.substr(0, equals);
  if (info.ParameterIndex(r.second) == first)
    throw InputError(
        fmt::format("--map {}: the second parameter must differ from {}", args.spec, r.first));
  r.second_min = ParseOptionValue(args.spec.substr(equals + 1, colon - equals - 1), "--map");
  r.second_max = ParseOptionValue(args.spec.substr(colon + 1), "--map");
  if (!(r.second_min < r.second_max) || !std::isfinite(r.second_min) ||
      !std::isfinite(r.second_max))
    throw InputError(fmt::format("--map {}: LOW must be below HIGH, both finite", args.spec));
  r.first_min = std::min(from, to);
  r.first_max = std::max(from, to);
  if (!(r.first_min < r.first_max))
    throw InputError(fmt::format("--map needs a range of {} (--from below --to)", r.first));
  r.sweeps = args.sweeps;
  return r;
}

LoopMap ComputeLoopMap(const std::string& name, const ModelPtr& model, const OperatingPoint& start,
                       const MapRequest& request) {
  LoopMap m;
  m.name = name;
  m.info = model->info();
  BoundaryMapOptions options;
  options.curves.first_min = request.first_min;
  options.curves.first_max = request.first_max;
  options.curves.second_min = request.second_min;
  options.curves.second_max = request.second_max;
  options.sweeps = request.sweeps;
  // The sweeps' steps as `bifctl map`'s defaults (cli/twoparam_args.hpp).
  options.sweep.initial_step = 0.01;
  options.sweep.max_step = 0.05;
  options.sweep.max_steps = 2000;
  const ParameterPair pair{m.info.ParameterIndex(request.first),
                           m.info.ParameterIndex(request.second)};
  m.map = ComputeBoundaryMap(model, start, pair, options);
  m.ranges = SecondParameterRanges(m.map);
  return m;
}

namespace {

std::string Intervals(const std::string& name, const std::vector<ParameterInterval>& v) {
  std::string out;
  for (const ParameterInterval& i : v)
    out += fmt::format("{}[{:.10g}, {:.10g}]", out.empty() ? "" : ", ", i.low, i.high);
  return fmt::format("{} in {}", name, out);
}

json IntervalsJson(const std::vector<ParameterInterval>& v) {
  json out = json::array();
  for (const ParameterInterval& i : v) out.push_back({i.low, i.high});
  return out;
}

int HopfCurves(const BoundaryMap& map) {
  int n = 0;
  for (const TwoParameterCurve& c : map.curves) n += c.kind == CodimOneKind::kHopf;
  return n;
}

std::string RangesText(const MapRequest& r, const LoopMap& m) {
  if (HopfCurves(m.map) == 0) return "no Hopf curve in the box";
  std::string text;
  text += m.ranges.safe.empty() ? "never safe" : "safe for " + Intervals(r.second, m.ranges.safe);
  text += "; ";
  text += m.ranges.dangerous.empty() ? "never dangerous"
                                     : "dangerous for " + Intervals(r.second, m.ranges.dangerous);
  auto same = [](const std::vector<ParameterInterval>& a, const std::vector<ParameterInterval>& b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k)
      if (a[k].low != b[k].low || a[k].high != b[k].high) return false;
    return true;
  };
  if (!m.ranges.dangerous.empty() && !m.ranges.safe.empty() &&
      !same(m.ranges.safe, m.ranges.safe_only))
    text += m.ranges.safe_only.empty()
                ? "; safe only: nowhere"
                : "; safe only for " + Intervals(r.second, m.ranges.safe_only);
  return text;
}

std::vector<std::string> Labels(const BoundaryMap& map) {
  std::vector<std::string> labels;
  for (size_t k = 0; k < map.curves.size(); ++k)
    labels.push_back(fmt::format("{} curve {}", ToString(map.curves[k].kind), k + 1));
  return labels;
}

}  // namespace

std::string FormatLoopMaps(const MapRequest& r, const std::vector<LoopMap>& maps) {
  std::string out =
      fmt::format("stability boundary in ({}, {}) over {:.10g} .. {:.10g} x {:.10g} .. {:.10g}:\n",
                  r.first, r.second, r.first_min, r.first_max, r.second_min, r.second_max);
  for (const LoopMap& m : maps) {
    int points = 0;
    for (const TwoParameterCurve& c : m.map.curves) points += static_cast<int>(c.codim2.size());
    const size_t curves = m.map.curves.size();
    out += fmt::format("  {}: {} curve{}, {} codimension-two point{}; {}\n", m.name, curves,
                       curves == 1 ? "" : "s", points, points == 1 ? "" : "s", RangesText(r, m));
  }
  return out;
}

json ToJson(const MapRequest& r, const std::vector<LoopMap>& maps) {
  json out = {
      {"parameters", {r.first, r.second}},
      {"box", {{r.first, {r.first_min, r.first_max}}, {r.second, {r.second_min, r.second_max}}}},
      {"maps", json::array()}};
  for (const LoopMap& m : maps) {
    const std::vector<std::string> labels = Labels(m.map);
    json curves = json::array();
    for (size_t k = 0; k < m.map.curves.size(); ++k)
      curves.push_back(ToJson(m.info, m.map.curves[k], labels[k]));
    out["maps"].push_back({{"name", m.name},
                           {"curves", curves},
                           {"safe", IntervalsJson(m.ranges.safe)},
                           {"dangerous", IntervalsJson(m.ranges.dangerous)},
                           {"safe_only", IntervalsJson(m.ranges.safe_only)},
                           {"notes", m.map.notes}});
  }
  return out;
}

ReportSection LoopMapsSection(const MapRequest& r, const std::vector<LoopMap>& maps) {
  ReportSection s{
      "two-parameter", fmt::format("Stability boundary in ({}, {})", r.first, r.second), {}};
  std::string text = fmt::format(
      "Every fold and Hopf curve through {} = {:.6g} .. {:.6g} and {} = {:.6g} .. {:.6g} "
      "(sweeps in {} at {} values of {}, then continued), Hopf curves split at their generalised "
      "Hopf points into safe (supercritical) and dangerous (subcritical) stretches.",
      r.first, r.first_min, r.first_max, r.second, r.second_min, r.second_max, r.first, r.sweeps,
      r.second);
  for (const LoopMap& m : maps) text += fmt::format(" {}: {}.", m.name, RangesText(r, m));
  s.blocks.push_back(ReportParagraph{text});
  std::vector<TwoParameterPicture> pictures;
  for (const LoopMap& m : maps)
    pictures.push_back({maps.size() > 1 ? m.name : "", m.map.curves, {}});
  s.blocks.push_back(TwoParameterDiagramPlot(pictures, "two-parameter-diagram"));
  for (const TwoParameterPicture& p : pictures) s.blocks.push_back(CodimTwoTable(p));
  return s;
}

}  // namespace bifctl
