// The defining systems of curves of cycle bifurcations in two parameters
// (mu1, mu2): the periodic orbit u with its period T, and the eigenfunction
// that makes it a fold (LPC), a period doubling (PD) or a Neimark-Sacker
// point (NS), as AUTO-07p's extended systems (Doedel, Govaerts and Kuznetsov,
// SIAM J. Numer. Anal. 41, 2003), in scaled time s in [0, 1]:
//
//   LPC  u' = T f(u, mu),  v' = T f_x(u, mu) v + theta f(u, mu),
//        u(1) = u(0), v(1) = v(0),
//        int u.u_ref' = 0, int v.u_ref' = 0, int v.v + theta^2 = 1;
//   PD   u' = T f,  v' = T f_x v,  u(1) = u(0), v(1) = -v(0),
//        int u.u_ref' = 0, int v.v = 1;
//   NS   u' = T f,  w' = T f_x w for w = v_re + i v_im,
//        u(1) = u(0), w(1) = e^(i theta) w(0),
//        int u.u_ref' = 0, int |w|^2 = 1,
//        int (v_re,ref . v_im - v_im,ref . v_re) = 0.
//
// (v, theta) of the LPC system is the null vector of the orbit problem's
// Jacobian in (u, T) at fixed parameters; v of the PD system the Floquet
// eigenfunction of the multiplier -1; w of the NS system that of the pair
// e^(+-i theta). Unknowns: the nodes of the stacked orbit (u; v) or
// (u; v_re; v_im), and the scalars (T, mu1, mu2[, theta]); the pseudo-
// arclength condition closes the system. The collocation is that of
// collocation_system.hpp on the stacked dimension, with exact Jacobians:
// D2f[., v] from second-order jets of the model (derivatives.hpp).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "bifctl/cycles/collocation_system.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/periodic_orbit.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/fold_curve.hpp"

namespace bifctl {

enum class CycleBifurcationKind { kFold, kPeriodDoubling, kNeimarkSacker };
// "LPC", "PD", "NS"
std::string ToString(CycleBifurcationKind k);
std::optional<CycleBifurcationKind> CycleBifurcationKindFromString(const std::string& s);

// A point of an extended system (or a direction in its space).
struct CycleCurveState {
  // Rows 0..n-1 the orbit u, then v (LPC, PD) or v_re and v_im (NS);
  // period = T.
  PeriodicOrbit orbit;
  double first = 0.0, second = 0.0;  // mu1, mu2
  // LPC: the period component of the null vector; NS: the angle of the
  // multiplier e^(i theta), in (0, pi) at the start and continued as a real
  // unknown (it may leave that interval); PD: unused (0).
  double theta = 0.0;
};

// a + scale b (b on a's mesh).
CycleCurveState Combine(const CycleCurveState& a, double scale, const CycleCurveState& b);
CycleCurveState RemeshState(const CycleCurveState& y, const Eigen::VectorXd& mesh);
// The orbit rows (u) alone, with the period.
PeriodicOrbit OrbitPart(const CycleCurveState& y, int state_count);

class CycleCurveSystem {
 public:
  CycleCurveSystem(ModelPtr model, const OperatingPoint& base, ParameterPair parameters,
                   CycleBifurcationKind kind, int ncol);

  CycleBifurcationKind kind() const { return kind_; }
  ParameterPair parameters() const { return parameters_; }
  int state_count() const { return n_; }
  // Rows of the stacked orbit: 2n (LPC, PD) or 3n (NS).
  int stacked_dimension() const { return stacked_; }
  // Scalar unknowns: T, mu1, mu2, and theta for LPC and NS.
  int scalar_count() const { return kind_ == CycleBifurcationKind::kPeriodDoubling ? 3 : 4; }
  const Model& model() const { return *model_; }
  const CollocationSystem& orbit_system() const { return orbit_system_; }
  // The operating point of state x at the state's parameter values.
  OperatingPoint At(const Eigen::VectorXd& x, const CycleCurveState& y) const;

  // The scalars as a vector (T, mu1, mu2[, theta]) and back.
  Eigen::VectorXd Scalars(const CycleCurveState& y) const;
  void SetScalars(const Eigen::VectorXd& scalars, CycleCurveState* y) const;

  // Residuals: collocation (NCOL N x NTST), boundary (N) and the integral
  // conditions (scalar_count() - 1), with `reference` the previous point
  // (its u' and v for the phase conditions). False when f is not finite.
  bool Residual(const CycleCurveState& y, const CycleCurveState& reference,
                Eigen::MatrixXd* collocation, Eigen::VectorXd* boundary,
                Eigen::VectorXd* integrals) const;

  // The Jacobian at y into `solver`, bordered by the integral conditions
  // and, as last row, the arclength condition along `direction`. False when
  // singular or not finite.
  bool Factor(const CycleCurveState& y, const CycleCurveState& reference,
              const CycleCurveState& direction, CondensedSolver* solver) const;

  // sum of the stacked inner product and the scalars' products (the
  // arclength metric).
  double Dot(const CycleCurveState& a, const CycleCurveState& b) const;

 private:
  void FillBlocks(const CycleCurveState& y, CondensedSolver* solver, double* sum) const;
  Eigen::MatrixXd BoundaryStart(const CycleCurveState& y) const;
  Eigen::MatrixXd BoundaryExtra(const CycleCurveState& y) const;
  // The rows of the integral conditions (each N x nodes) and their scalar
  // coefficients (rows x scalar_count()).
  void IntegralRows(const CycleCurveState& y, const CycleCurveState& reference,
                    std::vector<Eigen::MatrixXd>* rows, Eigen::MatrixXd* scalars) const;

  ModelPtr model_;
  OperatingPoint base_;
  ParameterPair parameters_;
  CycleBifurcationKind kind_;
  int n_ = 0, stacked_ = 0;
  CollocationSystem orbit_system_;  // the orbit alone: quadrature and its Jacobian
};

}  // namespace bifctl
