// The series terms of the paper's (3.6) at a Hopf point, per control input:
//   x' = L0 x + u gamma + u L1 x + Q0(x,x) + C0(x,x,x) + (mu - mu_c) Lmu x
// with the controllability of the critical mode (l gamma) and the paper's
// stabilisability condition (3.7).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct InputSeries {
  std::string name;
  Eigen::VectorXd gamma;         // f_u
  Eigen::MatrixXd L1;            // f_xu
  std::complex<double> l_gamma;  // controllability of the critical mode
  // Re{-2 l Q0(r, L0^-1 gamma / 2) + l Q0(conj r, (2 i w - L0)^-1 gamma / 2)
  //     + l [2 L1 r + L1 conj r] / 4}: nonzero means a quadratic law
  // stabilises even when l gamma = 0 (it is half the rate of beta2 in K for
  // u = K x_k^2 with r_k = 1).
  double condition_3_7 = 0.0;
};

struct CriticalSeries {
  Eigen::MatrixXd L0;   // f_x
  Eigen::MatrixXd Lmu;  // d f_x / d mu along the equilibrium branch
  std::vector<InputSeries> inputs;
};

CriticalSeries ComputeCriticalSeries(const Model& model, const HopfNormalForm& hopf,
                                     const std::vector<int>& inputs);

}  // namespace bifctl
