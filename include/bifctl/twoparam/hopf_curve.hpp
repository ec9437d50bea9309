// The curve of Hopf points of equilibria in two parameters, by the minimally
// augmented system of Govaerts (2000, ch. 4) as MatCont uses it: unknowns
// z = (x, p1, p2, kappa), equations
//   f(x, p) = 0,   G_{i1 j1}(x, p, kappa) = 0,   G_{i2 j2}(x, p, kappa) = 0,
// where G is the 2 x 2 block of the solution of the bordered system
//   [A^2 + kappa I  B; C^T 0] [V; G] = [0; I_2],   A = f_x,
// which vanishes exactly where A^2 + kappa I has a two-dimensional null
// space: a pair +-i omega with kappa = omega^2 (a Hopf point), or +-s real
// with kappa = -s^2 (a neutral saddle). The gradient of G is exact,
// G_z = -W^T (A^2 + kappa I)_z V with W from the transposed system and
// (A^2)_z = A_z A + A A_z, from the second derivatives of f (the jets). The
// system is n + 2 equations in n + 3 unknowns, regular along the curve and
// through a Bogdanov-Takens point (kappa = 0), where the Hopf curve goes on
// as a curve of neutral saddles. The two entries of G are the pair whose
// gradients are best conditioned; the borders move to W, V at every accepted
// point.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "bifctl/continuation/curve.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/twoparam/fold_curve.hpp"

namespace bifctl {

class HopfCurveProblem : public CurveProblem {
 public:
  // `at` is a Hopf point with frequency `omega` and critical eigenvector r
  // (L0 r = i omega r) and left eigenvector l (l L0 = i omega l): they start
  // the borders.
  HopfCurveProblem(ModelPtr model, const OperatingPoint& base, ParameterPair parameters,
                   const OperatingPoint& at, const Eigen::VectorXcd& r, const Eigen::VectorXcd& l);

  int unknowns() const override { return n_ + 3; }
  bool Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                Eigen::MatrixXd* jacobian) override;
  void Accept(const Eigen::VectorXd& z) override;

  Eigen::VectorXd Pack(const OperatingPoint& at, double kappa) const;
  OperatingPoint Unpack(const Eigen::VectorXd& z) const;
  static double Kappa(const Eigen::VectorXd& z) { return z[z.size() - 1]; }

  const Model& model() const { return *model_; }
  ParameterPair parameters() const { return parameters_; }

 private:
  struct Bordered {
    Eigen::MatrixXd A;     // f_x
    Eigen::MatrixXd V, W;  // n x 2
    Eigen::Matrix2d G;
  };
  std::optional<Bordered> Solve(const Eigen::VectorXd& z) const;
  // The gradient of G(i, j) with respect to z (n + 3).
  Eigen::VectorXd Gradient(const OperatingPoint& at, const Bordered& s, int i, int j) const;
  // Chooses the two entries of G whose gradients, with f_z, are best
  // conditioned at z.
  void ChooseEntries(const Eigen::VectorXd& z);

  ModelPtr model_;
  OperatingPoint base_;
  ParameterPair parameters_;
  int n_;
  Eigen::MatrixXd B_, C_;  // n x 2 borders
  std::array<std::array<int, 2>, 2> entries_{{{0, 0}, {1, 1}}};
  bool entries_chosen_ = false;
};

}  // namespace bifctl
