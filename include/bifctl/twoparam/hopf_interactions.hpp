// The normal forms of the two codimension-two points where a Hopf pair
// meets a second critical eigenvalue: zero-Hopf (fold-Hopf, ZH) and double
// Hopf (Hopf-Hopf, HH), in the conventions of Kuznetsov, Elements of
// Applied Bifurcation Theory (3rd ed., 2004), sec. 8.5 and 8.6, with the
// critical normal forms and their coefficients computed as in Kuznetsov,
// SIAM J. Numer. Anal. 36 (1999) 1104-1124 (docs/two-parameter.md has the
// formulas; B = D2f and C = D3f come from the jets, exact to rounding).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Zero-Hopf: A q0 = 0, A q1 = i omega q1, A^T p0 = 0, A^H p1 = -i omega p1,
// |q0| = |q1| = 1, p0^T q0 = <p1, q1> = 1, q0 with its largest component
// positive. On x = x0 + w0 q0 + 2 Re(w1 q1) + ... the critical normal form is
//   w0' = (1/2) G200 w0^2 + G011 |w1|^2 + (1/6) G300 w0^3 + G111 w0 |w1|^2
//   w1' = i omega w1 + G110 w0 w1 + (1/2) G210 w0^2 w1 + (1/2) G021 w1 |w1|^2
// and Gavrilov's normal form of the unfolding
//   xi' = beta1 + b xi^2 + c |zeta|^2,
//   zeta' = (beta2 + i omega) zeta + d xi zeta + e xi^2 zeta
// has b = G200/2, c = G011, d = G110 - i omega G300 / (3 G200) and
//   e = Re[G210/2 + G110 (Re G021/(2 G011) - G300/(2 G200) + G111/(2 G011))
//          - G021 G200 / (4 G011)].
// The invariants (independent of the scaling of q0, q1 and of any smooth
// change of coordinates): s = sign(b c), theta = Re d / b and E = e / b^2,
// the coefficient of xi^2 zeta once xi is scaled so that b = 1.
struct ZeroHopfNormalForm {
  double omega = 0.0;
  Eigen::VectorXd q0, p0;
  Eigen::VectorXcd q1, p1;
  double g200 = 0.0, g011 = 0.0, g300 = 0.0, g111 = 0.0;
  std::complex<double> g110, g210, g021;
  double b = 0.0, c = 0.0;
  std::complex<double> d;
  double e = 0.0;
  // sign(b c); 0 where b or c is zero, or zero within rounding against the
  // size of B(q0, q0), B(q1, conj q1) (a degenerate point)
  int s = 0;
  double theta = 0.0, E = 0.0;  // zero where b is zero
};
// NumericalError when the Jacobian at `at` has no zero eigenvalue beside a
// pair of nonzero imaginary ones, or a third eigenvalue on the axis.
ZeroHopfNormalForm ComputeZeroHopfNormalForm(const Model& model, const OperatingPoint& at);

// Double Hopf: A q_j = i omega_j q_j, A^H p_j = -i omega_j p_j, |q_j| = 1,
// <p_j, q_j> = 1, omega1 > omega2 > 0. On x = x0 + 2 Re(w1 q1 + w2 q2) + ...
//   w1' = i omega1 w1 + (1/2) G2100 w1 |w1|^2 + G1011 w1 |w2|^2
//   w2' = i omega2 w2 + G1110 w2 |w1|^2 + (1/2) G0021 w2 |w2|^2
// to third order, and the amplitudes r_j = |w_j| obey
//   r1' = r1 (mu1 + p11 r1^2 + p12 r2^2), r2' = r2 (mu2 + p21 r1^2 + p22 r2^2)
// with p11 = Re G2100 / 2, p12 = Re G1011, p21 = Re G1110,
// p22 = Re G0021 / 2. theta = p12 / p22 and delta = p21 / p11 (with the
// signs of p11 and p22) do not depend on the scaling of q1, q2 and select
// the case of the unfolding (Kuznetsov sec. 8.6.2).
struct DoubleHopfNormalForm {
  double omega1 = 0.0, omega2 = 0.0;
  Eigen::VectorXcd q1, p1, q2, p2;
  std::complex<double> g2100, g1011, g1110, g0021;
  double p11 = 0.0, p12 = 0.0, p21 = 0.0, p22 = 0.0;
  double theta = 0.0, delta = 0.0;  // zero where p22, p11 is zero
  // k where omega1 : omega2 is within 1e-3 of k : 1 for k = 1, 2, 3 (a
  // strong resonance: the cubic normal form above is incomplete there, and
  // for k = 1, 2 not defined); 0 otherwise.
  int resonance = 0;
};
// NumericalError when there are not two pairs of nonzero imaginary
// eigenvalues, or the frequencies are in 1:1 or 1:2 resonance.
DoubleHopfNormalForm ComputeDoubleHopfNormalForm(const Model& model, const OperatingPoint& at);

}  // namespace bifctl
