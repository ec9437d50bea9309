#include "bifctl/cli/app.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <ostream>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/bifurcation/sensitivity.hpp"
#include "bifctl/bifurcation/stationary.hpp"
#include "bifctl/continuation/continuation.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/io/atomic_file.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/model/builtin.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

using nlohmann::json;

// Options every analysis command shares.
struct CommonArgs {
  std::string model;
  std::vector<std::string> sets;
  std::vector<std::string> x0;
  std::vector<std::string> inputs;
  std::string json_path;
  std::string csv_path;
};

struct BranchArgs {
  std::string parameter;
  std::string from;
  std::string to;
  double ds = 0.01, ds_min = 1e-8, ds_max = 0.05;
  int max_steps = 2000;
  double max_norm = 1e6;
  bool no_detect = false;
  bool switch_branches = false;
  int every = 0;
};

void AddCommon(CLI::App* cmd, CommonArgs* a, bool csv) {
  cmd->add_option("MODEL", a->model,
                  "model file (.toml) or built-in name (hp115, lorenz, "
                  "brusselator)")
      ->required();
  cmd->add_option("--set", a->sets,
                  "override a parameter, name=value (angles also as 15deg)");
  cmd->add_option("--x0", a->x0, "initial guess of a state, name=value");
  cmd->add_option("--input", a->inputs, "constant control input, name=value");
  cmd->add_option("--json", a->json_path, "write the full result as JSON");
  if (csv) cmd->add_option("--csv", a->csv_path, "write the branch as CSV");
}

void AddBranch(CLI::App* cmd, BranchArgs* b, bool to_required) {
  cmd->add_option("--param", b->parameter, "continuation parameter")->required();
  cmd->add_option("--from", b->from, "start value (default: current value)");
  auto* to = cmd->add_option("--to", b->to, "end value");
  if (to_required) to->required();
  cmd->add_option("--ds", b->ds, "initial arclength step")->capture_default_str();
  cmd->add_option("--ds-min", b->ds_min, "minimum step")->capture_default_str();
  cmd->add_option("--ds-max", b->ds_max, "maximum step")->capture_default_str();
  cmd->add_option("--max-steps", b->max_steps, "maximum number of steps")
      ->capture_default_str();
  cmd->add_option("--max-norm", b->max_norm, "stop when |x| exceeds this")
      ->capture_default_str();
  cmd->add_flag("--no-detect", b->no_detect, "do not detect bifurcations");
  cmd->add_flag("--switch", b->switch_branches,
                "at each branch point, also continue the other branch");
  cmd->add_option("--every", b->every, "print every N-th point (default: ~30 rows)");
}

double Value(const std::string& text, const std::string& option) {
  if (auto v = ParseValue(text)) return *v;
  throw InputError(fmt::format("{}: '{}' is not a number (examples: 0.25, "
                               "-1e-3, 15deg)",
                               option, text));
}

struct Setup {
  ModelPtr model;
  OperatingPoint at;
};

Setup Prepare(const CommonArgs& a) {
  Setup s;
  s.model = LoadModel(a.model);
  const ModelInfo& info = s.model->info();
  s.at = OperatingPoint::Defaults(*s.model);
  for (const auto& text : a.sets) {
    const auto [name, value] = ParseAssignment(text, "--set");
    if (!info.FindParameter(name) && (info.FindState(name) || info.FindInput(name))) {
      throw InputError(fmt::format(
          "--set {}: '{}' is a {}, not a parameter (use {})", text, name,
          info.FindState(name) ? "state" : "input",
          info.FindState(name) ? "--x0" : "--input"));
    }
    s.at.p[info.ParameterIndex(name)] = value;
  }
  for (const auto& text : a.x0) {
    const auto [name, value] = ParseAssignment(text, "--x0");
    s.at.x[info.StateIndex(name)] = value;
  }
  for (const auto& text : a.inputs) {
    const auto [name, value] = ParseAssignment(text, "--input");
    s.at.u[info.InputIndex(name)] = value;
  }
  return s;
}

ContinuationOptions MakeOptions(const BranchArgs& b, double from, double to) {
  ContinuationOptions o;
  o.initial_step = b.ds;
  o.min_step = b.ds_min;
  o.max_step = b.ds_max;
  o.max_steps = b.max_steps;
  o.max_state_norm = b.max_norm;
  o.detect_bifurcations = !b.no_detect;
  o.parameter_min = std::min(from, to);
  o.parameter_max = std::max(from, to);
  o.direction = to >= from ? +1 : -1;
  std::string why;
  if (from == to) throw InputError("--from and --to must differ");
  if (!o.IsValid(&why)) throw InputError(why);
  return o;
}

// The main branch, and the secondary branches from its branch points.
std::vector<Branch> ComputeBranches(const Setup& s, const BranchArgs& b,
                                    int parameter, double* from_out) {
  OperatingPoint start = s.at;
  const double from = b.from.empty() ? start.p[parameter] : Value(b.from, "--from");
  const double to = Value(b.to, "--to");
  start.p[parameter] = from;
  *from_out = from;
  const ContinuationOptions options = MakeOptions(b, from, to);
  std::vector<Branch> branches;
  branches.push_back(Continue(s.model, start, parameter, options));
  if (b.switch_branches) {
    const Branch& main = branches.front();
    for (int index : std::vector<int>(main.special)) {
      if (main.points[index].type != PointType::kBranchPoint) continue;
      const Eigen::VectorXd t = BranchSwitchTangent(*s.model, main, index);
      OperatingPoint bp = branches.front().At(index);
      const int n = static_cast<int>(bp.x.size());
      for (int sign : {+1, -1}) {
        // Start a little off the branch point along the new tangent.
        OperatingPoint off = bp;
        const double h = 10 * options.initial_step;
        off.x += sign * h * t.head(n);
        off.p[parameter] += sign * h * t[n];
        if (off.p[parameter] < options.parameter_min ||
            off.p[parameter] > options.parameter_max)
          continue;
        ContinuationOptions o = options;
        try {
          branches.push_back(Continue(s.model, off, parameter, o,
                                      Eigen::VectorXd(sign * t)));
        } catch (const NumericalError&) {
          // A secondary branch that cannot start is reported as absent.
        }
      }
    }
  }
  return branches;
}

struct SpecialAnalysis {
  std::string text;
  json normal_forms = json::array();
  std::vector<HopfNormalForm> hopf;
};

SpecialAnalysis AnalyseSpecialPoints(const Model& model, const Branch& branch,
                                     int normalise, bool full_hopf,
                                     int* hopf_counter) {
  SpecialAnalysis a;
  const ModelInfo& info = model.info();
  int folds = 0, bps = 0;
  for (int index : branch.special) {
    const BranchPoint& p = branch.points[index];
    try {
      if (p.type == PointType::kHopf) {
        HopfOptions ho;
        ho.normalise_component = normalise;
        const HopfNormalForm h =
            ComputeHopfNormalForm(model, branch.At(index), branch.parameter, ho);
        const std::string label = fmt::format("HB{}", ++*hopf_counter);
        if (full_hopf) {
          a.text += "\n" + FormatHopf(info, h, label);
        } else {
          a.text += fmt::format("  {:<5} {} = {:.12g}  omega = {:.8g}  beta2 = {:.8g}  ({})\n",
                                label, h.parameter_name, h.mu_c, h.omega, h.beta2,
                                h.supercritical() ? "supercritical" : "subcritical");
        }
        json j = ToJson(info, h);
        j["label"] = label;
        j["index"] = index;
        a.normal_forms.push_back(j);
        a.hopf.push_back(h);
      } else if (p.type == PointType::kFold) {
        const FoldNormalForm f =
            ComputeFoldNormalForm(model, branch.At(index), branch.parameter, normalise);
        const std::string label = fmt::format("LP{}", ++folds);
        a.text += full_hopf ? "\n" + FormatFold(info, f, label)
                            : fmt::format("  {:<5} {} = {:.12g}  l Q0(r,r) = {:.8g}  l f_mu = {:.8g}\n",
                                          label, f.parameter_name, f.mu_c, f.l_q0_rr, f.l_f_mu);
        json j = ToJson(info, f);
        j["label"] = label;
        j["index"] = index;
        a.normal_forms.push_back(j);
      } else if (p.type == PointType::kBranchPoint) {
        const BranchPointNormalForm b =
            ComputeBranchPointNormalForm(model, branch, index, normalise);
        const std::string label = fmt::format("BP{}", ++bps);
        std::string coefficients = fmt::format("beta1 = {:.8g}", b.beta1);
        if (b.kind == BranchPointKind::kPitchfork)
          coefficients += fmt::format(", beta2 = {:.8g}", b.beta2);
        a.text += full_hopf ? "\n" + FormatBranchPoint(info, b, label)
                            : fmt::format("  {:<5} {} = {:.12g}  {}  {}\n", label,
                                          b.parameter_name, b.mu_c, ToString(b.kind),
                                          coefficients);
        json j = ToJson(info, b);
        j["label"] = label;
        j["index"] = index;
        a.normal_forms.push_back(j);
      }
    } catch (const NumericalError& e) {
      a.text += fmt::format("  {} at {} = {:.12g}: normal form not computed: {}\n",
                            ToString(p.type), branch.parameter_name, p.parameter,
                            e.what());
    }
  }
  return a;
}

void WriteOutputs(const CommonArgs& a, const json& j, const std::string& csv) {
  // Everything is computed before anything is written.
  if (!a.json_path.empty()) WriteFileAtomically(a.json_path, j.dump(2) + "\n");
  if (!a.csv_path.empty()) WriteFileAtomically(a.csv_path, csv);
}

int Normalise(const ModelInfo& info, const std::string& name) {
  return name.empty() ? 0 : info.StateIndex(name);
}

}  // namespace

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"bifctl: bifurcation analysis and bifurcation control design"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "bifctl 0.1.0");

  CommonArgs common;
  BranchArgs branch_args;
  std::string normalise;
  std::string hopf_at;
  bool no_sensitivity = false;

  auto* info_cmd = app.add_subcommand("info", "describe a model");
  info_cmd->add_option("MODEL", common.model, "model file or built-in name")->required();
  info_cmd->add_option("--json", common.json_path, "write the description as JSON");

  auto* eq_cmd = app.add_subcommand("equilibrium", "solve for an equilibrium by damped Newton");
  AddCommon(eq_cmd, &common, false);

  auto* cont_cmd = app.add_subcommand("continue", "continue a branch of equilibria in one parameter");
  AddCommon(cont_cmd, &common, true);
  AddBranch(cont_cmd, &branch_args, true);
  cont_cmd->add_option("--normalise", normalise, "state with r_k = 1 (default: first)");

  auto* hopf_cmd = app.add_subcommand(
      "hopf", "find Hopf points along a branch and compute their normal forms");
  AddCommon(hopf_cmd, &common, true);
  AddBranch(hopf_cmd, &branch_args, false);
  hopf_cmd->add_option("--at", hopf_at,
                       "refine a Hopf point near this parameter value instead "
                       "of continuing");
  hopf_cmd->add_option("--normalise", normalise, "state with r_k = 1 (default: first)");
  hopf_cmd->add_flag("--no-sensitivity", no_sensitivity,
                     "skip the table of sensitivities to every parameter");

  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      out << app.help();
      return 0;
    } catch (const CLI::CallForAllHelp&) {
      out << app.help("", CLI::AppFormatMode::All);
      return 0;
    } catch (const CLI::CallForVersion&) {
      out << "bifctl 0.1.0\n";
      return 0;
    } catch (const CLI::ParseError& e) {
      CLI::App* sub = app.get_subcommands().empty() ? &app : app.get_subcommands().front();
      err << "error: " << e.what() << "\n";
      if (sub != &app) err << "run 'bifctl " << sub->get_name() << " --help' for the options\n";
      return 2;
    }

    if (*info_cmd) {
      const ModelPtr model = LoadModel(common.model);
      out << FormatModel(*model);
      WriteOutputs(common, ToJson(model->info()), "");
      return 0;
    }
    const Setup s = Prepare(common);
    const ModelInfo& info = s.model->info();
    RequireFinite(*s.model, s.at, "at the starting point");

    if (*eq_cmd) {
      const EquilibriumResult e = SolveEquilibrium(*s.model, s.at);
      out << FormatEquilibrium(info, e);
      if (!e.converged()) {
        err << "error: " << e.message << "\n";
        return 1;
      }
      json j = {{"model", ToJson(info)}, {"equilibrium", ToJson(info, e)}};
      WriteOutputs(common, j, "");
      return 0;
    }

    const int parameter = info.ParameterIndex(branch_args.parameter);
    const int normalise_component = Normalise(info, normalise);

    if (*hopf_cmd && !hopf_at.empty()) {
      OperatingPoint at = s.at;
      at.p[parameter] = Value(hopf_at, "--at");
      HopfOptions ho;
      ho.normalise_component = normalise_component;
      const HopfNormalForm h = ComputeHopfNormalForm(*s.model, at, parameter, ho);
      out << FormatHopf(info, h, "HB1");
      json j = {{"model", ToJson(info)}, {"hopf_points", json::array({ToJson(info, h)})}};
      if (!no_sensitivity) {
        const auto rows = ComputeHopfSensitivities(*s.model, h, ho);
        out << "\n" << FormatSensitivity(h, rows);
        j["sensitivity"] = ToJson(rows);
      }
      WriteOutputs(common, j, "");
      return 0;
    }
    if (*hopf_cmd && branch_args.to.empty()) {
      throw InputError("hopf needs --to (continue from --from to --to) or --at "
                       "(refine near a value)");
    }

    double from = 0.0;
    const std::vector<Branch> branches =
        ComputeBranches(s, branch_args, parameter, &from);
    const bool full = static_cast<bool>(*hopf_cmd);
    out << FormatModel(*s.model).substr(0, FormatModel(*s.model).find('\n') + 1);
    json branch_json = json::array();
    int hopf_counter = 0;
    std::vector<HopfNormalForm> hopf_points;
    json normal_forms = json::array();
    std::string csv;
    for (size_t k = 0; k < branches.size(); ++k) {
      const Branch& b = branches[k];
      out << "\n" << (k == 0 ? "" : fmt::format("Secondary branch {}: ", k))
          << FormatBranch(info, b, branch_args.every);
      SpecialAnalysis a =
          AnalyseSpecialPoints(*s.model, b, normalise_component, full, &hopf_counter);
      if (!b.special.empty()) {
        out << (full ? "" : "\nSpecial points:\n") << a.text;
      } else {
        out << "  no bifurcation points on this branch\n";
      }
      json bj = ToJson(info, b);
      bj["normal_forms"] = a.normal_forms;
      branch_json.push_back(bj);
      for (auto& h : a.hopf) hopf_points.push_back(h);
      if (k == 0) csv = BranchToCsv(info, b);
    }
    json j = {{"model", ToJson(info)}, {"branches", branch_json}};
    if (full) {
      if (hopf_points.empty()) {
        out << fmt::format("\nNo Hopf point between {} = {} and {}.\n",
                           branch_args.parameter, from, branch_args.to);
      } else if (!no_sensitivity) {
        json sensitivity = json::array();
        for (const auto& h : hopf_points) {
          HopfOptions ho;
          ho.normalise_component = normalise_component;
          const auto rows = ComputeHopfSensitivities(*s.model, h, ho);
          out << "\n" << FormatSensitivity(h, rows);
          sensitivity.push_back(ToJson(rows));
        }
        j["sensitivity"] = sensitivity;
      }
    }
    WriteOutputs(common, j, csv);
    const Branch& main = branches.front();
    if (main.termination == ContinuationTermination::kStepTooSmall ||
        main.termination == ContinuationTermination::kSingular) {
      err << "error: the branch stopped early: " << main.message << "\n";
      return 1;
    }
    return 0;
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return 2;
  } catch (const NumericalError& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "error: internal: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace bifctl
