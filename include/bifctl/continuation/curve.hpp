// Pseudo-arclength continuation of a curve F(z) = 0, F: R^(N+1) -> R^N, with
// an exact Jacobian: the engine under the two-parameter curves of folds and
// Hopf points (twoparam/), whose defining systems are CurveProblems. Events
// are sign changes of test functions along the curve, located by the
// Illinois variant of regula falsi on the curve itself. The continuation is
// an iterator over its state; ContinueCurve() is the batch loop.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bifctl {

// The defining system of a curve.
class CurveProblem {
 public:
  virtual ~CurveProblem() = default;
  // N + 1: the number of unknowns.
  virtual int unknowns() const = 0;
  // F(z) (N) and its Jacobian (N x (N + 1)); false where F is not defined
  // (a model evaluation that is not finite, a singular border system).
  virtual bool Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd* residual,
                        Eigen::MatrixXd* jacobian) = 0;
  // Called with every accepted point: minimally augmented systems move
  // their borders there.
  virtual void Accept(const Eigen::VectorXd& z) { (void)z; }
};

// Stop when component `index` of z leaves [min, max].
struct CurveBound {
  int index = 0;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::string name;
};

struct CurveOptions {
  double initial_step = 0.01;
  double min_step = 1e-9;
  double max_step = 0.1;
  int max_steps = 1000;
  std::vector<CurveBound> bounds;
  double newton_tolerance = 1e-10;
  int newton_max_iterations = 8;
  // Events are located to this accuracy in arclength.
  double locate_tolerance = 1e-10;
  bool IsValid(std::string* why) const;
};

enum class CurveTermination {
  kRunning,
  kBound,  // left the box of `bounds` (the last point is on its face)
  kMaxSteps,
  kStepTooSmall,  // the corrector failed even with the minimum step
  kClosed,        // came back to its start: a closed curve
  kSingular,      // no tangent: the Jacobian lost rank
};
std::string ToString(CurveTermination t);

// Test functions along the curve: values at a point (z, tangent t). NaN
// where a test function is not defined there (no sign change is seen across
// such points).
using CurveTestFunctions =
    std::function<std::vector<double>(const Eigen::VectorXd& z, const Eigen::VectorXd& t)>;

struct CurvePoint {
  Eigen::VectorXd z;
  Eigen::VectorXd t;  // unit tangent
  double arclength = 0.0;
  int step = 0;
  std::vector<double> tests;
  // -1 for a regular point; else the index of the test function that
  // vanishes here (an event).
  int event = -1;
  // Events: located to the tolerance, or only bracketed (the corrector
  // failed inside the bracket), with the reason in `note`.
  bool located = true;
  // The test function's sign change is no zero: it is undefined somewhere
  // inside the bracket, or stays large there (a pole). Such events are
  // still returned, for the caller to judge.
  bool not_a_zero = false;
  std::string note;
};

struct Curve {
  std::vector<CurvePoint> points;
  std::vector<int> events;  // indices into points
  CurveTermination termination = CurveTermination::kRunning;
  std::string message;
};

class CurveContinuation {
 public:
  // `start` must solve the problem to the Newton tolerance (it is corrected
  // once more); `direction` orients the first tangent. The problem must
  // outlive the continuation.
  CurveContinuation(CurveProblem* problem, const Eigen::VectorXd& start,
                    const Eigen::VectorXd& direction, const CurveOptions& options,
                    CurveTestFunctions tests = {});
  ~CurveContinuation();
  CurveContinuation(CurveContinuation&&) noexcept;

  bool done() const;
  void Step();
  const Curve& curve() const;
  Curve TakeCurve();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

Curve ContinueCurve(CurveProblem* problem, const Eigen::VectorXd& start,
                    const Eigen::VectorXd& direction, const CurveOptions& options,
                    CurveTestFunctions tests = {});

// The unit null vector of an N x (N + 1) matrix of full rank, with a
// positive inner product with `orientation` (or nullopt when the rank is
// lost).
std::optional<Eigen::VectorXd> CurveTangent(const Eigen::MatrixXd& jacobian,
                                            const Eigen::VectorXd& orientation);

}  // namespace bifctl
