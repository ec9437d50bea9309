// Models written in C++ once, against a generic scalar type, and offered
// behind the same Model interface as text models.
//
//   struct Lorenz {
//     static ModelInfo Info();
//     template <class T>
//     void Rhs(const T* x, const T* p, const T* u, T* f) const;
//   };
//   ModelPtr model = std::make_shared<CppModel<Lorenz>>();
#pragma once

#include <concepts>
#include <utility>

#include "bifctl/model/gradient.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

template <class M>
concept CppModelDefinition = std::copy_constructible<M> &&
    requires(const M m, const double* x, double* f, const Dual* dx, Dual* df, const Jet2* jx,
             Jet2* jf, const ComplexJet3* cx, ComplexJet3* cf) {
  { M::Info() } -> std::convertible_to<ModelInfo>;
  m.Rhs(x, x, x, f);
  m.Rhs(dx, dx, dx, df);
  m.Rhs(jx, jx, jx, jf);
  m.Rhs(cx, cx, cx, cf);
};

template <CppModelDefinition M>
class CppModel final : public Model {
 public:
  explicit CppModel(M definition = M()) : definition_(std::move(definition)), info_(M::Info()) {
    info_.source = "built-in";
  }
  const ModelInfo& info() const override { return info_; }
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override {
    definition_.Rhs(x, p, u, f);
  }
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override {
    definition_.Rhs(x, p, u, f);
  }
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override {
    definition_.Rhs(x, p, u, f);
  }
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override {
    definition_.Rhs(x, p, u, f);
  }
  bool EvaluateJacobian(const double* x, const double* p, const double* u, int parameter, double* f,
                        double* jacobian) const override {
    return VectorModeJacobian(info_.state_count(), info_.parameter_count(), info_.input_count(), x,
                              p, u, parameter, f, jacobian,
                              [this](const auto* xs, const auto* ps, const auto* us, auto* fs) {
                                definition_.Rhs(xs, ps, us, fs);
                              });
  }
  std::vector<std::string> EquationText() const override {
    if constexpr (requires { M::EquationText(); }) {
      return M::EquationText();
    } else {
      return {};
    }
  }
  const M& definition() const { return definition_; }

 private:
  M definition_;
  ModelInfo info_;
};

}  // namespace bifctl
