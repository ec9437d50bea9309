// Coefficients at a simple zero eigenvalue (math notes, "Stationary
// bifurcation"): folds with l Q0(r,r) and l f_mu; branch points with beta1
// (transcritical) or beta2 (pitchfork) and the branch shape mu1, mu2.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct ZeroEigenvectors {
  Eigen::VectorXd r;  // L0 r = 0, r_k = 1
  Eigen::VectorXd l;  // l L0 = 0, l r = 1
  int normalise_component = 0;
  Eigen::VectorXcd noncritical_eigenvalues;
};

// r and l at a simple zero eigenvalue; r normalised with component k = 1
// (or the largest component when r_k vanishes).
ZeroEigenvectors ComputeZeroEigenvectors(const Eigen::MatrixXd& jacobian,
                                         int normalise_component = 0);

struct FoldNormalForm {
  OperatingPoint point;
  std::string parameter_name;
  double mu_c = 0.0;
  ZeroEigenvectors vectors;
  double l_q0_rr = 0.0;  // l Q0(r, r)
  double l_f_mu = 0.0;   // l f_mu
  // Near the fold mu - mu_c = curvature eps^2, curvature = -lQ0rr / lfmu:
  // the two equilibria exist for sign(mu - mu_c) = sign(curvature).
  double curvature() const { return -l_q0_rr / l_f_mu; }
};

enum class BranchPointKind { kTranscritical, kPitchfork };
std::string ToString(BranchPointKind k);

struct BranchPointNormalForm {
  OperatingPoint point;
  std::string parameter_name;
  double mu_c = 0.0;
  ZeroEigenvectors vectors;
  double transversality = 0.0;  // alpha'(mu_c) along the branch
  BranchPointKind kind = BranchPointKind::kTranscritical;
  double beta1 = 0.0;  // l Q0(r, r)
  double mu1 = 0.0;    // -beta1 / alpha'
  double beta2 = 0.0;  // pitchfork: 2 [2 l Q0(r, a0) + l C0(r, r, r)]
  double mu2 = 0.0;    // -beta2 / (2 alpha')
};

// beta1 = l Q0(r, r) and beta2 = 2 [2 l Q0(r, a0) + l C0(r, r, r)] at a
// simple zero eigenvalue (no branch needed).
struct StationaryCoefficients {
  ZeroEigenvectors vectors;
  double beta1 = 0.0;
  double beta2 = 0.0;
};
StationaryCoefficients ComputeStationaryCoefficients(const Model& model, const OperatingPoint& at,
                                                     int normalise_component = 0);

FoldNormalForm ComputeFoldNormalForm(const Model& model, const OperatingPoint& at, int parameter,
                                     int normalise_component = 0);

// At points[index] of `branch` (its tangent gives the direction along the
// branch for alpha').
BranchPointNormalForm ComputeBranchPointNormalForm(const Model& model, const Branch& branch,
                                                   int index, int normalise_component = 0);

}  // namespace bifctl
