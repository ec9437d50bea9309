// Location of a branch point of an equilibrium branch by a defining system
// that is regular there (Govaerts, Numerical Methods for Bifurcations of
// Dynamical Equilibria, 2000, sec. 6.1): for y = (x, mu), F_y = [f_x f_mu],
//   f(y) + beta psi = 0,   F_y(y)^T psi = 0,   psi^T psi = 1,
// in the 2n + 2 unknowns (y, beta, psi). At a simple branch point beta = 0
// and psi spans the left null space of F_y. The pseudo-arclength corrector
// is singular exactly there, so points on the branch near a branch point
// are accurate only to about sqrt(rounding); this system gives the point to
// rounding. Its Jacobian needs psi^T D2F, from the exact second derivatives.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

struct BranchPointSolution {
  Eigen::VectorXd y;    // (x, mu) at the branch point
  Eigen::VectorXd psi;  // left null vector of [f_x f_mu], unit
  int iterations = 0;
};

// Newton from `guess` (x, mu); `base` holds the other parameters and the
// inputs. nullopt when the iteration does not converge to `tolerance`
// (relative, in y) within `max_iterations`.
std::optional<BranchPointSolution> SolveBranchPointSystem(const Model& model,
                                                          const OperatingPoint& base, int parameter,
                                                          const Eigen::VectorXd& guess,
                                                          double tolerance = 1e-13,
                                                          int max_iterations = 20);

// psi^T D2F(y)[., .] over the extended variables (x, mu): (n + 1) x (n + 1).
Eigen::MatrixXd ContractedHessian(const Model& model, const OperatingPoint& at, int parameter,
                                  const Eigen::VectorXd& psi);

}  // namespace bifctl
