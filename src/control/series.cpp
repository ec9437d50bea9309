#include "bifctl/control/series.hpp"

#include "bifctl/model/derivatives.hpp"

namespace bifctl {

using Complex = std::complex<double>;

CriticalSeries ComputeCriticalSeries(const Model& model, const HopfNormalForm& h,
                                     const std::vector<int>& inputs) {
  const OperatingPoint& at = h.point;
  const int n = static_cast<int>(at.x.size());
  const int m = static_cast<int>(at.u.size());
  CriticalSeries s;
  s.L0 = StateJacobian(model, at);
  // The equilibrium moves with mu: dx/dmu = -L0^-1 f_mu.
  const Eigen::VectorXd f_mu = ParameterDerivative(model, at, h.parameter);
  const Eigen::VectorXd dx = s.L0.partialPivLu().solve(-f_mu);
  Eigen::VectorXd dp = Eigen::VectorXd::Zero(at.p.size());
  dp[h.parameter] = 1.0;
  s.Lmu = JacobianDerivative(model, at, dx, dp);
  const Eigen::MatrixXd G = InputJacobian(model, at);
  const Eigen::MatrixXcd L0 = s.L0.cast<Complex>();
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(n, n);
  auto lv = [&](const Eigen::VectorXcd& v) { return (h.l.transpose() * v)(0, 0); };
  for (int j : inputs) {
    InputSeries in;
    in.name = model.info().inputs[j].name;
    in.gamma = G.col(j);
    in.L1.resize(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXcd e = Eigen::VectorXcd::Zero(n);
      e[k] = 1.0;
      in.L1.col(k) = Derivative(model, at, Direction::State(e), Direction::Input(m, j)).real();
    }
    const Eigen::VectorXcd gamma = in.gamma.cast<Complex>();
    in.l_gamma = lv(gamma);
    const Eigen::VectorXcd w0 = 0.5 * L0.partialPivLu().solve(gamma);
    const Eigen::VectorXcd w2 =
        0.5 * (Complex(0, 2 * h.omega) * I - L0).partialPivLu().solve(gamma);
    const Eigen::MatrixXcd L1 = in.L1.cast<Complex>();
    in.condition_3_7 = (-2.0 * lv(Q0(model, at, h.r, w0)) + lv(Q0(model, at, h.r.conjugate(), w2)) +
                        0.25 * lv(2.0 * L1 * h.r + L1 * h.r.conjugate()))
                           .real();
    s.inputs.push_back(in);
  }
  return s;
}

}  // namespace bifctl
