#include "bifctl/cycles/floquet.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

namespace bifctl {

Eigen::VectorXcd FloquetMultipliers::Nontrivial() const {
  Eigen::VectorXcd out(std::max<Eigen::Index>(values.size() - 1, 0));
  int k = 0;
  for (int i = 0; i < values.size(); ++i)
    if (i != trivial) out[k++] = values[i];
  return out;
}

namespace {

using Complex = std::complex<double>;

std::vector<Complex> PencilEigenvalues(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const int n = static_cast<int>(a.rows());
  std::vector<Complex> mu(n);
  if (n == 0) return mu;
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(a, b, false);
  for (int k = 0; k < n; ++k) {
    const Complex alpha = qz.alphas()[k];
    const double beta = qz.betas()[k];
    if (beta != 0.0 && std::abs(alpha / beta) < 1e300) {
      mu[k] = alpha / beta;
    } else {
      const double size = std::abs(alpha);
      mu[k] = size > 0 ? 1e300 * alpha / size : Complex(1e300, 0.0);
    }
  }
  return mu;
}

// An orthogonal matrix whose first column is v / |v| (a Householder
// reflection).
Eigen::MatrixXd OrthogonalWithFirstColumn(const Eigen::VectorXd& v) {
  const int n = static_cast<int>(v.size());
  Eigen::VectorXd w = v.normalized();
  Eigen::VectorXd e1 = Eigen::VectorXd::Zero(n);
  e1[0] = 1.0;
  // H = I - 2 u u^T / u^T u with u = w - e1 maps e1 to w (and w to e1).
  Eigen::VectorXd u = w - e1;
  const double uu = u.squaredNorm();
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
  if (uu > 1e-30) H -= 2.0 * u * u.transpose() / uu;
  return H;
}

}  // namespace

FloquetMultipliers ComputeFloquetMultipliers(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f,
                                             double tolerance,
                                             const Eigen::VectorXd* trivial_direction) {
  const int n = static_cast<int>(e.rows());
  std::vector<Complex> all = PencilEigenvalues(-e, f);
  // The trivial multiplier: the eigenvalue of the full pencil nearest 1.
  int nearest_index = 0;
  for (int k = 1; k < n; ++k)
    if (std::abs(all[k] - 1.0) < std::abs(all[nearest_index] - 1.0)) nearest_index = k;
  const Complex trivial = all[nearest_index];
  std::vector<Complex> mu;
  const bool deflate = trivial_direction != nullptr && trivial_direction->size() == n &&
                       trivial_direction->norm() > 0 && n > 1;
  if (deflate) {
    const Eigen::MatrixXd Z = OrthogonalWithFirstColumn(*trivial_direction);
    const Eigen::MatrixXd P = OrthogonalWithFirstColumn(f * Z.col(0));
    const Eigen::MatrixXd a = P.transpose() * (-e) * Z;
    const Eigen::MatrixXd b = P.transpose() * f * Z;
    mu = PencilEigenvalues(a.bottomRightCorner(n - 1, n - 1), b.bottomRightCorner(n - 1, n - 1));
    mu.push_back(trivial);
  } else {
    mu = all;
  }
  std::sort(mu.begin(), mu.end(), [](const Complex& a, const Complex& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (std::abs(ma - mb) > 1e-12 * std::max(ma, mb)) return ma > mb;
    return a.imag() > b.imag();
  });
  FloquetMultipliers out;
  out.values = Eigen::Map<Eigen::VectorXcd>(mu.data(), n);
  // The trivial one: the deflated value itself, else the nearest to 1.
  out.trivial = 0;
  for (int k = 0; k < n; ++k) {
    if (deflate ? mu[k] == trivial : std::abs(mu[k] - 1.0) < std::abs(mu[out.trivial] - 1.0))
      out.trivial = k;
  }
  out.trivial_error = std::abs(out.values[out.trivial] - 1.0);
  for (int k = 0; k < n; ++k) {
    if (k == out.trivial) continue;
    const double size = std::abs(mu[k]);
    if (size > 1.0 + tolerance) {
      ++out.unstable_count;
    } else if (size >= 1.0 - tolerance) {
      ++out.neutral_count;
    }
  }
  out.stability = out.unstable_count > 0  ? Stability::kUnstable
                  : out.neutral_count > 0 ? Stability::kNeutral
                                          : Stability::kStable;
  return out;
}

Eigen::VectorXd FloquetVector(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f,
                              double multiplier) {
  const Eigen::MatrixXd pencil = e + multiplier * f;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(pencil, Eigen::ComputeFullV);
  Eigen::VectorXd v = svd.matrixV().col(pencil.cols() - 1);
  return v.normalized();
}

}  // namespace bifctl
