#include "bifctl/simulate/driven_model.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/values.hpp"

namespace bifctl {

namespace {

template <class T>
T* InputScratch(size_t size) {
  thread_local std::vector<T> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

bool HasSymbol(const ModelInfo& info, const std::string& name) {
  return info.FindState(name) || info.FindParameter(name) || info.FindInput(name);
}

}  // namespace

std::string ToString(InputSource::Kind kind) {
  switch (kind) {
    case InputSource::Kind::kConstant:
      return "constant";
    case InputSource::Kind::kSignal:
      return "signal";
    case InputSource::Kind::kFeedback:
      return "feedback";
  }
  return "";
}

std::string DrivenModel::TimeName(const ModelInfo& base) {
  for (const char* name : {"t", "time", "t_"})
    if (!HasSymbol(base, name)) return name;
  return "t__";
}

ModelInfo DrivenModel::MakeInfo(const ModelInfo& base) {
  ModelInfo info = base;
  info.parameters.push_back({TimeName(base), "", "time (set by the simulation)", 0.0});
  return info;
}

DrivenModel::DrivenModel(ModelPtr model)
    : DrivenModel(model, std::vector<InputSource>(model->info().inputs.size())) {}

DrivenModel::DrivenModel(ModelPtr model, std::vector<InputSource> sources)
    : model_(std::move(model)), sources_(std::move(sources)) {
  info_ = MakeInfo(model_->info());
  time_index_ = info_.parameter_count() - 1;
  if (sources_.size() != model_->info().inputs.size())
    throw InputError(fmt::format("{} input sources for {} inputs", sources_.size(),
                                 model_->info().inputs.size()));
  const std::string& time_name = info_.parameters.back().name;
  for (const auto& s : sources_) {
    if (s.kind == InputSource::Kind::kConstant) continue;
    drives_inputs_ = true;
    if (s.kind == InputSource::Kind::kSignal) time_dependent_ = true;
    if (s.kind == InputSource::Kind::kFeedback) {
      const auto& used = s.law->symbols();
      if (std::find(used.begin(), used.end(), time_name) != used.end()) time_dependent_ = true;
    }
  }
}

std::vector<double> DrivenModel::Breakpoints(double t0, double t1) const {
  std::vector<double> points;
  for (const auto& s : sources_) {
    if (s.kind != InputSource::Kind::kSignal) continue;
    for (double b : s.signal.Breakpoints())
      if (b > t0 && b < t1) points.push_back(b);
  }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

template <class T>
void DrivenModel::Inputs(const T* x, const T* p, const T* u, double piece_time, T* u_out) const {
  for (size_t i = 0; i < sources_.size(); ++i) {
    const InputSource& s = sources_[i];
    switch (s.kind) {
      case InputSource::Kind::kConstant:
        u_out[i] = u[i];
        break;
      case InputSource::Kind::kSignal:
        u_out[i] = s.signal.Value(p[time_index_], piece_time);
        break;
      case InputSource::Kind::kFeedback:
        // Laws may not use inputs; u is passed for the tape's signature.
        u_out[i] = s.law->Evaluate(x, p, u);
        break;
    }
  }
}

template <class T>
void DrivenModel::EvaluateAt(const T* x, const T* p, const T* u, double piece_time, T* f) const {
  if (!drives_inputs_) {
    model_->Evaluate(x, p, u, f);
    return;
  }
  T* effective = InputScratch<T>(sources_.size());
  Inputs(x, p, u, piece_time, effective);
  model_->Evaluate(x, p, effective, f);
}

namespace {
template <class T>
double BaseTime(const T& t) {
  if constexpr (std::is_same_v<T, double>) {
    return t;
  } else {
    return t.base();
  }
}
}  // namespace

void DrivenModel::Evaluate(const double* x, const double* p, const double* u, double* f) const {
  EvaluateAt(x, p, u, p[time_index_], f);
}
void DrivenModel::Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const {
  EvaluateAt(x, p, u, BaseTime(p[time_index_]), f);
}
void DrivenModel::Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const {
  EvaluateAt(x, p, u, BaseTime(p[time_index_]), f);
}
void DrivenModel::Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                           ComplexJet3* f) const {
  EvaluateAt(x, p, u, BaseTime(p[time_index_]), f);
}
void DrivenModel::Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                           ComplexJet5* f) const {
  EvaluateAt(x, p, u, BaseTime(p[time_index_]), f);
}

void DrivenModel::EvaluateOutputs(const double* x, const double* p, const double* u,
                                  double* y) const {
  std::vector<double> effective(sources_.size());
  Inputs(x, p, u, p[time_index_], effective.data());
  model_->EvaluateOutputs(x, p, effective.data(), y);
}

#define BIFCTL_INSTANTIATE(T)                                                        \
  template void DrivenModel::Inputs(const T*, const T*, const T*, double, T*) const; \
  template void DrivenModel::EvaluateAt(const T*, const T*, const T*, double, T*) const;
BIFCTL_INSTANTIATE(double)
BIFCTL_INSTANTIATE(Dual)
BIFCTL_INSTANTIATE(Jet2)
BIFCTL_INSTANTIATE(ComplexJet3)
#undef BIFCTL_INSTANTIATE

std::pair<int, InputSource> ParseInputAssignment(const ModelInfo& driven, const std::string& text,
                                                 const std::string& option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(fmt::format(
        "{} expects name=value, name=signal(...) or name=expression, got '{}'", option, text));
  std::string name = text.substr(0, eq);
  while (!name.empty() && name.back() == ' ') name.pop_back();
  if (!driven.FindInput(name) && (driven.FindState(name) || driven.FindParameter(name))) {
    const bool state = driven.FindState(name).has_value();
    throw InputError(fmt::format("{} {}: '{}' is a {}, not an input (use {})", option, text, name,
                                 state ? "state" : "parameter", state ? "--x0" : "--set"));
  }
  const int index = driven.InputIndex(name);
  const std::string spec = text.substr(eq + 1);
  const std::string what = fmt::format("{} {}", option, name);
  InputSource source;
  source.text = spec;
  if (const auto value = ParseValue(spec)) {
    source.kind = InputSource::Kind::kConstant;
    source.constant = *value;
  } else if (auto signal = ParseSignal(spec, what, name)) {
    source.kind = InputSource::Kind::kSignal;
    source.signal = std::move(*signal);
  } else {
    source.kind = InputSource::Kind::kFeedback;
    source.law = std::make_shared<const ModelExpression>(
        ModelExpression::Compile(spec, driven, ExpressionSymbols{true, true, false}, what));
  }
  return {index, std::move(source)};
}

}  // namespace bifctl
