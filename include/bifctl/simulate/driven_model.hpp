// A model whose control inputs are driven: each input is a constant (passed
// through from u), a signal of time (signals.hpp) or a feedback law, an
// expression of the states, parameters and time (model_expression.hpp).
// Time is an extra parameter, the last one, named `t` (or `time` when the
// model already has a symbol `t`), so the closed loop is again a Model, with
// exact derivatives through the feedback laws: its state Jacobian is
// f_x + f_u du/dx, and its derivative in the time parameter is df/dt.
//
// `--input` assignments (ParseInputAssignment):
//   dCn=0.01                  constant (as for every other command)
//   dCn=step(t0=1, amplitude=0.01)   a signal; also pulse, doublet, sweep
//   dCn=csv:gust.csv          a time series
//   dCn=0.5*beta^3 - K*p      a feedback law (states, parameters, t)
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bifctl/model/model.hpp"
#include "bifctl/simulate/model_expression.hpp"
#include "bifctl/simulate/signals.hpp"

namespace bifctl {

struct InputSource {
  enum class Kind { kConstant, kSignal, kFeedback };
  Kind kind = Kind::kConstant;
  double constant = 0.0;                       // kConstant
  Signal signal;                               // kSignal
  std::shared_ptr<const ModelExpression> law;  // kFeedback
  std::string text;                            // as given
};
std::string ToString(InputSource::Kind kind);

class DrivenModel final : public Model {
 public:
  // One source per input of `model`; kConstant inputs take their value from
  // the u passed to Evaluate.
  DrivenModel(ModelPtr model, std::vector<InputSource> sources);
  // Every input a constant: the open loop, plus the time parameter.
  explicit DrivenModel(ModelPtr model);

  // The info of the driven model: `base` with the time parameter appended.
  static ModelInfo MakeInfo(const ModelInfo& base);
  static std::string TimeName(const ModelInfo& base);

  const Model& base() const { return *model_; }
  const ModelPtr& base_ptr() const { return model_; }
  const std::vector<InputSource>& sources() const { return sources_; }
  int time_index() const { return time_index_; }
  // True when some input is a signal or a feedback law.
  bool drives_inputs() const { return drives_inputs_; }
  // True when f depends on time explicitly (a signal, or a law using t).
  bool time_dependent() const { return time_dependent_; }
  // Breakpoints of the signals strictly inside (t0, t1), increasing.
  std::vector<double> Breakpoints(double t0, double t1) const;

  // The inputs in effect: u with the driven ones replaced, evaluated with
  // the signal pieces that contain `piece_time`. p includes the time.
  template <class T>
  void Inputs(const T* x, const T* p, const T* u, double piece_time, T* u_out) const;
  template <class T>
  void EvaluateAt(const T* x, const T* p, const T* u, double piece_time, T* f) const;

  const ModelInfo& info() const override { return info_; }
  // Signals are evaluated at the time parameter (right-continuous).
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override;
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override;
  bool has_outputs() const override { return model_->has_outputs(); }
  void EvaluateOutputs(const double* x, const double* p, const double* u, double* y) const override;
  std::vector<std::string> EquationText() const override { return model_->EquationText(); }

 private:
  ModelPtr model_;
  std::vector<InputSource> sources_;
  ModelInfo info_;
  int time_index_ = 0;
  bool drives_inputs_ = false;
  bool time_dependent_ = false;
};

// "name=spec" for an input of `driven` (the info of a DrivenModel, so that
// laws may use time). A plain number or angle is a constant. Throws
// InputError naming the input or the offending part of the expression.
// `option` names the option in messages ("--input").
std::pair<int, InputSource> ParseInputAssignment(const ModelInfo& driven, const std::string& text,
                                                 const std::string& option);

}  // namespace bifctl
