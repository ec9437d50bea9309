#include "bifctl/control/closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/model_writer.hpp"

namespace bifctl {

ClosedLoopModel::ClosedLoopModel(ModelPtr open_loop, FeedbackLaw law)
    : open_loop_(std::move(open_loop)), law_(std::move(law)), info_(open_loop_->info()) {
  info_.name += "_closed_loop";
}

template <class T>
void ClosedLoopModel::EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const {
  std::vector<T> total(u, u + info_.input_count());
  law_.AddTo(x, total.data());
  open_loop_->Evaluate(x, p, total.data(), f);
}

void ClosedLoopModel::Evaluate(const double* x, const double* p, const double* u, double* f) const {
  EvaluateGeneric(x, p, u, f);
}
void ClosedLoopModel::Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const {
  EvaluateGeneric(x, p, u, f);
}
void ClosedLoopModel::Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const {
  EvaluateGeneric(x, p, u, f);
}
void ClosedLoopModel::Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                               ComplexJet3* f) const {
  EvaluateGeneric(x, p, u, f);
}
void ClosedLoopModel::Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                               ComplexJet5* f) const {
  EvaluateGeneric(x, p, u, f);
}

WashoutModel::WashoutModel(ModelPtr open_loop, std::vector<int> filtered_states, double d)
    : open_loop_(std::move(open_loop)),
      filtered_(std::move(filtered_states)),
      n_(open_loop_->info().state_count()),
      info_(open_loop_->info()) {
  if (!(d > 0) || !std::isfinite(d)) {
    throw InputError(
        fmt::format("washout filter constant d = {} is not admissible: it must be positive "
                    "and finite (the filter s/(s+d) must be stable)",
                    d));
  }
  info_.name += "_washout";
  for (int i : filtered_) {
    const Symbol& s = open_loop_->info().states[i];
    info_.states.push_back(
        {"z_" + s.name, s.unit + "*s", "washout filter state of " + s.name, s.value / d});
  }
  info_.parameters.push_back(
      {"washout_d", "1/s", "washout filter constant: y = x - d z, s/(s+d)", d});
}

Eigen::VectorXd WashoutModel::Augment(const Eigen::VectorXd& x, double d) const {
  Eigen::VectorXd augmented(n_ + filtered_.size());
  augmented.head(n_) = x.head(n_);
  for (size_t k = 0; k < filtered_.size(); ++k) augmented[n_ + k] = x[filtered_[k]] / d;
  return augmented;
}

template <class T>
void WashoutModel::EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const {
  open_loop_->Evaluate(x, p, u, f);
  const T& d = p[info_.parameter_count() - 1];
  for (size_t k = 0; k < filtered_.size(); ++k) f[n_ + k] = x[filtered_[k]] - d * x[n_ + k];
}

void WashoutModel::Evaluate(const double* x, const double* p, const double* u, double* f) const {
  EvaluateGeneric(x, p, u, f);
}
void WashoutModel::Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const {
  EvaluateGeneric(x, p, u, f);
}
void WashoutModel::Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const {
  EvaluateGeneric(x, p, u, f);
}
void WashoutModel::Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                            ComplexJet3* f) const {
  EvaluateGeneric(x, p, u, f);
}
void WashoutModel::Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                            ComplexJet5* f) const {
  EvaluateGeneric(x, p, u, f);
}

std::string WriteClosedLoopToml(const ClosedLoopFile& file) {
  ModelSource s = *file.open_loop;
  const FeedbackLaw& law = *file.law;
  const int n = s.info.state_count();
  s.info.name += file.washout_states.empty() ? "_closed_loop" : "_closed_loop_washout";
  s.info.description = "closed loop of " + file.open_loop->info.name + ": " +
                       (s.info.description.empty() ? "" : s.info.description);

  if (!file.washout_states.empty()) {
    s.info.parameters.push_back({"washout_d", "1/s",
                                 "washout filter constant: y = x - d z, transfer "
                                 "function s/(s+d)",
                                 file.washout_d});
    for (int i : file.washout_states) {
      const Symbol& x = file.open_loop->info.states[i];
      s.info.states.push_back({"z_" + x.name, x.unit.empty() ? "" : x.unit + "*s",
                               "washout filter state of " + x.name, x.value / file.washout_d});
      s.equations.push_back(x.name + " - washout_d*z_" + x.name);
      s.definitions.push_back({"y_" + x.name, x.name + " - washout_d*z_" + x.name, "", ""});
    }
  }
  // Measurements in the file's symbols: a state (minus a nonzero reference
  // parameter) or a washout output.
  std::vector<std::string> variable(law.measurements.size());
  for (size_t i = 0; i < law.measurements.size(); ++i) {
    const Measurement& m = law.measurements[i];
    int state = -1, count = 0;
    for (int k = 0; k < m.row.size(); ++k)
      if (m.row[k] != 0.0) {
        state = k;
        ++count;
      }
    if (!file.washout_states.empty() || count != 1 || state >= n || m.row[state] != 1.0) {
      variable[i] = m.name;  // y_x, defined above
      continue;
    }
    const std::string& name = s.info.states[state].name;
    const double ref = law.reference.size() > state ? law.reference[state] : 0.0;
    if (ref == 0.0) {
      variable[i] = name;
    } else {
      s.info.parameters.push_back({"ref_" + name, s.info.states[state].unit,
                                   "equilibrium of " + name + " the law is designed at", ref});
      variable[i] = "(" + name + " - ref_" + name + ")";
    }
  }
  // Gains as parameters; each driven input becomes a definition.
  std::vector<std::string> formula(law.inputs.size());
  for (size_t k = 0; k < law.monomials.size(); ++k) {
    if (law.gains[k] == 0.0) continue;
    const Monomial& m = law.monomials[k];
    const std::string gain = law.GainName(static_cast<int>(k));
    const Symbol& input = file.open_loop->info.inputs[law.inputs[m.input]];
    s.info.parameters.push_back(
        {gain, "",
         fmt::format("gain of {} in {}", law.MonomialText(static_cast<int>(k)), input.name),
         law.gains[k]});
    std::string term = gain;
    for (int f : m.factors) term += "*" + variable[f];
    std::string& text = formula[m.input];
    text += (text.empty() ? "" : " + ") + term;
  }
  std::vector<Symbol> remaining;
  for (int j = 0; j < static_cast<int>(s.info.inputs.size()); ++j) {
    const auto it = std::find(law.inputs.begin(), law.inputs.end(), j);
    if (it == law.inputs.end()) {
      remaining.push_back(s.info.inputs[j]);
      continue;
    }
    const std::string& text = formula[it - law.inputs.begin()];
    s.definitions.push_back({s.info.inputs[j].name, text.empty() ? "0" : text,
                             s.info.inputs[j].unit, s.info.inputs[j].description});
  }
  s.info.inputs = remaining;
  return WriteModelToml(s, file.comment);
}

}  // namespace bifctl
