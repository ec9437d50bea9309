// Eigenvalues with right and left eigenvectors, and the stability they imply.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace bifctl {

enum class Stability { kStable, kUnstable, kNeutral };
std::string ToString(Stability s);

struct Spectrum {
  // Sorted by decreasing real part; complex pairs adjacent (Im > 0 first).
  Eigen::VectorXcd eigenvalues;
  // Column k: right eigenvector of eigenvalues[k].
  Eigen::MatrixXcd right;
  // Row k: left eigenvector, normalised so that left.row(k) * right.col(k) = 1.
  Eigen::MatrixXcd left;
  int unstable_count = 0;  // Re > tolerance
  int neutral_count = 0;   // |Re| <= tolerance
  Stability stability = Stability::kStable;
  // max(1, infinity norm of the Jacobian): the scale of rounding errors in
  // the eigenvalues (about 1e-16 of it for well-conditioned ones).
  double scale = 1.0;
};

// Real parts within `zero_tolerance * max(1, |J|)` of zero count as neutral.
Spectrum ComputeSpectrum(const Eigen::MatrixXd& jacobian, bool with_vectors = true,
                         double zero_tolerance = 1e-9);

}  // namespace bifctl
