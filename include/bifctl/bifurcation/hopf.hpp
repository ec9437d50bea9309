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

// Whether the orbits born at a Hopf point are stable, as far as the cubic
// normal form can tell.
enum class HopfCriticality {
  kSupercritical,  // beta2 < 0: stable orbits in the centre manifold
  kSubcritical,    // beta2 > 0: unstable orbits
  kDegenerate,     // beta2 = 0 within rounding (a generalised Hopf point)
};
std::string ToString(HopfCriticality c);  // "supercritical", "subcritical", "degenerate"

enum class OrbitStability { kStable, kUnstable, kUnknown };
std::string ToString(OrbitStability s);  // "stable", "unstable", "unknown"

struct HopfOptions {
  // Component k of r set to 1 (the paper normalises the first state). When
  // r has no component there, the largest component is used instead (and
  // the normal form says so).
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
  // Noncritical eigenvalues with positive real part (the orbits are then
  // unstable whatever beta2 says) and on the imaginary axis (a
  // codimension-two point: double Hopf; beta2 alone does not decide).
  int other_unstable_count = 0;
  int other_neutral_count = 0;
  int normalise_component = 0;
  int requested_component = 0;  // differs from normalise_component when r_k = 0 there
  Eigen::VectorXcd r;           // L0 r = i omega r, r_k = 1
  Eigen::VectorXcd l;           // l L0 = i omega l (row, stored as a vector), l r = 1
  Eigen::VectorXcd a;           // -(1/2) L0^-1 Q0(r, conj r)
  Eigen::VectorXcd b;           // -(1/2) (L0 - 2 i omega)^-1 Q0(r, r)
  // c1 = 2 l Q0(r,a) + l Q0(conj r, b) + (3/4) l C0(r, r, conj r): the cubic
  // normal-form coefficient for x = Re(z r), z' = (lambda + c1 |z|^2) z.
  std::complex<double> c1;
  double beta2 = 0.0;          // 2 Re c1: < 0 supercritical (stable orbits)
  double l1 = 0.0;             // Kuznetsov's first Lyapunov coefficient
  double mu2 = 0.0;            // mu - mu_c = mu2 eps^2
  double tau2 = 0.0;           // T = (2 pi / omega) (1 + tau2 eps^2)
  double refined_shift = 0.0;  // how far the refinement moved mu_c
  // The size of the terms beta2 is the sum of (2 |2 lQ0(r,a)| + 2 |lQ0(conj
  // r,b)| + 2 |3/4 lC0(r,r,conj r)|): beta2 within 1e-8 of it is zero within
  // rounding, within 1e-4 of it nearly zero (the cubic normal form then
  // holds only very close to the Hopf point).
  double beta2_scale = 0.0;
  // The size of the terms of alpha' = l (dJ/dmu) r: the transversality is
  // zero within rounding below 1e-10 of it.
  double transversality_scale = 0.0;

  HopfCriticality criticality() const;
  bool degenerate() const { return criticality() == HopfCriticality::kDegenerate; }
  bool nearly_degenerate() const;
  // The eigenvalues cross the imaginary axis with nonzero speed.
  bool transversal() const;
  OrbitStability orbit_stability() const;
  // The leading-order predictions (side, eps, amplitudes, period) hold: a
  // transversal, nondegenerate, generic point.
  bool predicts_orbits() const;
  // beta2 < 0 and not degenerate.
  bool supercritical() const { return criticality() == HopfCriticality::kSupercritical; }
  // +1: orbits exist for mu > mu_c, -1: for mu < mu_c (only meaningful
  // where predicts_orbits()).
  int side() const { return mu2 > 0 ? +1 : -1; }
  // eps for a parameter value, NaN on the side without orbits or where
  // predicts_orbits() is false.
  double Epsilon(double mu) const;
  // Predicted amplitude of state k (eps |r_k|) and period at mu.
  double PredictedAmplitude(double mu, int state) const;
  double PredictedPeriod(double mu) const;
  double period() const { return 2.0 * M_PI / omega; }
  // The whole verdict, accounting for every eigenvalue and degeneracy.
  std::string Verdict() const;
  // A few words for tables: "supercritical", "subcritical", "degenerate",
  // "supercritical, orbits unstable", "non-generic", "not transversal".
  std::string ShortVerdict() const;
};

// Moves an approximate Hopf point onto Re(lambda) = 0 by Newton iteration
// in the parameter (equilibrium re-solved at each step, exact derivative of
// the eigenvalue). Returns the refined point; NumericalError on failure.
OperatingPoint RefineHopfPoint(const Model& model, const OperatingPoint& guess, int parameter,
                               double tolerance = 1e-13);

// Throws NumericalError if the point has no simple pair of imaginary
// eigenvalues: none at all, a repeated one (non-generic, e.g. by symmetry),
// or one whose coefficients do not exist (a zero eigenvalue beside it, or
// 2 i omega an eigenvalue: zero-Hopf and 1:2 resonance, where L0 or
// L0 - 2 i omega is singular).
HopfNormalForm ComputeHopfNormalForm(const Model& model, const OperatingPoint& at, int parameter,
                                     const HopfOptions& options = {});

// Rate of change of the critical eigenvalue with the parameter along the
// equilibrium branch (the equilibrium moves: dx/dmu = -f_x^-1 f_mu), for a
// direction in parameter space `dp`.
// `scale`, when given, receives |l| |dJ| |r| / |l r|, the size of the terms
// of the rate (for telling a zero rate from rounding).
std::complex<double> EigenvalueRate(const Model& model, const OperatingPoint& at,
                                    const Eigen::VectorXd& dp, const Eigen::VectorXcd& r,
                                    const Eigen::VectorXcd& l, double* scale = nullptr);

}  // namespace bifctl
