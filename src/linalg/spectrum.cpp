#include "bifctl/linalg/spectrum.hpp"

#include <algorithm>
#include <numeric>

namespace bifctl {

std::string ToString(Stability s) {
  switch (s) {
    case Stability::kStable:
      return "stable";
    case Stability::kUnstable:
      return "unstable";
    case Stability::kNeutral:
      return "neutral";
  }
  return "";
}

Spectrum ComputeSpectrum(const Eigen::MatrixXd& jacobian, bool with_vectors,
                         double zero_tolerance) {
  const int n = static_cast<int>(jacobian.rows());
  Eigen::EigenSolver<Eigen::MatrixXd> solver(jacobian, with_vectors);
  const Eigen::VectorXcd values = solver.eigenvalues();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (values[a].real() != values[b].real()) return values[a].real() > values[b].real();
    return values[a].imag() > values[b].imag();
  });
  Spectrum s;
  s.eigenvalues.resize(n);
  for (int k = 0; k < n; ++k) s.eigenvalues[k] = values[order[k]];
  if (with_vectors) {
    const Eigen::MatrixXcd vectors = solver.eigenvectors();
    s.right.resize(n, n);
    for (int k = 0; k < n; ++k) s.right.col(k) = vectors.col(order[k]);
    // Rows of V^-1 are the left eigenvectors with l_k r_k = 1.
    s.left = s.right.partialPivLu().inverse();
  }
  const double scale = std::max(1.0, jacobian.cwiseAbs().rowwise().sum().maxCoeff());
  s.scale = scale;
  const double tol = zero_tolerance * scale;
  for (int k = 0; k < n; ++k) {
    const double re = s.eigenvalues[k].real();
    if (re > tol) {
      ++s.unstable_count;
    } else if (re >= -tol) {
      ++s.neutral_count;
    }
  }
  s.stability = s.unstable_count > 0  ? Stability::kUnstable
                : s.neutral_count > 0 ? Stability::kNeutral
                                      : Stability::kStable;
  return s;
}

}  // namespace bifctl
