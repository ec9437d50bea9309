// Floquet multipliers of a periodic orbit from the condensed collocation
// system (condensed_solver.hpp): the condensed variational equation
// E x(0) + F x(1) = 0 gives x(1) = M x(0) with M the monodromy matrix, and the
// multipliers are the generalised eigenvalues of the pencil (-E, F), computed
// by the QZ algorithm. M itself is never formed, so multipliers near 0 (E
// nearly singular) and very large ones (F nearly singular) are as accurate
// as the pencil, and no product of badly scaled matrices is taken.
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "bifctl/linalg/spectrum.hpp"

namespace bifctl {

struct FloquetMultipliers {
  // Sorted by decreasing modulus; complex pairs adjacent (Im > 0 first).
  Eigen::VectorXcd values;
  int trivial = -1;            // index of the trivial multiplier (nearest 1)
  double trivial_error = 0.0;  // |mu_trivial - 1|: the accuracy indicator
  int unstable_count = 0;      // nontrivial |mu| > 1 + tolerance
  int neutral_count = 0;       // nontrivial ||mu| - 1| <= tolerance
  Stability stability = Stability::kStable;
  // The n - 1 nontrivial multipliers.
  Eigen::VectorXcd Nontrivial() const;
};

// Multipliers of the pencil (-E, F). Infinite ones (F singular) are
// returned as 1e300 in the direction of the eigenvalue.
//
// With `trivial_direction` (f(u(0)), the phase-shift direction, whose
// multiplier is 1) the trivial multiplier is deflated: orthogonal P, Z with
// Z e_1 = f(u(0)) / |f(u(0))| and P^T F f(u(0)) parallel to e_1 reduce the pencil
// to (n - 1) x (n - 1), whose eigenvalues are the nontrivial multipliers.
// They then stay apart from the trivial one even when another multiplier
// passes through 1 (a fold or branch point of cycles), where the full
// pencil has a double eigenvalue that rounding may split into a complex
// pair. The trivial multiplier reported is the full pencil's eigenvalue
// nearest 1.
FloquetMultipliers ComputeFloquetMultipliers(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f,
                                             double tolerance = 1e-6,
                                             const Eigen::VectorXd* trivial_direction = nullptr);

// A real eigenvector v of the pencil for a real multiplier mu:
// (E + mu F) v = 0, |v| = 1 (the right singular vector of least singular
// value).
Eigen::VectorXd FloquetVector(const Eigen::MatrixXd& e, const Eigen::MatrixXd& f,
                              double multiplier);

}  // namespace bifctl
