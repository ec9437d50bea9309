// The normal forms of the bifurcations of cycles by periodic normalisation
// (Kuznetsov, Govaerts, Doedel and Dhooge, SIAM J. Numer. Anal. 43, 2005;
// after Iooss 1988). A period doubling: near the orbit x0(t) of period T,
// on the centre manifold x = x0(tau) + xi v(tau) + (1/2) xi^2 h2(tau) + ...,
//   d tau / dt = 1 + a xi^2 + ...,   d xi / dt = c xi^3 + ...,
// with v' = A(t) v, v(T) = -v(0), int_0^T v.v dt = 1 (A = f_x(x0(t)), B and C
// the second and third derivatives of f along the orbit). With the adjoint
// eigenfunctions phi* (periodic, -phi*' = A^T phi*, int_0^T phi*.f(x0) dt =
// 1) and v* (antiperiodic, int_0^T v*.v dt = 1):
//   h2' - A h2 = B(v, v) - 2 a f(x0),  h2 periodic,  int_0^T phi*.h2 dt = 0,
//   a = (1/2) int_0^T phi*.B(v, v) dt,
//   c = (1/6) int_0^T v*.(C(v, v, v) + 3 B(v, h2) - 6 a A v) dt.
// c < 0: the period-doubled orbit born there is stable (supercritical);
// c > 0: it is unstable (subcritical). Every function is computed on the
// collocation mesh of the orbit (the adjoints by collocation of the adjoint
// equation, h2 by a bordered collocation solve), with exact derivatives.
#pragma once

#include <cmath>
#include <complex>
#include <string>

#include "bifctl/cycles/periodic_orbit.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct PeriodDoublingNormalForm {
  double c = 0.0;  // the cubic coefficient (time units of the model)
  double a = 0.0;  // the period's quadratic coefficient
  // The size of the terms whose sum is c: |c| below 1e-8 of it is zero
  // within rounding (a degenerate, generalised period doubling).
  double scale = 0.0;
  // a from the solvability of h2 (the bordered solve) against the
  // quadrature of phi*.B(v, v): their difference measures the accuracy.
  double a_check = 0.0;
  bool degenerate() const { return !(std::abs(c) > 1e-8 * scale); }
  // "supercritical (stable period-2 orbit)", "subcritical (unstable
  // period-2 orbit)" or "degenerate (c = 0 within rounding)".
  std::string Verdict() const;
};

// The normal form of a fold of cycles (LPC), by the same periodic
// normalisation: on x = x0(tau) + xi v(tau) + ...,
//   d tau / dt = 1 - xi + ...,   d xi / dt = b xi^2 + ...,
// with v the Jordan chain of the double multiplier 1: v' = A v + f(x0), v
// periodic, int_0^T v.f(x0) dt = 0; phi* the periodic adjoint
// eigenfunction (at a fold int_0^T phi*.f(x0) dt = 0), int_0^T phi*.v dt =
// 1. The solvability of the xi^2 terms gives
//   b = int_0^T phi*.((1/2) B(v, v) + A v) dt.
// xi > 0 is an orbit of longer period (T / (1 - xi)). b != 0: two orbits
// meet and vanish; of the two, the one of longer period attracts in the
// critical direction when b < 0, the one of shorter period when b > 0.
// b = 0: a cusp of cycles (CPC), where three orbits meet.
struct FoldOfCyclesNormalForm {
  double b = 0.0;      // the quadratic coefficient (1 / time units of the model)
  double scale = 0.0;  // the size of the terms whose sum is b
  // |int phi*.f dt| / (|phi*| |f|): zero at an exact fold, its size the
  // distance of the orbit from one.
  double fold_residual = 0.0;
  bool degenerate() const { return !(std::abs(b) > 1e-8 * scale); }
  // "the longer-period orbit attracts (b < 0)", "the shorter-period orbit
  // attracts (b > 0)" or "degenerate (b = 0 within rounding: a cusp of
  // cycles)".
  std::string Verdict() const;
};

// At a fold of cycles. NumericalError when the multiplier 1 is not double
// with a Jordan block (no fold, or a semisimple pair as with a period
// independent of the amplitude) or a solve is singular.
FoldOfCyclesNormalForm ComputeFoldOfCyclesNormalForm(const Model& model, const OperatingPoint& at,
                                                     const PeriodicOrbit& orbit);

// The normal form of a Neimark-Sacker (torus) bifurcation of cycles, by the
// same periodic normalisation: with the Floquet multipliers e^(+-i theta)
// (0 < theta < pi) and the periodic eigenfunction v = e^(-i theta t / T) w
// (w' = A w, w(T) = e^(i theta) w(0)), v' = A v - (i theta / T) v,
// int_0^T |v|^2 dt = 1, on x = x0(tau) + xi v + conj(xi v) + ...:
//   d tau / dt = 1 + a |xi|^2,   d xi / dt = (i theta / T) xi + d xi |xi|^2,
//   a = int_0^T phi*.B(v, conj v) dt,
//   h11' - A h11 = B(v, conj v) - a f(x0)  (periodic, int phi*.h11 = 0),
//   h20' - A h20 + 2 (i theta / T) h20 = B(v, v)  (periodic),
//   d = (1/2) int_0^T conj(v*).(C(v, v, conj v) + B(conj v, h20)
//                               + 2 B(v, h11) - 2 a v') dt,
// v* the periodic adjoint eigenfunction (v*' = -A^T v* - (i theta / T) v*,
// int_0^T conj(v*).v dt = 1). Re d < 0: the invariant torus born there is
// stable (supercritical); Re d > 0: unstable (subcritical). h20 does not
// exist at the strong resonances 1:2 and 1:3 (a NumericalError there).
struct NeimarkSackerNormalForm {
  std::complex<double> d;
  double a = 0.0;
  double theta = 0.0;    // the multipliers' angle, in (0, pi)
  double scale = 0.0;    // the size of the terms whose sum is d
  double a_check = 0.0;  // a by quadrature (a itself from the bordered solve)
  bool degenerate() const { return !(std::abs(d.real()) > 1e-8 * scale); }
  // "supercritical (stable invariant torus)", "subcritical (unstable
  // invariant torus)" or "degenerate (Re d = 0 within rounding)".
  std::string Verdict() const;
};

// At a Neimark-Sacker point (the orbit has a complex pair of multipliers on
// the unit circle). NumericalError when it has none or a solve is singular.
NeimarkSackerNormalForm ComputeNeimarkSackerNormalForm(const Model& model, const OperatingPoint& at,
                                                       const PeriodicOrbit& orbit);

// At a period doubling: `orbit` (with its period) at the operating point
// `at` (its parameters; the states unused). NumericalError when the orbit
// has no Floquet multiplier near -1 or a linear solve is singular.
PeriodDoublingNormalForm ComputePeriodDoublingNormalForm(const Model& model,
                                                         const OperatingPoint& at,
                                                         const PeriodicOrbit& orbit);

}  // namespace bifctl
