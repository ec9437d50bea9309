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

#include "bifctl/model/generic_model.hpp"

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
class CppModel final : public GenericModel<CppModel<M>> {
 public:
  explicit CppModel(M definition = M()) : definition_(std::move(definition)), info_(M::Info()) {
    info_.source = "built-in";
  }
  const ModelInfo& info() const override { return info_; }
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const {
    definition_.Rhs(x, p, u, f);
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
