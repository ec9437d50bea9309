#include "bifctl/simulate/basin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"
#include "bifctl/simulate/ensemble.hpp"

namespace bifctl {

namespace {

// What a run's end says about where it went, compactly.
struct Outcome {
  SteadyState steady;
  double t_final = 0.0;
  std::string event;  // the event that stopped it
};

bool SameAttractor(const SteadyState& a, const SteadyState& b, double tolerance) {
  if (a.kind != b.kind) return false;
  if (a.kind == SteadyStateKind::kEquilibrium) {
    for (int i = 0; i < a.equilibrium.size(); ++i)
      if (std::abs(a.equilibrium[i] - b.equilibrium[i]) >
          tolerance * std::max(1.0, std::abs(b.equilibrium[i])))
        return false;
    return true;
  }
  if (a.kind == SteadyStateKind::kPeriodic) {
    if (std::abs(a.period - b.period) > tolerance * b.period) return false;
    const double scale = std::max((b.maximum - b.minimum).maxCoeff(), 1e-300);
    return (a.minimum - b.minimum).cwiseAbs().maxCoeff() <= tolerance * scale &&
           (a.maximum - b.maximum).cwiseAbs().maxCoeff() <= tolerance * scale;
  }
  return true;
}

}  // namespace

BasinAxis ParseBasinAxis(const ModelInfo& info, const std::string& text, bool count_required,
                         const std::string& option) {
  const std::string usage = count_required ? "name=lower:upper:count" : "name=lower:upper";
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format("{} expects {}, got '{}'", option, usage, text));
  BasinAxis axis;
  axis.name = text.substr(0, eq);
  if (!info.FindState(axis.name) && info.FindParameter(axis.name))
    throw InputError(fmt::format("{} {}: '{}' is a parameter; the axes of a basin are states",
                                 option, text, axis.name));
  axis.state = info.StateIndex(axis.name);
  std::vector<std::string> parts;
  std::string rest = text.substr(eq + 1);
  for (size_t start = 0;;) {
    const size_t colon = rest.find(':', start);
    parts.push_back(
        rest.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != (count_required ? 3u : 2u) && !(parts.size() == 3 && !count_required))
    throw InputError(fmt::format("{} {}: expected {}", option, text, usage));
  const auto lower = ParseValue(parts[0]), upper = ParseValue(parts[1]);
  if (!lower || !upper)
    throw InputError(
        fmt::format("{} {}: '{}' is not a number", option, text, lower ? parts[1] : parts[0]));
  axis.lower = *lower;
  axis.upper = *upper;
  if (parts.size() == 3) {
    char* end = nullptr;
    const long count = std::strtol(parts[2].c_str(), &end, 10);
    if (end == parts[2].c_str() || *end != '\0')
      throw InputError(
          fmt::format("{} {}: the point count '{}' is not a whole number", option, text, parts[2]));
    if (count <= 0)
      throw InputError(
          fmt::format("{} {}: a grid with {} points; it needs at least one", option, text, count));
    if (count > 100000)
      throw InputError(
          fmt::format("{} {}: {} points on one axis is more than 100000", option, text, count));
    axis.count = static_cast<int>(count);
  }
  if (axis.upper < axis.lower)
    throw InputError(fmt::format("{} {}: the upper end is below the lower end", option, text));
  if (axis.upper == axis.lower && axis.count > 1)
    throw InputError(fmt::format("{} {}: {} points on an empty range", option, text, axis.count));
  return axis;
}

bool BasinOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (axes.empty() || axes.size() > 2) return fail("a basin needs one or two axes (--grid)");
  if (axes.size() == 2 && axes[0].state == axes[1].state)
    return fail(fmt::format("both axes are '{}'", axes[0].name));
  if (random_samples < 0) return fail("the number of random samples must not be negative");
  if (random_samples > 0) {
    if (random_samples > 4000000) return fail("more than 4 million samples");
    for (const auto& a : axes)
      if (!(a.upper > a.lower)) return fail(fmt::format("axis '{}' has an empty range", a.name));
  } else {
    int64_t total = 1;
    for (const auto& a : axes) {
      if (a.count <= 0)
        return fail(fmt::format("axis '{}' has no grid points (name=lower:upper:count)", a.name));
      total *= a.count;
    }
    if (total > 4000000)
      return fail(fmt::format("a grid of {} points is more than 4 million", total));
  }
  if (!(cluster_tolerance > 0) || !(cluster_tolerance < 1))
    return fail("the cluster tolerance must be in (0, 1)");
  return true;
}

BasinResult ComputeBasin(const SimulationProblem& base, const SimulationOptions& options,
                         const BasinOptions& basin, const std::function<void(int64_t)>& progress) {
  std::string why;
  if (!basin.IsValid(&why)) throw InputError(why);
  SimulationOptions run_options = options;
  run_options.stop_when_settled = true;
  run_options.record_samples = false;
  if (!run_options.IsValid(&why)) throw InputError(why);

  BasinResult result;
  result.axes = basin.axes;
  result.random = basin.random_samples > 0;
  const bool two = basin.axes.size() == 2;
  if (result.random) {
    std::mt19937_64 rng(basin.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    result.points.resize(basin.random_samples);
    for (auto& p : result.points) {
      const BasinAxis& a = basin.axes[0];
      p.a = a.lower + (a.upper - a.lower) * unit(rng);
      if (two) {
        const BasinAxis& b = basin.axes[1];
        p.b = b.lower + (b.upper - b.lower) * unit(rng);
      }
    }
  } else {
    const int na = basin.axes[0].count, nb = two ? basin.axes[1].count : 1;
    result.points.resize(static_cast<size_t>(na) * nb);
    for (int j = 0; j < nb; ++j)
      for (int i = 0; i < na; ++i) {
        BasinPoint& p = result.points[static_cast<size_t>(j) * na + i];
        p.a = basin.axes[0].Value(i);
        if (two) p.b = basin.axes[1].Value(j);
      }
  }

  const int64_t count = static_cast<int64_t>(result.points.size());
  // What every point keeps (its outcome with the verdict's vectors and
  // message, its statistics, its place in the map) must fit into the
  // budget; the runs at the same time share the rest.
  const double n = base.start.x.size();
  const double per_point = sizeof(BasinPoint) + sizeof(Outcome) + sizeof(SimulationStats) +
                           6 * HeapBlockBytes(16 * n) + HeapBlockBytes(120);
  const double kept = static_cast<double>(count) * per_point;
  if (!options.max_memory.Fits(kept))
    throw InputError(fmt::format(
        "the basin's {} initial conditions keep about {}, more than the memory budget of {}: "
        "fewer points",
        count, FormatBytes(kept), FormatBytes(options.max_memory.bytes())));
  run_options.max_memory = options.max_memory.Less(kept).Share(
      1.0 / static_cast<double>(
                std::max<int64_t>(1, std::min<int64_t>(ThreadCount(basin.threads), count))));
  std::vector<Outcome> outcomes(count);
  std::vector<SimulationStats> stats(count);
  ParallelFor(
      count, basin.threads,
      [&](int64_t k) {
        SimulationProblem problem = base;
        problem.start.x[basin.axes[0].state] = result.points[k].a;
        if (two) problem.start.x[basin.axes[1].state] = result.points[k].b;
        SimulationResult r = Simulate(problem, run_options);
        outcomes[k].steady = std::move(r.steady_state);
        outcomes[k].t_final = r.t_final;
        if (r.termination == SimulationTermination::kStoppedByEvent && !r.events.empty())
          outcomes[k].event = r.events.back().name;
        stats[k] = r.stats;
      },
      progress);

  // Classes in order of first appearance.
  std::map<std::string, int> named;
  int equilibria = 0, orbits = 0;
  for (int64_t k = 0; k < count; ++k) {
    const Outcome& o = outcomes[k];
    const SteadyStateKind kind = o.steady.kind;
    int label = -1;
    if (kind == SteadyStateKind::kEquilibrium || kind == SteadyStateKind::kPeriodic) {
      for (size_t c = 0; c < result.classes.size(); ++c) {
        if (SameAttractor(o.steady, result.classes[c].representative, basin.cluster_tolerance)) {
          label = static_cast<int>(c);
          break;
        }
      }
      if (label < 0) {
        BasinClass c;
        c.kind = kind;
        c.label = kind == SteadyStateKind::kEquilibrium ? fmt::format("E{}", ++equilibria)
                                                        : fmt::format("P{}", ++orbits);
        c.representative = o.steady;
        result.classes.push_back(std::move(c));
        label = static_cast<int>(result.classes.size()) - 1;
      }
    } else {
      const std::string name =
          kind == SteadyStateKind::kStopped ? "stopped:" + o.event : ToString(kind);
      auto it = named.find(name);
      if (it == named.end()) {
        BasinClass c;
        c.kind = kind;
        c.label = name;
        c.representative = o.steady;
        result.classes.push_back(std::move(c));
        it = named.emplace(name, static_cast<int>(result.classes.size()) - 1).first;
      }
      label = it->second;
    }
    BasinPoint& p = result.points[k];
    p.label = label;
    p.t_final = o.t_final;
    p.period = kind == SteadyStateKind::kPeriodic ? o.steady.period : 0.0;
    ++result.classes[label].count;
    result.stats.accepted_steps += stats[k].accepted_steps;
    result.stats.rejected_steps += stats[k].rejected_steps;
    result.stats.rhs_evaluations += stats[k].rhs_evaluations;
    result.stats.jacobian_evaluations += stats[k].jacobian_evaluations;
  }
  for (auto& c : result.classes) c.fraction = static_cast<double>(c.count) / count;

  // Boundary.
  auto add = [&](const BasinPoint& p, const BasinPoint& q) {
    result.boundary.push_back({0.5 * (p.a + q.a), 0.5 * (p.b + q.b), p.label, q.label});
  };
  if (!result.random) {
    const int na = basin.axes[0].count, nb = two ? basin.axes[1].count : 1;
    for (int j = 0; j < nb; ++j)
      for (int i = 0; i < na; ++i) {
        const BasinPoint& p = result.points[static_cast<size_t>(j) * na + i];
        if (i + 1 < na) {
          const BasinPoint& q = result.points[static_cast<size_t>(j) * na + i + 1];
          if (q.label != p.label) add(p, q);
        }
        if (j + 1 < nb) {
          const BasinPoint& q = result.points[static_cast<size_t>(j + 1) * na + i];
          if (q.label != p.label) add(p, q);
        }
      }
  } else {
    const double wa = basin.axes[0].upper - basin.axes[0].lower;
    const double wb = two ? basin.axes[1].upper - basin.axes[1].lower : 1.0;
    std::set<std::pair<int64_t, int64_t>> pairs;
    for (int64_t i = 0; i < count; ++i) {
      int64_t nearest = -1;
      double best = INFINITY;
      for (int64_t j = 0; j < count; ++j) {
        if (j == i) continue;
        const double da = (result.points[i].a - result.points[j].a) / wa;
        const double db = two ? (result.points[i].b - result.points[j].b) / wb : 0.0;
        const double d = da * da + db * db;
        if (d < best) best = d, nearest = j;
      }
      if (nearest >= 0 && result.points[nearest].label != result.points[i].label &&
          pairs.insert({std::min(i, nearest), std::max(i, nearest)}).second)
        add(result.points[i], result.points[nearest]);
    }
  }
  return result;
}

std::string BasinToCsv(const BasinResult& r) {
  const bool two = r.axes.size() == 2;
  std::string csv = fmt::format("index,{}{},class,kind,t_final,period\n", r.axes[0].name,
                                two ? "," + r.axes[1].name : "");
  for (size_t k = 0; k < r.points.size(); ++k) {
    const BasinPoint& p = r.points[k];
    const BasinClass& c = r.classes[p.label];
    csv += fmt::format("{},{:.12g}{},{},{},{:.10g},{:.10g}\n", k, p.a,
                       two ? fmt::format(",{:.12g}", p.b) : "", c.label, ToString(c.kind),
                       p.t_final, p.period);
  }
  return csv;
}

std::string BasinBoundaryToCsv(const BasinResult& r) {
  const bool two = r.axes.size() == 2;
  std::string csv =
      fmt::format("{}{},class_a,class_b\n", r.axes[0].name, two ? "," + r.axes[1].name : "");
  for (const auto& b : r.boundary)
    csv += fmt::format("{:.12g}{},{},{}\n", b.a, two ? fmt::format(",{:.12g}", b.b) : "",
                       r.classes[b.label_a].label, r.classes[b.label_b].label);
  return csv;
}

}  // namespace bifctl
