// A Model whose right-hand side is one template of Derived,
//
//   template <class T> void Rhs(const T* x, const T* p, const T* u, T* f) const;
//
// evaluated on every scalar type of the interface, and on Gradient<N> for
// the Jacobian in one vector-mode pass (gradient.hpp). Derived provides
// info() and Rhs (a friend declaration suffices when Rhs is private). When
// Rhs is defined in a .cpp file, that file instantiates
// `template class GenericModel<Derived>;` and the header declares it extern.
#pragma once

#include "bifctl/model/gradient.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

template <class Derived>
class GenericModel : public Model {
 public:
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override {
    self().Rhs(x, p, u, f);
  }
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override {
    self().Rhs(x, p, u, f);
  }
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override {
    self().Rhs(x, p, u, f);
  }
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override {
    self().Rhs(x, p, u, f);
  }
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override {
    self().Rhs(x, p, u, f);
  }
  bool EvaluateJacobian(const double* x, const double* p, const double* u, int parameter, double* f,
                        double* jacobian) const override {
    const ModelInfo& i = info();
    return VectorModeJacobian(i.state_count(), i.parameter_count(), i.input_count(), x, p, u,
                              parameter, f, jacobian,
                              [this](const auto* xs, const auto* ps, const auto* us, auto* fs) {
                                self().Rhs(xs, ps, us, fs);
                              });
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace bifctl
