#include "bifctl/cli/cycle_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "bifctl/cycles/cycle_start.hpp"
#include "bifctl/cycles/mesh_adaptation.hpp"
#include "bifctl/io/cycle_json.hpp"
#include "bifctl/io/cycle_text.hpp"
#include "bifctl/io/progress.hpp"
#include "bifctl/limits/paths.hpp"
#include "bifctl/limits/utf8.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_file.hpp"
#include "bifctl/model/input_files.hpp"

namespace bifctl {

void AddCycleOptions(CLI::App* cmd, CycleArgs* a) {
  constexpr long long kMaxInt = std::numeric_limits<int>::max();
  cmd->add_option("--ntst", a->ntst, "mesh intervals of the periodic orbits")
      ->capture_default_str()
      ->check(IsCount(2, kMaxCycleIntervals));
  // Checked by CycleOptions::IsValid, which names NCOL and its range.
  cmd->add_option("--ncol", a->ncol, "Gauss collocation points per interval (2..7)")
      ->capture_default_str();
  cmd->add_option("--adapt", a->adapt, "re-equidistribute the mesh every N steps (0: fixed)")
      ->capture_default_str()
      ->check(IsCount(0, kMaxInt));
  cmd->add_option("--cycle-ds", a->ds, "initial arclength step of the orbit branch")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--cycle-ds-min", a->ds_min, "minimum step")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--cycle-ds-max", a->ds_max, "maximum step")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--cycle-steps", a->max_steps, "maximum steps per orbit branch")
      ->capture_default_str()
      ->check(IsCount(1, kMaxInt));
  cmd->add_option("--cycle-tol", a->tolerance,
                  "Newton tolerance: relative change of the unknowns (also of the --curve curves)")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--locate-tol", a->locate_tolerance,
                  "special points located to this fraction of the step (AUTO's EPSS)")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--period-weight", a->period_weight,
                  "weight of the period in the arclength (AUTO's THL(11), default 0)")
      ->capture_default_str()
      ->check(IsNonNegative());
  cmd->add_option("--max-period-ratio", a->max_period_ratio,
                  "stop when the period grows beyond this many times the first one")
      ->capture_default_str()
      ->check(IsPositive());
  cmd->add_option("--uz", a->user_values, "also output the orbits at these parameter values");
  cmd->add_flag("--switch-pd", a->switch_doubling,
                "at each period doubling, continue the doubled branch too");
  cmd->add_option("--max-doublings", a->max_doublings, "depth of --switch-pd")
      ->capture_default_str()
      ->check(IsCount(0, 20));
  cmd->add_flag("--no-orbits", a->no_orbits, "leave the orbits out of the JSON");
  cmd->add_flag("--no-cycle-detect", a->no_detect, "do not detect cycle bifurcations");
  cmd->add_option("--cycle-every", a->every, "print every N-th orbit (default: about 30 rows)")
      ->check(IsCount(0, kMaxInt));
}

CycleOptions MakeCycleOptions(const CycleArgs& a, int state_count, double from, double to) {
  CycleOptions o;
  o.ntst = a.ntst;
  o.ncol = a.ncol;
  o.adapt_every = a.adapt;
  o.initial_step = a.ds;
  o.min_step = a.ds_min;
  o.max_step = a.ds_max;
  o.max_steps = a.max_steps;
  o.newton_tolerance = a.tolerance;
  o.locate_tolerance = a.locate_tolerance;
  o.period_weight = a.period_weight;
  o.max_period_ratio = a.max_period_ratio;
  o.detect_bifurcations = !a.no_detect;
  o.keep_orbits = a.keep_orbits;
  o.parameter_min = std::min(from, to);
  o.parameter_max = std::max(from, to);
  o.direction = to >= from ? +1 : -1;
  for (const auto& text : a.user_values) o.user_values.push_back(ParseOptionValue(text, "--uz"));
  o.max_memory = MemoryBudgetFromOption(a.max_memory).Share(1.0 / (1.0 + a.output_cost));
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  try {
    CheckCycleOptions(state_count, o);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}; {}", e.reason(), MemoryBudgetHint(a.max_memory)));
  }
  return o;
}

namespace {

// ContinueCycles() with a progress bar on `progress` when given: the share
// of the step budget used, or of the way from the start to the parameter
// bound it heads for, whichever is further.
CycleBranch ContinueCyclesWithProgress(const Setup& s, int parameter, const CycleStart& start,
                                       const CycleOptions& options, std::ostream* progress) {
  if (progress == nullptr) return ContinueCycles(s.model, s.at, parameter, start, options);
  constexpr int64_t kUnits = 1000;
  ProgressBar bar(*progress, "orbits", kUnits, true);
  CycleContinuation run(s.model, s.at, parameter, start, options);
  const double from =
      run.branch().points.empty() ? s.at.p[parameter] : run.branch().points.front().parameter;
  int64_t done = 0;
  while (!run.done()) {
    run.Step();
    const CycleBranch& branch = run.branch();
    double fraction = static_cast<double>(branch.points.size()) / options.max_steps;
    if (!branch.points.empty()) {
      const double mu = branch.points.back().parameter;
      const double bound = mu >= from ? options.parameter_max : options.parameter_min;
      if (std::isfinite(bound) && bound != from)
        fraction = std::max(fraction, (mu - from) / (bound - from));
    }
    done = std::max(done, static_cast<int64_t>(std::clamp(fraction, 0.0, 1.0) * kUnits));
    bar.Update(done);
  }
  bar.Finish();
  return run.TakeBranch();
}

// Runs one branch and, with --switch-pd, the doubled branches of its PD
// points, and with --switch the other branches through its branch points
// of cycles (breadth first; the branches switched to at a BP do not switch
// again), appending everything to the report.
//
// `starts` begin the run; when they are the two sides of a branch point
// (`branch_point`: its OrbitSignature), they are treated as switched
// branches from it.
void RunWithSwitches(const Setup& s, int parameter, std::vector<CycleStart> starts,
                     const CycleArgs& args, CycleOptions options, CycleReport* report,
                     const Eigen::VectorXd* branch_point = nullptr) {
  const ModelInfo& info = s.model->info();
  struct Pending {
    CycleStart start;
    CycleOptions options;
    int depth = 0;
    // Switched to at a branch point: compared with the other switched
    // branches, and not switched again at branch points.
    bool from_branch_point = false;
    Eigen::VectorXd branch_point;  // the OrbitSignature of that point
    bool switch_at_branch_points = true;
  };
  std::vector<Pending> queue;
  for (CycleStart& start : starts) {
    Pending job{std::move(start), options};
    if (branch_point != nullptr) {
      job.from_branch_point = true;
      job.branch_point = *branch_point;
      job.switch_at_branch_points = false;
    }
    queue.push_back(std::move(job));
  }
  struct Switched {
    size_t index;                  // into report->branches
    Eigen::VectorXd branch_point;  // where it started
  };
  std::vector<Switched> switched;
  // The branches switched to at branch points: one that passes through
  // another branch point already holds the branch through it, and a closed
  // one from the same point holds its other side too. "Through": a point
  // of the branch is nearer to it than to that point's neighbours
  // (OrbitSignature).
  auto passes = [](const CycleBranch& b, const Eigen::VectorXd& point) {
    for (size_t k = 0; k < b.points.size(); ++k) {
      const Eigen::VectorXd here = OrbitSignature(b.points[k]);
      if (here.size() != point.size()) return false;
      double step = 0;
      if (k > 0) step = std::max(step, (here - OrbitSignature(b.points[k - 1])).norm());
      if (k + 1 < b.points.size())
        step = std::max(step, (here - OrbitSignature(b.points[k + 1])).norm());
      if ((here - point).norm() <= step) return true;
    }
    return false;
  };

  const int n = info.state_count();
  for (size_t q = 0; q < queue.size(); ++q) {
    Pending job = queue[q];
    if (job.from_branch_point) {
      const CycleBranch* covered = nullptr;
      for (const Switched& k : switched) {
        const CycleBranch& b = report->branches[k.index];
        const bool same_start =
            k.branch_point.size() == job.branch_point.size() && k.branch_point == job.branch_point;
        if (same_start ? b.termination == CycleTermination::kClosed : passes(b, job.branch_point))
          covered = &b;
      }
      if (covered != nullptr) {
        report->text += fmt::format(
            "\nPeriodic orbits from {}: not computed again: the branch from {} goes through "
            "this point, and this branch is part of it\n",
            job.start.origin, covered->origin);
        continue;
      }
    }
    // The branches share the budget: each gets what the earlier ones left.
    job.options.max_memory = options.max_memory.Less(report->held_bytes);
    if (!job.options.max_memory.Fits(
            EstimateCycleMemory(n, job.options) +
            CyclePointBytes(n, job.options.ntst, job.options.ncol, true))) {
      report->text += fmt::format(
          "\nPeriodic orbits from {}: not computed: the memory budget is spent ({} of {} kept by "
          "the branches before it; NTST {} needs {})\n",
          job.start.origin, FormatBytes(report->held_bytes),
          FormatBytes(options.max_memory.bytes()), job.options.ntst,
          FormatBytes(EstimateCycleMemory(n, job.options)));
      report->failed = true;
      continue;
    }
    CycleBranch branch;
    try {
      branch = ContinueCyclesWithProgress(s, parameter, job.start, job.options, args.progress);
    } catch (const NumericalError& e) {
      report->text +=
          fmt::format("\nPeriodic orbits from {}: not computed: {}\n", job.start.origin, e.what());
      report->failed = true;
      continue;
    }
    report->text += "\n" + FormatCycleBranch(info, branch, args.every);
    if (branch.termination == CycleTermination::kStepTooSmall ||
        branch.termination == CycleTermination::kMemoryLimit)
      report->failed = true;
    if (branch.termination == CycleTermination::kMemoryLimit)
      report->text += "  " + MemoryBudgetHint(args.max_memory) + "\n";
    report->held_bytes += branch.StoredBytes();
    if (args.switch_doubling && job.depth < args.max_doublings) {
      for (int index : branch.special) {
        if (branch.points[index].type != CyclePointType::kPeriodDoubling) continue;
        CycleOptions doubled = job.options;
        doubled.ntst = 2 * job.options.ntst;  // the doubled orbit keeps its resolution
        if (doubled.ntst > kMaxCycleIntervals ||
            !options.max_memory.Fits(EstimateCycleMemory(n, doubled))) {
          report->text += fmt::format(
              "  no switch at PD {} = {:.10g}: the doubled orbit's mesh (NTST {}) needs {}, more "
              "than the memory budget of {}\n",
              branch.parameter_name, branch.points[index].parameter, doubled.ntst,
              FormatBytes(EstimateCycleMemory(n, doubled)),
              FormatBytes(options.max_memory.bytes()));
          report->failed = true;
          continue;
        }
        try {
          Pending child{StartFromPeriodDoubling(*s.model, branch, index, doubled), doubled,
                        job.depth + 1};
          child.switch_at_branch_points = job.switch_at_branch_points;
          queue.push_back(std::move(child));
        } catch (const NumericalError& e) {
          report->text += fmt::format("  no switch at PD {} = {:.10g}: {}\n", branch.parameter_name,
                                      branch.points[index].parameter, e.what());
        }
      }
    }
    if (args.switch_branch_points && job.switch_at_branch_points) {
      for (int index : branch.special) {
        if (branch.points[index].type != CyclePointType::kBranchPoint) continue;
        try {
          for (CycleStart& other :
               StartsFromCycleBranchPoint(*s.model, branch, index, job.options)) {
            Pending side{std::move(other),
                         job.options,
                         job.depth,
                         true,
                         OrbitSignature(branch.points[index]),
                         false};
            queue.push_back(std::move(side));
          }
        } catch (const NumericalError& e) {
          report->text += fmt::format("  no switch at BP {} = {:.10g}: {}\n", branch.parameter_name,
                                      branch.points[index].parameter, e.what());
        }
      }
    }
    if (args.with_json) report->json.push_back(ToJson(info, branch, !args.no_orbits));
    if (job.from_branch_point) switched.push_back({report->branches.size(), job.branch_point});
    report->branches.push_back(std::move(branch));
  }
}

}  // namespace

CycleReport ContinueCyclesFromHopfPoints(const Setup& s, int parameter,
                                         const std::vector<HopfNormalForm>& hopf_points,
                                         const std::vector<std::string>& labels,
                                         const CycleArgs& args, double from, double to) {
  CycleReport report;
  const CycleOptions options = MakeCycleOptions(args, s.model->info().state_count(), from, to);
  for (size_t k = 0; k < hopf_points.size(); ++k) {
    const HopfNormalForm& h = hopf_points[k];
    CycleStart start = StartFromHopf(*s.model, h, options);
    start.origin = fmt::format("{} ({} = {:.10g}, {})", k < labels.size() ? labels[k] : "HB",
                               h.parameter_name, h.mu_c, h.ShortVerdict());
    Setup at_hopf = s;
    at_hopf.at = h.point;
    RunWithSwitches(at_hopf, parameter, {std::move(start)}, args, options, &report);
  }
  return report;
}

CycleReport ContinueCyclesFromSavedOrbit(const Setup& s, int parameter, const SavedPoint& saved,
                                         const CycleArgs& args, double from, double to) {
  CycleReport report;
  CycleOptions options = MakeCycleOptions(args, s.model->info().state_count(), from, to);
  // The saved orbit as a branch of one point, at the parameter values of
  // the new run.
  CycleBranch branch;
  branch.parameter = parameter;
  branch.parameter_name = s.model->info().parameters[parameter].name;
  branch.base = s.at;
  // On the mesh of this run (NTST, NCOL of its options, which the memory
  // budget has accepted), whatever the file's mesh was.
  CyclePoint point;
  point.orbit = saved.orbit;
  if (point.orbit.ncol != options.ncol)
    point.orbit = Remesh(point.orbit, point.orbit.mesh, options.ncol);
  point.orbit = Remesh(point.orbit, EquidistributedMesh(point.orbit, options.ntst));
  point.parameter = s.at.p[parameter];
  point.measures = MeasureOrbit(point.orbit);
  branch.points.push_back(std::move(point));
  std::vector<CycleStart> starts;
  if (saved.orbit_type == CyclePointType::kPeriodDoubling) {
    options.ntst = 2 * options.ntst;  // the doubled orbit keeps its resolution
    CheckCycleOptions(s.model->info().state_count(), options);
    starts.push_back(StartFromPeriodDoubling(*s.model, branch, 0, options));
  } else if (saved.orbit_type == CyclePointType::kBranchPoint) {
    starts = StartsFromCycleBranchPoint(*s.model, branch, 0, options);
  } else {
    starts.push_back(StartFromOrbit(s.at, parameter, saved.orbit, options));
  }
  for (CycleStart& start : starts)
    start.origin = fmt::format("{}: {}", saved.Describe(), start.origin);
  // Both sides of a branch point in one run: a closed loop is computed once.
  const Eigen::VectorXd signature = OrbitSignature(branch.points.front());
  RunWithSwitches(s, parameter, std::move(starts), args, options, &report,
                  saved.orbit_type == CyclePointType::kBranchPoint ? &signature : nullptr);
  return report;
}

CycleReport ContinueCyclesFromOrbitFile(const Setup& s, int parameter, const std::string& path,
                                        const CycleArgs& args, double from, double to) {
  const ModelInfo& info = s.model->info();
  std::istringstream in(ReadInputFile(path, "orbit file"));
  std::string line;
  std::vector<std::string> header;
  int line_number = 0;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (const auto at = FindInvalidUtf8(line))
      throw InputError(SourceLocation{path, line_number, static_cast<int>(*at) + 1},
                       "not valid UTF-8 text", EscapeInvalidUtf8(line));
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      cell.erase(0, cell.find_first_not_of(" \t\r"));
      cell.erase(cell.find_last_not_of(" \t\r") + 1);
      cells.push_back(cell);
    }
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::vector<double> values;
    for (const auto& c : cells) {
      try {
        values.push_back(std::stod(c));
      } catch (const std::exception&) {
        throw InputError(SourceLocation{path, line_number, 0},
                         fmt::format("'{}' is not a number", c));
      }
    }
    if (values.size() != header.size())
      throw InputError(SourceLocation{path, line_number, 0},
                       fmt::format("{} values for {} columns", values.size(), header.size()));
    rows.push_back(values);
  }
  if (header.empty() || (header[0] != "t" && header[0] != "time"))
    throw InputError(
        fmt::format("--orbit {}: the first column must be the time ('t' or 'time')", path));
  const int n = info.state_count();
  std::vector<int> column(n, -1);
  for (size_t c = 1; c < header.size(); ++c) {
    if (auto k = info.FindState(header[c])) column[*k] = static_cast<int>(c);
  }
  for (int k = 0; k < n; ++k) {
    if (column[k] < 0)
      throw InputError(
          fmt::format("--orbit {}: no column for the state '{}'", path, info.states[k].name));
  }
  Eigen::VectorXd times(rows.size());
  Eigen::MatrixXd states(n, rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    times[r] = rows[r][0];
    for (int k = 0; k < n; ++k) states(k, r) = rows[r][column[k]];
  }
  const CycleOptions options = MakeCycleOptions(args, n, from, to);
  const PeriodicOrbit orbit = OrbitFromTimeSeries(times, states, options.ntst, options.ncol);
  CycleStart start = StartFromOrbit(s.at, parameter, orbit, options);
  start.origin = fmt::format("the orbit in {} (period {:.8g}) at {} = {:.10g}", path, orbit.period,
                             info.parameters[parameter].name, s.at.p[parameter]);
  CycleReport report;
  RunWithSwitches(s, parameter, {std::move(start)}, args, options, &report);
  return report;
}

}  // namespace bifctl
