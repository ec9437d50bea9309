// The linear algebra of normal-form computations (Kuznetsov's notation):
// the eigenvector pair of a simple eigenvalue normalised for the
// projections, and the solutions of (shift - A) h = rhs for the
// centre-manifold coefficients h, with or without a border where the shift
// is an eigenvalue.
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "bifctl/linalg/spectrum.hpp"

namespace bifctl {

// The right eigenvector q of eigenvalue k of `s` with |q| = 1, and p with
// A^H p = conj(lambda_k) p and <p, q> = conj(p)^T q = 1.
void NormalisedEigenvectorPair(const Spectrum& s, int k, Eigen::VectorXcd* q, Eigen::VectorXcd* p);

// (shift - A)^-1 rhs, for a shift that is not an eigenvalue of A.
Eigen::VectorXcd Resolvent(const Eigen::MatrixXcd& A, std::complex<double> shift,
                           const Eigen::VectorXcd& rhs);

// The solution h of (shift - A) h = rhs with <p, h> = 0, where shift is a
// simple eigenvalue of A with eigenvectors q, p as above and rhs is in the
// range of shift - A: the bordered system [shift - A, q; p^H, 0] is
// regular there.
Eigen::VectorXcd BorderedResolvent(const Eigen::MatrixXcd& A, std::complex<double> shift,
                                   const Eigen::VectorXcd& q, const Eigen::VectorXcd& p,
                                   const Eigen::VectorXcd& rhs);

}  // namespace bifctl
