// Helpers shared by the tests of two-parameter curves: the codimension-two
// points of a type, a coefficient by name, and a box of both parameters.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bifctl/twoparam/two_parameter.hpp"

namespace bifctl::testing {

inline std::vector<const CodimTwoPoint*> OfType(const TwoParameterCurve& c, CodimTwoType type) {
  std::vector<const CodimTwoPoint*> out;
  for (const CodimTwoPoint& p : c.codim2)
    if (p.type == type) out.push_back(&p);
  return out;
}

// The coefficient `name` of `p`; a test failure (and NaN) when it has none.
inline double Coefficient(const CodimTwoPoint& p, const std::string& name) {
  for (const auto& [key, value] : p.coefficients)
    if (key == name) return value;
  ADD_FAILURE() << "no coefficient " << name << " (" << p.note << ")";
  return std::nan("");
}

// The first parameter in [a0, a1], the second in [b0, b1].
inline TwoParameterOptions Box(double a0, double a1, double b0, double b1, double max_step = 0.05) {
  TwoParameterOptions o;
  o.first_min = a0;
  o.first_max = a1;
  o.second_min = b0;
  o.second_max = b1;
  o.curve.max_step = max_step;
  return o;
}

}  // namespace bifctl::testing
