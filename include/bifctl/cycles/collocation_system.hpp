// The discretised periodic-orbit problem for x' = f(x, p, u) with one free
// parameter mu and the period T as unknowns. In scaled time s = t / T in
// [0, 1], u'(s) = T f(u(s), mu), u(1) = u(0). On interval j (width h_j) the
// collocation equations at the Gauss points zeta_k are
//     sum_i l_i'(zeta_k) u_{j,i} - h_j T f(u(zeta_k), mu) = 0,
// (AUTO-07p's scaling), with exact Jacobians [f_x f_mu] from the model's
// automatic differentiation (derivatives.hpp). The integral conditions
// (phase, arclength) are linear functionals of the node values, evaluated
// by Gauss quadrature on each interval.
#pragma once

#include <Eigen/Dense>

#include "bifctl/cycles/collocation.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/periodic_orbit.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// A point of the problem (orbit with its period, and the parameter), or a
// direction in that space (a tangent).
struct CycleState {
  PeriodicOrbit orbit;
  double parameter = 0.0;
};

// a + scale * b, on a's mesh (b must share it).
CycleState Combine(const CycleState& a, double scale, const CycleState& b);
// The same point (or direction) on another mesh.
CycleState RemeshState(const CycleState& y, const Eigen::VectorXd& mesh);

class CollocationSystem {
 public:
  CollocationSystem(ModelPtr model, const OperatingPoint& base, int parameter, int ncol);

  const Model& model() const { return *model_; }
  const OperatingPoint& base() const { return base_; }
  int parameter() const { return parameter_; }
  int dimension() const { return n_; }
  const CollocationScheme& scheme() const { return scheme_; }
  // The operating point for state x at parameter value mu.
  OperatingPoint At(const Eigen::VectorXd& x, double mu) const;

  // Collocation residual (NCOL n x NTST, column j for interval j) and
  // periodicity residual u(1) - u(0). False when f is not finite.
  bool Residual(const CycleState& y, Eigen::MatrixXd* collocation,
                Eigen::VectorXd* periodicity) const;
  // The Jacobian blocks of the collocation equations at y in `solver`
  // (extra unknowns: period, parameter), then Factor(). False if singular or
  // not finite.
  bool FactorJacobian(const CycleState& y, CondensedSolver* solver) const;

  // Coefficients c (n x nodes) of the functional v -> int_0^1 w(s).v(s) ds
  // for w given on the same mesh: phase rows use w = u_ref' (exact with the
  // NCOL Gauss points), arclength rows use w = a direction (NCOL + 1 points,
  // exact for products of two orbits).
  Eigen::MatrixXd PhaseRow(const PeriodicOrbit& reference) const;
  Eigen::MatrixXd InnerProductRow(const PeriodicOrbit& direction) const;
  // int_0^1 a(s).b(s) ds, exact for the piecewise polynomials (same mesh).
  // These three work on orbits of any dimension (the extended problems of
  // cycle bifurcation curves stack eigenfunctions under the orbit).
  double InnerProduct(const PeriodicOrbit& a, const PeriodicOrbit& b) const;

 private:
  ModelPtr model_;
  OperatingPoint base_;
  int parameter_;
  int n_;
  CollocationScheme scheme_;
  // Row-major copies of the basis at the Gauss points (row k: the NCOL + 1
  // weights of zeta_k).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis_rows_,
      derivative_rows_;
  // G_ii' = sum_k w_k l_i(z_k) l_i'(z_k) over the NCOL + 1 norm points.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> gram_;
};

// sum_ij c_ij v_ij: a functional's value at node values v.
double Apply(const Eigen::MatrixXd& coefficients, const Eigen::MatrixXd& nodes);

}  // namespace bifctl
