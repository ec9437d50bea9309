// Hopf normal form: every quantity of the math notes at a Hopf point, with
// the conventions stated there (r_k = 1, l r = 1, beta2 of Howard / Abed and
// Fu, Kuznetsov's l1 with |q| = 1 and <p, q> = 1).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct HopfOptions {
  // Component k of r set to 1 (the paper normalises the first state).
  int normalise_component = 0;
  // Newton refinement of the Hopf point before the coefficients.
  bool refine = true;
  double refine_tolerance = 1e-13;
};

struct HopfNormalForm {
  OperatingPoint point;  // the Hopf point (equilibrium at mu_c)
  int parameter = -1;
  std::string parameter_name;
  double mu_c = 0.0;
  double omega = 0.0;           // critical eigenvalue i omega
  double transversality = 0.0;  // alpha'(mu_c) = d Re(lambda)/d mu
  double frequency_rate = 0.0;  // d Im(lambda)/d mu
  Eigen::VectorXcd noncritical_eigenvalues;
  int normalise_component = 0;
  Eigen::VectorXcd r;  // L0 r = i omega r, r_k = 1
  Eigen::VectorXcd l;  // l L0 = i omega l (row, stored as a vector), l r = 1
  Eigen::VectorXcd a;  // -(1/2) L0^-1 Q0(r, conj r)
  Eigen::VectorXcd b;  // -(1/2) (L0 - 2 i omega)^-1 Q0(r, r)
  // c1 = 2 l Q0(r,a) + l Q0(conj r, b) + (3/4) l C0(r, r, conj r): the cubic
  // normal-form coefficient for x = Re(z r), z' = (lambda + c1 |z|^2) z.
  std::complex<double> c1;
  double beta2 = 0.0;          // 2 Re c1: < 0 supercritical (stable orbits)
  double l1 = 0.0;             // Kuznetsov's first Lyapunov coefficient
  double mu2 = 0.0;            // mu - mu_c = mu2 eps^2
  double tau2 = 0.0;           // T = (2 pi / omega) (1 + tau2 eps^2)
  double refined_shift = 0.0;  // how far the refinement moved mu_c

  bool supercritical() const { return beta2 < 0; }
  // +1: orbits exist for mu > mu_c, -1: for mu < mu_c.
  int side() const { return mu2 > 0 ? +1 : -1; }
  // eps for a parameter value, NaN on the side without orbits.
  double Epsilon(double mu) const;
  // Predicted amplitude of state k (eps |r_k|) and period at mu.
  double PredictedAmplitude(double mu, int state) const;
  double PredictedPeriod(double mu) const;
  double period() const { return 2.0 * M_PI / omega; }
  std::string Verdict() const;
};

// Moves an approximate Hopf point onto Re(lambda) = 0 by Newton iteration
// in the parameter (equilibrium re-solved at each step, exact derivative of
// the eigenvalue). Returns the refined point; NumericalError on failure.
OperatingPoint RefineHopfPoint(const Model& model, const OperatingPoint& guess, int parameter,
                               double tolerance = 1e-13);

// Throws NumericalError if the point has no simple pair of imaginary
// eigenvalues.
HopfNormalForm ComputeHopfNormalForm(const Model& model, const OperatingPoint& at, int parameter,
                                     const HopfOptions& options = {});

// Rate of change of the critical eigenvalue with the parameter along the
// equilibrium branch (the equilibrium moves: dx/dmu = -f_x^-1 f_mu), for a
// direction in parameter space `dp`.
std::complex<double> EigenvalueRate(const Model& model, const OperatingPoint& at,
                                    const Eigen::VectorXd& dp, const Eigen::VectorXcd& r,
                                    const Eigen::VectorXcd& l);

}  // namespace bifctl
