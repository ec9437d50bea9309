#include "bifctl/twoparam/hopf_curve.hpp"

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

// An orthonormal basis of the span of two vectors (or of the first when the
// second is parallel to it: then any unit vector orthogonal to it).
Eigen::MatrixXd Orthonormal(const Eigen::MatrixXd& pair) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(pair);
  return qr.householderQ() * Eigen::MatrixXd::Identity(pair.rows(), 2);
}

}  // namespace

HopfCurveProblem::HopfCurveProblem(ModelPtr model, const OperatingPoint& base,
                                   ParameterPair parameters, const OperatingPoint& at,
                                   const Eigen::VectorXcd& r, const Eigen::VectorXcd& l)
    : model_(std::move(model)),
      base_(base),
      parameters_(parameters),
      n_(static_cast<int>(base.x.size())) {
  const int m = model_->info().parameter_count();
  if (parameters.first < 0 || parameters.first >= m || parameters.second < 0 ||
      parameters.second >= m || parameters.first == parameters.second)
    throw InputError("a Hopf curve needs two different parameters of the model");
  if (n_ < 2) throw InputError("a Hopf curve needs at least two states");
  Eigen::MatrixXd right(n_, 2), left(n_, 2);
  right << r.real(), r.imag();
  left << l.real(), l.imag();
  C_ = Orthonormal(right);
  B_ = Orthonormal(left);
  (void)at;
}

Eigen::VectorXd HopfCurveProblem::Pack(const OperatingPoint& at, double kappa) const {
  Eigen::VectorXd z(n_ + 3);
  z.head(n_) = at.x;
  z[n_] = at.p[parameters_.first];
  z[n_ + 1] = at.p[parameters_.second];
  z[n_ + 2] = kappa;
  return z;
}

OperatingPoint HopfCurveProblem::Unpack(const Eigen::VectorXd& z) const {
  OperatingPoint at = base_;
  at.x = z.head(n_);
  at.p[parameters_.first] = z[n_];
  at.p[parameters_.second] = z[n_ + 1];
  return at;
}

std::optional<HopfCurveProblem::Bordered> HopfCurveProblem::Solve(const Eigen::VectorXd& z) const {
  Bordered s;
  s.A = StateJacobian(*model_, Unpack(z));
  if (!s.A.allFinite()) return std::nullopt;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n_ + 2, n_ + 2);
  M.topLeftCorner(n_, n_) = s.A * s.A + Kappa(z) * Eigen::MatrixXd::Identity(n_, n_);
  M.topRightCorner(n_, 2) = B_;
  M.bottomLeftCorner(2, n_) = C_.transpose();
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n_ + 2, 2);
  rhs.bottomRows(2) = Eigen::Matrix2d::Identity();
  const Eigen::MatrixXd right = lu.solve(rhs);
  const Eigen::MatrixXd left = lu.transpose().solve(rhs);
  if (!right.allFinite() || !left.allFinite()) return std::nullopt;
  s.V = right.topRows(n_);
  s.G = right.bottomRows(2);
  s.W = left.topRows(n_);
  return s;
}

Eigen::VectorXd HopfCurveProblem::Gradient(const OperatingPoint& at, const Bordered& s, int i,
                                           int j) const {
  // G_ij,z = -w^T (A_z A + A A_z + kappa_z I) v = -(w^T A_z u + s^T A_z v)
  // with u = A v, s = A^T w. Column k of JacobianDerivative along d is
  // A_{x_k} d; A_p d = D2f[d, e_p].
  const Eigen::VectorXd v = s.V.col(j), w = s.W.col(i);
  const Eigen::VectorXd u = s.A * v, t = s.A.transpose() * w;
  const int m = static_cast<int>(at.p.size());
  const Eigen::VectorXd no_parameter = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd gradient(n_ + 3);
  gradient.head(n_) = -(JacobianDerivative(*model_, at, u, no_parameter).transpose() * w +
                        JacobianDerivative(*model_, at, v, no_parameter).transpose() * t);
  const Direction along_u = Direction::State(u.cast<std::complex<double>>());
  const Direction along_v = Direction::State(v.cast<std::complex<double>>());
  for (int k = 0; k < 2; ++k) {
    const Direction dp = Direction::Parameter(m, k == 0 ? parameters_.first : parameters_.second);
    gradient[n_ + k] = -(w.dot(Derivative(*model_, at, along_u, dp).real()) +
                         t.dot(Derivative(*model_, at, along_v, dp).real()));
  }
  gradient[n_ + 2] = -w.dot(v);
  return gradient;
}

bool HopfCurveProblem::Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                                Eigen::MatrixXd* jacobian) {
  if (!entries_chosen_) ChooseEntries(z);
  const OperatingPoint at = Unpack(z);
  const Eigen::VectorXd f = Rhs(*model_, at);
  if (!f.allFinite()) return false;
  const auto s = Solve(z);
  if (!s) return false;
  residual->resize(n_ + 2);
  residual->head(n_) = f;
  jacobian->setZero(n_ + 2, n_ + 3);
  jacobian->topLeftCorner(n_, n_) = s->A;
  jacobian->block(0, n_, n_, 1) = ParameterDerivative(*model_, at, parameters_.first);
  jacobian->block(0, n_ + 1, n_, 1) = ParameterDerivative(*model_, at, parameters_.second);
  for (int k = 0; k < 2; ++k) {
    const auto [i, j] = entries_[k];
    (*residual)[n_ + k] = s->G(i, j);
    jacobian->row(n_ + k) = Gradient(at, *s, i, j).transpose();
  }
  return residual->allFinite() && jacobian->allFinite();
}

void HopfCurveProblem::ChooseEntries(const Eigen::VectorXd& z) {
  const auto s = Solve(z);
  if (!s) return;
  const OperatingPoint at = Unpack(z);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n_ + 2, n_ + 3);
  J.topLeftCorner(n_, n_) = s->A;
  J.block(0, n_, n_, 1) = ParameterDerivative(*model_, at, parameters_.first);
  J.block(0, n_ + 1, n_, 1) = ParameterDerivative(*model_, at, parameters_.second);
  std::array<Eigen::VectorXd, 4> gradients;
  for (int e = 0; e < 4; ++e) gradients[e] = Gradient(at, *s, e / 2, e % 2);
  double best = -1.0;
  entries_chosen_ = true;
  for (int a = 0; a < 4; ++a) {
    for (int b = a + 1; b < 4; ++b) {
      J.row(n_) = gradients[a].transpose();
      J.row(n_ + 1) = gradients[b].transpose();
      const double smallest = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
      if (smallest > best) {
        best = smallest;
        entries_ = {{{a / 2, a % 2}, {b / 2, b % 2}}};
      }
    }
  }
}

void HopfCurveProblem::Accept(const Eigen::VectorXd& z) {
  if (const auto s = Solve(z)) {
    if (s->V.norm() > 0 && s->W.norm() > 0) {
      C_ = Orthonormal(s->V);
      B_ = Orthonormal(s->W);
    }
  }
  ChooseEntries(z);
}

}  // namespace bifctl
