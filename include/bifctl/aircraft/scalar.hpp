// The real base value of a model scalar (double or jet): branch decisions in
// piecewise definitions (table intervals, engine regimes) are taken on it,
// the formulas themselves are evaluated on the full scalar so that the exact
// derivatives flow through.
#pragma once

#include "bifctl/model/gradient.hpp"
#include "bifctl/model/jet.hpp"

namespace bifctl {

inline double BaseValue(double x) { return x; }
template <class S, int K>
double BaseValue(const Jet<S, K>& x) {
  return x.base();
}
template <int N>
double BaseValue(const Gradient<N>& x) {
  return x.value();
}

}  // namespace bifctl
