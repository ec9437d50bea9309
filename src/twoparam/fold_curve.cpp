#include "bifctl/twoparam/fold_curve.hpp"

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {

// The bordered matrix [A b; c^T 0].
Eigen::MatrixXd Bordered(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& c) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, 1) = b;
  M.bottomLeftCorner(1, n) = c.transpose();
  return M;
}

}  // namespace

FoldCurveProblem::FoldCurveProblem(ModelPtr model, const OperatingPoint& base,
                                   ParameterPair parameters, const OperatingPoint& at)
    : model_(std::move(model)),
      base_(base),
      parameters_(parameters),
      n_(static_cast<int>(base.x.size())) {
  const int m = model_->info().parameter_count();
  if (parameters.first < 0 || parameters.first >= m || parameters.second < 0 ||
      parameters.second >= m || parameters.first == parameters.second)
    throw InputError("a fold curve needs two different parameters of the model");
  // Borders from the singular vectors of the smallest singular value of
  // f_x: there the bordered matrix is far from singular.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(StateJacobian(*model_, at),
                                        Eigen::ComputeFullU | Eigen::ComputeFullV);
  c_ = svd.matrixV().col(n_ - 1);
  b_ = svd.matrixU().col(n_ - 1);
}

Eigen::VectorXd FoldCurveProblem::Pack(const OperatingPoint& at) const {
  Eigen::VectorXd z(n_ + 2);
  z.head(n_) = at.x;
  z[n_] = at.p[parameters_.first];
  z[n_ + 1] = at.p[parameters_.second];
  return z;
}

OperatingPoint FoldCurveProblem::Unpack(const Eigen::VectorXd& z) const {
  OperatingPoint at = base_;
  at.x = z.head(n_);
  at.p[parameters_.first] = z[n_];
  at.p[parameters_.second] = z[n_ + 1];
  return at;
}

std::optional<FoldCurveProblem::NullVectors> FoldCurveProblem::Null(
    const Eigen::VectorXd& z) const {
  const Eigen::MatrixXd A = StateJacobian(*model_, Unpack(z));
  if (!A.allFinite()) return std::nullopt;
  const Eigen::MatrixXd M = Bordered(A, b_, c_);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_ + 1);
  e[n_] = 1.0;
  const Eigen::VectorXd right = lu.solve(e);
  const Eigen::VectorXd left = lu.transpose().solve(e);
  if (!right.allFinite() || !left.allFinite()) return std::nullopt;
  NullVectors out;
  out.v = right.head(n_);
  out.w = left.head(n_);
  out.g = right[n_];
  return out;
}

bool FoldCurveProblem::Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                                Eigen::MatrixXd* jacobian) {
  const OperatingPoint at = Unpack(z);
  const Eigen::VectorXd f = Rhs(*model_, at);
  if (!f.allFinite()) return false;
  const auto null = Null(z);
  if (!null) return false;
  residual->resize(n_ + 1);
  residual->head(n_) = f;
  (*residual)[n_] = null->g;
  jacobian->resize(n_ + 1, n_ + 2);
  jacobian->topLeftCorner(n_, n_) = StateJacobian(*model_, at);
  jacobian->block(0, n_, n_, 1) = ParameterDerivative(*model_, at, parameters_.first);
  jacobian->block(0, n_ + 1, n_, 1) = ParameterDerivative(*model_, at, parameters_.second);
  // g_z = -w^T A_z v: column j of JacobianDerivative along (v, 0) is
  // D2f[e_j, v] = A_{x_j} v; A_{p} v = D2f[v, e_p].
  const Eigen::VectorXd no_parameter = Eigen::VectorXd::Zero(at.p.size());
  const Eigen::MatrixXd dA = JacobianDerivative(*model_, at, null->v, no_parameter);
  jacobian->block(n_, 0, 1, n_) = -(null->w.transpose() * dA);
  const Direction along_v = Direction::State(null->v.cast<std::complex<double>>());
  const int m = static_cast<int>(at.p.size());
  for (int k = 0; k < 2; ++k) {
    const int p = k == 0 ? parameters_.first : parameters_.second;
    const Eigen::VectorXd Apv = Derivative(*model_, at, along_v, Direction::Parameter(m, p)).real();
    (*jacobian)(n_, n_ + k) = -null->w.dot(Apv);
  }
  return jacobian->allFinite() && residual->allFinite();
}

void FoldCurveProblem::Accept(const Eigen::VectorXd& z) {
  if (const auto null = Null(z); null && null->v.norm() > 0 && null->w.norm() > 0) {
    c_ = null->v.normalized();
    b_ = null->w.normalized();
  }
}

}  // namespace bifctl
