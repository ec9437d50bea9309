#include "bifctl/control/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/control/closed_loop.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

std::string ToString(TermKind t) {
  switch (t) {
    case TermKind::kLinear:
      return "linear";
    case TermKind::kQuadratic:
      return "quadratic";
    case TermKind::kCubic:
      return "cubic";
  }
  return "";
}

std::optional<TermKind> TermKindFromString(const std::string& s) {
  for (TermKind t : {TermKind::kLinear, TermKind::kQuadratic, TermKind::kCubic})
    if (ToString(t) == s) return t;
  return std::nullopt;
}

bool DesignOptions::IsValid(std::string* why) const {
  if (inputs.empty()) {
    *why = "name at least one control input (--input)";
    return false;
  }
  if (terms.empty()) {
    *why = "allow at least one kind of term (--terms quadratic,cubic)";
    return false;
  }
  if (std::find(terms.begin(), terms.end(), TermKind::kLinear) != terms.end()) {
    *why =
        "linear terms move the linearisation and mu_c, so closed-loop beta2 "
        "is no longer a polynomial in the gains; this design uses purely "
        "nonlinear laws (--terms quadratic,cubic)";
    return false;
  }
  if (goal.kind == DesignGoalKind::kAmplitude) {
    if (!(goal.amplitude > 0)) {
      *why = "the target amplitude must be positive";
      return false;
    }
    if (!(goal.distance != 0) || !std::isfinite(goal.distance)) {
      *why = "the distance mu - mu_c of the target amplitude must be nonzero";
      return false;
    }
  } else if (!std::isfinite(goal.beta2)) {
    *why = "the target beta2 must be a finite number";
    return false;
  }
  for (const auto& [name, w] : weights) {
    if (!(w > 0) || !std::isfinite(w)) {
      *why = fmt::format("weight of '{}' must be positive", name);
      return false;
    }
  }
  if (washout && (!(*washout > 0) || !std::isfinite(*washout))) {
    *why = fmt::format(
        "washout filter constant d = {} is not admissible: it must be "
        "positive and finite (the filter s/(s+d) must be stable)",
        *washout);
    return false;
  }
  return true;
}

namespace {

struct LawSkeleton {
  FeedbackLaw law;
  std::vector<int> washout_states;
};

// Inputs, measurements and monomials from the options, for `model` (the
// augmented model with washout) at the equilibrium x.
LawSkeleton BuildLaw(const Model& open_loop, const Model& design_model, const Eigen::VectorXd& x,
                     const DesignOptions& o) {
  const ModelInfo& info = open_loop.info();
  LawSkeleton s;
  FeedbackLaw& law = s.law;
  for (const auto& name : o.inputs) {
    const int j = info.InputIndex(name);
    if (std::find(law.inputs.begin(), law.inputs.end(), j) != law.inputs.end())
      throw InputError(fmt::format("input '{}' is named twice", name));
    law.inputs.push_back(j);
    law.input_names.push_back(name);
  }
  std::vector<int> measured;
  if (o.measured.empty()) {
    for (int i = 0; i < info.state_count(); ++i) measured.push_back(i);
  } else {
    for (const auto& name : o.measured) measured.push_back(info.StateIndex(name));
  }
  const int n_design = design_model.info().state_count();
  law.reference = Eigen::VectorXd::Zero(n_design);
  for (size_t k = 0; k < measured.size(); ++k) {
    const int i = measured[k];
    Measurement m;
    m.row = Eigen::VectorXd::Zero(n_design);
    m.row[i] = 1.0;
    const std::string& name = info.states[i].name;
    if (o.washout) {
      // y = x_i - d z_i, with z_i the k-th filter state.
      m.row[info.state_count() + static_cast<int>(k)] = -*o.washout;
      m.name = "y_" + name;
      m.expression = m.name;
      s.washout_states.push_back(i);
    } else {
      m.name = name;
      law.reference[i] = x[i];
      m.expression = x[i] == 0.0 ? name : fmt::format("{} - {:.17g}", name, x[i]);
    }
    law.measurements.push_back(m);
  }
  std::vector<int> degrees;
  for (TermKind t : o.terms) degrees.push_back(t == TermKind::kQuadratic ? 2 : 3);
  std::sort(degrees.begin(), degrees.end());
  degrees.erase(std::unique(degrees.begin(), degrees.end()), degrees.end());
  law.monomials = AllMonomials(static_cast<int>(law.inputs.size()),
                               static_cast<int>(law.measurements.size()), degrees);
  law.gains = Eigen::VectorXd::Zero(law.monomials.size());
  return s;
}

Eigen::VectorXd Weights(const FeedbackLaw& law, const DesignOptions& o) {
  Eigen::VectorXd w = Eigen::VectorXd::Ones(law.monomials.size());
  for (const auto& [name, value] : o.weights) {
    bool found = false;
    for (size_t k = 0; k < law.monomials.size(); ++k) {
      const std::string monomial =
          law.input_names[law.monomials[k].input] + ":" + law.MonomialText(static_cast<int>(k));
      if (name == law.GainName(static_cast<int>(k)) || name == monomial) {
        w[k] = value;
        found = true;
      }
    }
    if (!found) {
      throw InputError(fmt::format("--weight {}: no such gain (names look like {} or {}:{})", name,
                                   law.GainName(0), law.input_names[0], law.MonomialText(0)));
    }
  }
  return w;
}

// Exact quadratic polynomial from values at 0, +-e_i and e_i + e_j (pairs of
// degree-2 gains only: cubic gains enter linearly).
template <class F>
QuadraticPolynomial RecoverPolynomial(const FeedbackLaw& law, double at_zero, F value) {
  const int n = static_cast<int>(law.monomials.size());
  QuadraticPolynomial q;
  q.constant = at_zero;
  q.linear = Eigen::VectorXd::Zero(n);
  q.quadratic = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd k = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    k[i] = 1.0;
    const double plus = value(k);
    k[i] = -1.0;
    const double minus = value(k);
    k[i] = 0.0;
    q.linear[i] = 0.5 * (plus - minus);
    if (law.monomials[i].degree() == 2) q.quadratic(i, i) = 0.5 * (plus + minus) - at_zero;
  }
  for (int i = 0; i < n; ++i) {
    if (law.monomials[i].degree() != 2) continue;
    for (int j = i + 1; j < n; ++j) {
      if (law.monomials[j].degree() != 2) continue;
      k[i] = k[j] = 1.0;
      const double both = value(k);
      k[i] = k[j] = 0.0;
      const double h = 0.5 * (both - at_zero - q.linear[i] - q.linear[j] - q.quadratic(i, i) -
                              q.quadratic(j, j));
      q.quadratic(i, j) = q.quadratic(j, i) = h;
    }
  }
  // Coefficients that are zero in exact arithmetic come out at rounding
  // level; set them to zero so that such gains stay exactly zero.
  const double scale = std::max(
      {std::abs(at_zero), q.linear.cwiseAbs().maxCoeff(), q.quadratic.cwiseAbs().maxCoeff()});
  const double noise = 1e-11 * scale;
  for (int i = 0; i < n; ++i) {
    if (std::abs(q.linear[i]) < noise) q.linear[i] = 0.0;
    for (int j = 0; j < n; ++j)
      if (std::abs(q.quadratic(i, j)) < noise) q.quadratic(i, j) = 0.0;
  }
  return q;
}

std::string Unreachable(const HopfDesign& d, const std::string& solver_reason) {
  std::string out = "the goal cannot be reached with the allowed terms: " + solver_reason;
  bool any_controllable = false;
  for (const auto& in : d.series.inputs) {
    const bool controllable = std::abs(in.l_gamma) > 1e-10 * std::max(1.0, in.gamma.norm());
    any_controllable |= controllable;
    out += fmt::format("; input {}: l gamma = {:.4g}{:+.4g}i ({}), condition (3.7) = {:.4g}",
                       in.name, in.l_gamma.real(), in.l_gamma.imag(),
                       controllable ? "controllable" : "critical mode uncontrollable",
                       in.condition_3_7);
  }
  if (!any_controllable) out += "; with l gamma = 0 only quadratic terms act, through (3.7)";
  return out;
}

}  // namespace

HopfDesign DesignHopfControl(ModelPtr model, const OperatingPoint& hopf_guess, int parameter,
                             const DesignOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("design: " + why);
  HopfDesign d;
  OperatingPoint at = hopf_guess;
  HopfOptions hopf_options;
  hopf_options.normalise_component = options.normalise_component;
  // Locate the open-loop Hopf point on the open-loop model first.
  const HopfNormalForm plain = ComputeHopfNormalForm(*model, at, parameter, hopf_options);
  at = plain.point;
  if (options.washout) {
    std::vector<int> filtered;
    if (options.measured.empty()) {
      for (int i = 0; i < model->info().state_count(); ++i) filtered.push_back(i);
    } else {
      for (const auto& name : options.measured) filtered.push_back(model->info().StateIndex(name));
    }
    auto washout = std::make_shared<WashoutModel>(model, filtered, *options.washout);
    at.x = washout->Augment(at.x, *options.washout);
    at.p.conservativeResize(at.p.size() + 1);
    at.p[at.p.size() - 1] = *options.washout;
    d.design_model = washout;
    d.washout_d = *options.washout;
  } else {
    d.design_model = model;
  }
  d.open_loop = ComputeHopfNormalForm(*d.design_model, at, parameter, hopf_options);
  LawSkeleton skeleton = BuildLaw(*model, *d.design_model, d.open_loop.point.x, options);
  d.law = std::move(skeleton.law);
  d.washout_states = std::move(skeleton.washout_states);
  d.series = ComputeCriticalSeries(*d.design_model, d.open_loop, d.law.inputs);

  // beta2 of the closed loop at given gains, at the (unchanged) Hopf point.
  HopfOptions fixed = hopf_options;
  fixed.refine = false;
  auto beta2_at = [&](const Eigen::VectorXd& gains) {
    FeedbackLaw law = d.law;
    law.gains = gains;
    const ClosedLoopModel closed(d.design_model, std::move(law));
    return ComputeHopfNormalForm(closed, d.open_loop.point, parameter, fixed).beta2;
  };
  d.beta2_of_gains = RecoverPolynomial(d.law, d.open_loop.beta2, beta2_at);

  if (options.goal.kind == DesignGoalKind::kAmplitude) {
    const double alpha = d.open_loop.transversality;
    const double dmu = options.goal.distance, a = options.goal.amplitude;
    d.target_beta2 = -2.0 * alpha * dmu / (a * a);
    if (!(d.target_beta2 < 0)) {
      throw InputError(
          fmt::format("stable orbits of amplitude {} at {} - {} = {} would need beta2 = "
                      "{:.6g} > 0: with d Re(lambda)/d {} = {:.6g} stable orbits lie on the "
                      "side where {} - {} has the sign of {:.6g}; change the sign of --at",
                      a, d.open_loop.parameter_name, d.open_loop.parameter_name, dmu,
                      d.target_beta2, d.open_loop.parameter_name, alpha, d.open_loop.parameter_name,
                      d.open_loop.parameter_name, alpha));
    }
  } else {
    d.target_beta2 = options.goal.beta2;
  }
  const MinNormSolution solution =
      SolveMinNorm(d.beta2_of_gains, d.target_beta2, Weights(d.law, options));
  if (!solution.reachable) {
    d.status = DesignStatus::kUnreachable;
    d.message = Unreachable(d, solution.why);
    d.predicted_beta2 = d.closed_loop_beta2 = d.open_loop.beta2;
    return d;
  }
  d.law.gains = solution.gains;
  // Gains at rounding level relative to the largest are exactly zero in
  // exact arithmetic (directions the polynomial does not use).
  const double largest = d.law.gains.cwiseAbs().maxCoeff();
  for (int k = 0; k < d.law.gains.size(); ++k)
    if (std::abs(d.law.gains[k]) < 1e-12 * largest) d.law.gains[k] = 0.0;
  d.predicted_beta2 = d.beta2_of_gains.Evaluate(d.law.gains);
  d.closed_loop_beta2 = beta2_at(d.law.gains);
  d.message = fmt::format("beta2 {:.6g} -> {:.6g}", d.open_loop.beta2, d.closed_loop_beta2);
  return d;
}

ScheduledDesign DesignHopfSchedule(ModelPtr model, const OperatingPoint& hopf_guess, int parameter,
                                   int scheduled, const std::vector<double>& values,
                                   const DesignOptions& options) {
  if (scheduled == parameter)
    throw InputError("the scheduling parameter must differ from the bifurcation parameter");
  if (values.empty()) throw InputError("the schedule has no values");
  ScheduledDesign s;
  s.scheduled_parameter = model->info().parameters[scheduled].name;
  s.values = values;
  OperatingPoint guess = hopf_guess;
  for (double v : values) {
    guess.p[scheduled] = v;
    HopfDesign d = DesignHopfControl(model, guess, parameter, options);
    // The next Hopf point starts from this one.
    guess.x = d.open_loop.point.x.head(model->info().state_count());
    guess.p[parameter] = d.open_loop.mu_c;
    s.designs.push_back(std::move(d));
  }
  return s;
}

StationaryDesign DesignStationaryControl(ModelPtr model, const OperatingPoint& at,
                                         const DesignOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("design: " + why);
  if (options.washout) throw InputError("design: washout filters are offered for Hopf designs");
  StationaryDesign d;
  const StationaryCoefficients open =
      ComputeStationaryCoefficients(*model, at, options.normalise_component);
  const double scale = std::max(1.0, std::abs(open.beta2));
  d.kind = std::abs(open.beta1) > 1e-8 * scale ? BranchPointKind::kTranscritical
                                               : BranchPointKind::kPitchfork;
  d.open_loop_coefficient = d.kind == BranchPointKind::kPitchfork ? open.beta2 : open.beta1;
  LawSkeleton skeleton = BuildLaw(*model, *model, at.x, options);
  d.law = std::move(skeleton.law);
  auto coefficient_at = [&](const Eigen::VectorXd& gains) {
    FeedbackLaw law = d.law;
    law.gains = gains;
    const ClosedLoopModel closed(model, std::move(law));
    const StationaryCoefficients c =
        ComputeStationaryCoefficients(closed, at, options.normalise_component);
    return d.kind == BranchPointKind::kPitchfork ? c.beta2 : c.beta1;
  };
  d.coefficient_of_gains = RecoverPolynomial(d.law, d.open_loop_coefficient, coefficient_at);
  if (options.goal.kind != DesignGoalKind::kBeta2)
    throw InputError(
        "design: a stationary bifurcation takes a target coefficient "
        "(--target-beta2, or beta1 at a transcritical point)");
  d.target = options.goal.beta2;
  const MinNormSolution solution =
      SolveMinNorm(d.coefficient_of_gains, d.target, Weights(d.law, options));
  if (!solution.reachable) {
    d.status = DesignStatus::kUnreachable;
    d.message = "the goal cannot be reached with the allowed terms: " + solution.why;
    d.closed_loop_coefficient = d.open_loop_coefficient;
    return d;
  }
  d.law.gains = solution.gains;
  d.closed_loop_coefficient = coefficient_at(d.law.gains);
  return d;
}

}  // namespace bifctl
