// Whether every entry of a matrix is finite, from the sum of its entries:
// one vectorized pass without a branch per entry (Eigen's allFinite compares
// every x - x with itself). A NaN or an infinity makes the sum NaN or
// infinite; finite entries make it overflow only when they add up to more
// than 1e308, which then also reads as not finite.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace bifctl {

template <class Derived>
bool AllFinite(const Eigen::DenseBase<Derived>& m) {
  return std::isfinite(m.sum());
}

}  // namespace bifctl
