// Codimension-two points on curves of folds and Hopf points: their test
// functions and normal-form coefficients, in the conventions of Kuznetsov,
// Elements of Applied Bifurcation Theory (3rd ed., 2004), ch. 8, with
// B = D2f and C = D3f (docs/two-parameter.md has the formulas).
//
// On a fold curve:
//   BT (Bogdanov-Takens)  w^T v with the unit null vectors (a second zero
//                         eigenvalue: the null vectors become orthogonal)
//   CP (cusp)             w^T B(v, v) (the fold's quadratic coefficient)
//   ZH (zero-Hopf)        prod_{j<k} (lambda_j + lambda_k) over the other
//                         eigenvalues (a pair +-i omega; real pairs +-s,
//                         neutral saddles, are rejected after location)
// On a Hopf curve (kappa = omega^2):
//   BT                    kappa
//   GH (generalised Hopf) l1, Kuznetsov's first Lyapunov coefficient
//   ZH                    prod lambda_j over the other eigenvalues
//   HH (double Hopf)      prod_{j<k} (lambda_j + lambda_k) over the others
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/fold_curve.hpp"
#include "bifctl/twoparam/hopf_curve.hpp"

namespace bifctl {

enum class CodimTwoType { kBogdanovTakens, kCusp, kGeneralisedHopf, kZeroHopf, kDoubleHopf };
// "BT", "CP", "GH", "ZH", "HH"
std::string ToString(CodimTwoType t);
std::optional<CodimTwoType> CodimTwoTypeFromString(const std::string& s);

// The test functions, in this order, and the type each detects.
extern const std::vector<CodimTwoType> kFoldCurveTests;  // BT, CP, ZH
extern const std::vector<CodimTwoType> kHopfCurveTests;  // BT, GH, ZH, HH

std::vector<double> FoldCurveTests(const FoldCurveProblem& problem, const Eigen::VectorXd& z);
std::vector<double> HopfCurveTests(const HopfCurveProblem& problem, const Eigen::VectorXd& z);

// The eigenvalues of `spectrum` other than the critical ones: the one
// nearest zero on a fold curve, the pair nearest the roots of
// lambda^2 = -kappa on a Hopf curve.
Eigen::VectorXcd OtherEigenvaluesOfFold(const Eigen::VectorXcd& eigenvalues);
Eigen::VectorXcd OtherEigenvaluesOfHopf(const Eigen::VectorXcd& eigenvalues, double kappa);

// The cusp coefficient c of xi' = beta1 + beta2 xi + c xi^3 (Kuznetsov sec.
// 8.2): A q = 0, A^T p = 0, |q| = 1, p^T q = 1, h2 = -A^INV B(q, q) (in the
// complement of q), c = (1/6) p^T [C(q,q,q) + 3 B(q, h2)].
struct CuspNormalForm {
  Eigen::VectorXd q, p;
  double c = 0.0;
};
CuspNormalForm ComputeCuspNormalForm(const Model& model, const OperatingPoint& at);

// The Bogdanov-Takens coefficients a, b of w0' = w1, w1' = beta1 + beta2
// w1 + a w0^2 + b w0 w1 (Kuznetsov sec. 8.4): the Jordan chain A q0 = 0,
// A q1 = q0, A^T p1 = 0, A^T p0 = p1 with |q0| = 1, q0^T q1 = 0 and
// p0^T q0 = p1^T q1 = 1, p0^T q1 = p1^T q0 = 0; a = (1/2) p1^T B(q0, q0),
// b = p0^T B(q0, q0) + p1^T B(q0, q1). Their signs do not depend on the
// normalisation; ab < 0 or > 0 tells the two cases of the unfolding.
struct BogdanovTakensNormalForm {
  Eigen::VectorXd q0, q1, p0, p1;
  double a = 0.0, b = 0.0;
};
BogdanovTakensNormalForm ComputeBogdanovTakensNormalForm(const Model& model,
                                                         const OperatingPoint& at);

// The generalised Hopf (Bautin) point: the normal form
//   w' = i omega w + (1/2) G21 w |w|^2 + (1/12) G32 w |w|^4
// for x = x0 + w q + conj(w q) + ..., with A q = i omega q, |q| = 1,
// A^T p = -i omega p, <p, q> = conj(p)^T q = 1 (Kuznetsov 1999, SIAM J.
// Numer. Anal. 36, sec. 3.2; the multilinear forms B, C, D, E = D2f ..
// D5f from the jets). l1 = Re G21 / (2 omega) is the first Lyapunov
// coefficient of the Hopf normal form (bifctl's l1, zero at the point) and
// l2 = Re G32 / (12 omega) the second, with the same division by omega
// (so that for z' = (mu + i) z + c |z|^2 z + d |z|^4 z, l1 = 2 c and
// l2 = 4 d).
struct GeneralisedHopfNormalForm {
  double omega = 0.0;
  Eigen::VectorXcd q, p;
  std::complex<double> g21, g32;
  double l1 = 0.0, l2 = 0.0;
};
// NumericalError when there is no complex pair on the imaginary axis.
GeneralisedHopfNormalForm ComputeGeneralisedHopfNormalForm(const Model& model,
                                                           const OperatingPoint& at);

}  // namespace bifctl
