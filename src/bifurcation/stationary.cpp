#include "bifctl/bifurcation/stationary.hpp"

#include <fmt/format.h>

#include "bifctl/linalg/spectrum.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

using Complex = std::complex<double>;

std::string ToString(BranchPointKind k) {
  return k == BranchPointKind::kPitchfork ? "pitchfork" : "transcritical";
}

ZeroEigenvectors ComputeZeroEigenvectors(const Eigen::MatrixXd& J, int normalise_component) {
  const Spectrum s = ComputeSpectrum(J);
  const int n = static_cast<int>(J.rows());
  int k = 0;
  for (int j = 1; j < n; ++j)
    if (std::abs(s.eigenvalues[j]) < std::abs(s.eigenvalues[k])) k = j;
  ZeroEigenvectors z;
  Eigen::VectorXd r = s.right.col(k).real();
  Eigen::VectorXd l = s.left.row(k).transpose().real();
  // At a double zero (a Bogdanov-Takens point) the left and right null
  // vectors are orthogonal: l r = 1 cannot be had, and no coefficient with
  // it exists.
  const double condition = l.norm() * r.norm() / std::abs(l.dot(r));
  if (!(condition < 1e8)) {
    throw NumericalError(fmt::format(
        "the zero eigenvalue is ill-conditioned (condition number {:.1e}): a double zero (a "
        "Bogdanov-Takens point) is near, where the coefficients of a simple zero eigenvalue do "
        "not exist",
        condition));
  }
  int c = normalise_component;
  if (c < 0 || c >= n || std::abs(r[c]) < 1e-10 * r.norm()) {
    r.cwiseAbs().maxCoeff(&c);
  }
  z.normalise_component = c;
  const double scale = r[c];
  z.r = r / scale;
  z.l = l * scale;
  z.l /= z.l.dot(z.r);  // l r = 1 exactly
  std::vector<Complex> others;
  for (int j = 0; j < n; ++j)
    if (j != k) others.push_back(s.eigenvalues[j]);
  z.noncritical_eigenvalues = Eigen::Map<Eigen::VectorXcd>(others.data(), others.size());
  return z;
}

FoldNormalForm ComputeFoldNormalForm(const Model& model, const OperatingPoint& at, int parameter,
                                     int normalise_component) {
  FoldNormalForm f;
  f.point = at;
  f.parameter_name = model.info().parameters[parameter].name;
  f.mu_c = at.p[parameter];
  f.vectors = ComputeZeroEigenvectors(StateJacobian(model, at), normalise_component);
  const Eigen::VectorXcd r = f.vectors.r.cast<Complex>();
  f.l_q0_rr = f.vectors.l.dot(Q0(model, at, r, r).real());
  f.l_f_mu = f.vectors.l.dot(ParameterDerivative(model, at, parameter));
  return f;
}

StationaryCoefficients ComputeStationaryCoefficients(const Model& model, const OperatingPoint& at,
                                                     int normalise_component) {
  StationaryCoefficients c;
  const Eigen::MatrixXd J = StateJacobian(model, at);
  c.vectors = ComputeZeroEigenvectors(J, normalise_component);
  const Eigen::VectorXd& r = c.vectors.r;
  const Eigen::VectorXd& l = c.vectors.l;
  const int n = static_cast<int>(r.size());
  const Eigen::VectorXcd rc = r.cast<Complex>();
  const Eigen::VectorXd q_rr = Q0(model, at, rc, rc).real();
  c.beta1 = l.dot(q_rr);
  // L0 a0 = -Q0(r, r) in the complement of r (l a0 = 0): the bordered
  // system [L0 r; l 0]. At a pitchfork l Q0(r, r) = 0 and this is exact.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = J;
  M.topRightCorner(n, 1) = r;
  M.bottomLeftCorner(1, n) = l.transpose();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  rhs.head(n) = -q_rr;
  const Eigen::VectorXd a0 = M.partialPivLu().solve(rhs).head(n);
  c.beta2 = 2.0 * (2.0 * l.dot(Q0(model, at, rc, a0.cast<Complex>()).real()) +
                   l.dot(C0(model, at, rc, rc, rc).real()));
  return c;
}

BranchPointNormalForm ComputeBranchPointNormalForm(const Model& model, const Branch& branch,
                                                   int index, int normalise_component) {
  BranchPointNormalForm b;
  b.point = branch.At(index);
  const OperatingPoint& at = b.point;
  b.parameter_name = branch.parameter_name;
  b.mu_c = at.p[branch.parameter];
  const StationaryCoefficients c = ComputeStationaryCoefficients(model, at, normalise_component);
  b.vectors = c.vectors;
  const Eigen::VectorXd& r = b.vectors.r;
  const Eigen::VectorXd& l = b.vectors.l;
  const int n = static_cast<int>(r.size());
  const Eigen::VectorXd& t = branch.points[index].tangent;
  if (std::abs(t[n]) < 1e-12) {
    throw NumericalError(
        "the branch is vertical at this branch point; alpha' "
        "is not defined along it");
  }
  Eigen::VectorXd tp = Eigen::VectorXd::Zero(at.p.size());
  tp[branch.parameter] = t[n];
  const Eigen::MatrixXd dJ = JacobianDerivative(model, at, t.head(n), tp);
  b.transversality = l.dot(dJ * r) / t[n];
  b.beta1 = c.beta1;
  b.mu1 = -b.beta1 / b.transversality;
  const double scale = std::max(1.0, Q0(model, at, r.cast<Complex>(), r.cast<Complex>()).norm());
  if (std::abs(b.beta1) > 1e-8 * scale) {
    b.kind = BranchPointKind::kTranscritical;
    return b;
  }
  b.kind = BranchPointKind::kPitchfork;
  b.beta2 = c.beta2;
  b.mu2 = -b.beta2 / (2.0 * b.transversality);
  return b;
}

}  // namespace bifctl
