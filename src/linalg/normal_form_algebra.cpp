#include "bifctl/linalg/normal_form_algebra.hpp"

namespace bifctl {

void NormalisedEigenvectorPair(const Spectrum& s, int k, Eigen::VectorXcd* q, Eigen::VectorXcd* p) {
  *q = s.right.col(k).normalized();
  // conj(p)^T A = lambda conj(p)^T: conj(p) is a multiple of the left
  // eigenvector row.
  const Eigen::VectorXcd left = s.left.row(k).transpose();
  *p = (left / (left.array() * q->array()).sum()).conjugate();
}

Eigen::VectorXcd Resolvent(const Eigen::MatrixXcd& A, std::complex<double> shift,
                           const Eigen::VectorXcd& rhs) {
  const Eigen::Index n = A.rows();
  return (shift * Eigen::MatrixXcd::Identity(n, n) - A).partialPivLu().solve(rhs);
}

Eigen::VectorXcd BorderedResolvent(const Eigen::MatrixXcd& A, std::complex<double> shift,
                                   const Eigen::VectorXcd& q, const Eigen::VectorXcd& p,
                                   const Eigen::VectorXcd& rhs) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXcd K = Eigen::MatrixXcd::Zero(n + 1, n + 1);
  K.topLeftCorner(n, n) = shift * Eigen::MatrixXcd::Identity(n, n) - A;
  K.topRightCorner(n, 1) = q;
  K.bottomLeftCorner(1, n) = p.adjoint();
  Eigen::VectorXcd r = Eigen::VectorXcd::Zero(n + 1);
  r.head(n) = rhs;
  return K.partialPivLu().solve(r).head(n);
}

}  // namespace bifctl
