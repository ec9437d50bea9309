// Closed loops as models: an open-loop model with a feedback law on some of
// its inputs, and the washout-filter augmentation z_i' = x_i - d z_i. Both
// are Models (exact derivatives through the law), and both can be written as
// model files so every command runs on them unchanged.
#pragma once

#include <string>
#include <vector>

#include "bifctl/control/feedback_law.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl {

// f(x, p, u + law(x)).
class ClosedLoopModel final : public Model {
 public:
  ClosedLoopModel(ModelPtr open_loop, FeedbackLaw law);
  const ModelInfo& info() const override { return info_; }
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override;
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override;
  const FeedbackLaw& law() const { return law_; }

 private:
  template <class T>
  void EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const;
  ModelPtr open_loop_;
  FeedbackLaw law_;
  ModelInfo info_;
};

// States (x, z_i for each filtered state i), one extra parameter washout_d
// (last): x' = f(x, p, u), z_i' = x_i - d z_i. The filter outputs
// y_i = x_i - d z_i vanish at every equilibrium.
class WashoutModel final : public Model {
 public:
  // d > 0 (the filter s/(s+d) must be stable); InputError otherwise.
  WashoutModel(ModelPtr open_loop, std::vector<int> filtered_states, double d);
  const ModelInfo& info() const override { return info_; }
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override;
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override;
  const std::vector<int>& filtered_states() const { return filtered_; }
  int open_loop_state_count() const { return n_; }
  // The equilibrium of the augmented model for an open-loop equilibrium x:
  // z_i = x_i / d.
  Eigen::VectorXd Augment(const Eigen::VectorXd& x, double d) const;

 private:
  template <class T>
  void EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const;
  ModelPtr open_loop_;
  std::vector<int> filtered_;
  int n_;
  ModelInfo info_;
};

// The model file of a closed loop: the open-loop model file plus the law.
// Driven inputs become definitions (their formula in named gain parameters
// K_...), nonzero references become parameters ref_x, and with washout the
// filter states z_x, the parameter washout_d and the outputs y_x are added.
struct ClosedLoopFile {
  const ModelSource* open_loop = nullptr;
  const FeedbackLaw* law = nullptr;
  std::vector<int> washout_states;  // empty: no washout
  double washout_d = 0.0;
  std::string comment;
};
std::string WriteClosedLoopToml(const ClosedLoopFile& file);

}  // namespace bifctl
