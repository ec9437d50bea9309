// The curve of folds (limit points) of equilibria in two parameters, by the
// minimally augmented system of Govaerts (2000, ch. 4) as MatCont uses it:
// unknowns z = (x, p1, p2), equations
//   f(x, p) = 0,   g(x, p) = 0,
// where g is the last component of the solution of the bordered system
//   [A  b; c^T 0] [v; g] = [0; 1],   A = f_x,
// which vanishes exactly where A is singular. Its gradient is exact,
// g_z = -w^T A_z v with [A^T c; b^T 0] [w; g] = [0; 1], from the second
// derivatives of f (the jets). n + 1 equations in n + 2 unknowns: smaller
// than the standard system in (x, v, p) of 2n + 1 equations, and regular at
// every simple fold whose curve is transversal (l f_p != 0 for one of the
// parameters). The borders b, c move to w, v at every accepted point.
#pragma once

#include <Eigen/Dense>

#include "bifctl/continuation/curve.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// The two parameters of a two-parameter curve (indices into the model's).
struct ParameterPair {
  int first = -1;
  int second = -1;
};

class FoldCurveProblem : public CurveProblem {
 public:
  // `base` holds the inputs and the parameters other than the pair; `at` is
  // a point near the fold (its null vectors start the borders).
  FoldCurveProblem(ModelPtr model, const OperatingPoint& base, ParameterPair parameters,
                   const OperatingPoint& at);

  int unknowns() const override { return n_ + 2; }
  bool Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                Eigen::MatrixXd* jacobian) override;
  void Accept(const Eigen::VectorXd& z) override;

  // z for an operating point, and back.
  Eigen::VectorXd Pack(const OperatingPoint& at) const;
  OperatingPoint Unpack(const Eigen::VectorXd& z) const;
  // The right and left null vectors of f_x at z (v, w of the bordered
  // systems, unit), and g.
  struct NullVectors {
    Eigen::VectorXd v, w;
    double g = 0.0;
  };
  std::optional<NullVectors> Null(const Eigen::VectorXd& z) const;

  const Model& model() const { return *model_; }
  ParameterPair parameters() const { return parameters_; }

 private:
  ModelPtr model_;
  OperatingPoint base_;
  ParameterPair parameters_;
  int n_;
  Eigen::VectorXd b_, c_;
};

}  // namespace bifctl
