// Orthogonal collocation on one mesh interval: a polynomial of degree NCOL is
// represented by its values at NCOL + 1 equally spaced nodes z_i = i / NCOL
// of the local coordinate z in [0, 1] (Lagrange basis, as AUTO-07p does), and
// the differential equation is imposed at the NCOL Gauss-Legendre points.
#pragma once

#include <Eigen/Dense>

namespace bifctl {

// Gauss-Legendre points and weights on [0, 1] (weights sum to 1); exact for
// polynomials of degree 2 count - 1. count >= 1.
void GaussLegendre(int count, Eigen::VectorXd* points, Eigen::VectorXd* weights);

// Values l_i(z) and derivatives l_i'(z), i = 0..degree, of the Lagrange basis
// on the equally spaced nodes i / degree.
Eigen::VectorXd LagrangeBasis(int degree, double z);
// The same values into l[0..degree], without allocating.
void LagrangeWeights(int degree, double z, double* l);
Eigen::VectorXd LagrangeBasisDerivative(int degree, double z);

// Everything the discretisation needs on the reference interval.
struct CollocationScheme {
  static constexpr int kMinColumns = 2;
  static constexpr int kMaxColumns = 7;

  int ncol = 4;
  Eigen::VectorXd gauss_points;   // zeta_k, k = 0..ncol-1
  Eigen::VectorXd gauss_weights;  // w_k, sum 1
  // Row k: l_i(zeta_k) and l_i'(zeta_k), i = 0..ncol (ncol x (ncol + 1)).
  Eigen::MatrixXd basis;
  Eigen::MatrixXd basis_derivative;
  // ncol + 1 Gauss points and weights, with the basis there: exact
  // quadrature of products of two degree-ncol polynomials (norms).
  Eigen::VectorXd norm_weights;
  Eigen::MatrixXd norm_basis;

  // Throws InputError unless kMinColumns <= ncol <= kMaxColumns.
  static CollocationScheme Make(int ncol);
};

}  // namespace bifctl
