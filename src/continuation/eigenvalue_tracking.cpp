#include "bifctl/continuation/eigenvalue_tracking.hpp"

#include <cmath>

#include "bifctl/linalg/assignment.hpp"

namespace bifctl {

namespace {

// A matching is trusted when every alternative that would change the sign of
// a real part costs at least this many times the chosen pair: the error of
// the first-order predictions grows like h^2, the distance to a wrong
// eigenvalue does not.
constexpr double kConfidence = 3.0;

}  // namespace

EigenvalueMatch MatchEigenvalues(const Eigen::VectorXcd& start, const Eigen::VectorXcd& start_rate,
                                 const Eigen::VectorXcd& end, const Eigen::VectorXcd& end_rate,
                                 double h) {
  const int n = static_cast<int>(start.size());
  EigenvalueMatch m;
  if (n == 0) return m;
  // Cost of pairing k with j: how far each lies from the other's prediction.
  Eigen::MatrixXd cost(n, n);
  for (int k = 0; k < n; ++k) {
    const std::complex<double> forward = start[k] + h * start_rate[k];
    for (int j = 0; j < n; ++j) {
      const std::complex<double> backward = end[j] - h * end_rate[j];
      cost(k, j) = std::abs(end[j] - forward) + std::abs(start[k] - backward);
    }
  }
  if (!cost.allFinite()) {
    // Non-finite eigenvalues or rates: nothing can be followed.
    m.end_of.resize(n);
    for (int k = 0; k < n; ++k) m.end_of[k] = k;
    m.ambiguous = true;
    return m;
  }
  m.end_of = MinimumCostAssignment(cost);
  std::vector<int> start_of(n);
  for (int k = 0; k < n; ++k) start_of[m.end_of[k]] = k;
  for (int k = 0; k < n && !m.ambiguous; ++k) {
    const int j = m.end_of[k];
    const double chosen = kConfidence * cost(k, j);
    const bool end_unstable = end[j].real() > 0, start_unstable = start[k].real() > 0;
    for (int other = 0; other < n; ++other) {
      // Eigenvalue k could as well have gone to `other`, which lies on the
      // other side of the axis...
      if (other != j && (end[other].real() > 0) != end_unstable && cost(k, other) <= chosen) {
        m.ambiguous = true;
        break;
      }
      // ... or j could have come from `other`.
      if (other != k && (start[other].real() > 0) != start_unstable && cost(other, j) <= chosen) {
        m.ambiguous = true;
        break;
      }
    }
  }
  return m;
}

}  // namespace bifctl
