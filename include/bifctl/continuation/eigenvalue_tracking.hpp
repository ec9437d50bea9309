// Following eigenvalues over one step of a branch: which eigenvalue at the
// end of the step continues which one at its start. Each eigenvalue is
// predicted across the step from its exact rate of change at both ends, and
// the predictions are matched to the eigenvalues by a minimum-cost
// assignment (not greedily: when many eigenvalues move at once, the nearest
// neighbour of one is often another's continuation).
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace bifctl {

struct EigenvalueMatch {
  // end_of[k]: the index at the end of the step of eigenvalue k at its start.
  std::vector<int> end_of;
  // Another matching nearly as good would pair an eigenvalue with one whose
  // real part has the other sign: the step is too long to tell which
  // eigenvalue went where, and crossings of the imaginary axis may be missed
  // or invented. The caller looks at the halves of the step.
  bool ambiguous = false;
};

// `start_rate` and `end_rate` are d lambda / d sigma at the two ends, `h` the
// length of the step in sigma.
EigenvalueMatch MatchEigenvalues(const Eigen::VectorXcd& start, const Eigen::VectorXcd& start_rate,
                                 const Eigen::VectorXcd& end, const Eigen::VectorXcd& end_rate,
                                 double h);

}  // namespace bifctl
