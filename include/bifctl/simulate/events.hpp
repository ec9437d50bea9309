// Events: zero crossings of an expression in the model's symbols, located
// on the integrator's dense output, optionally guarded and optionally
// stopping the run. The --event syntax (ParseEvent):
//
//   LHS = RHS                  every crossing of LHS - RHS through zero
//   LHS > RHS                  LHS - RHS rises through zero (and at the
//   LHS < RHS                    start if it already holds): a limit
//   ... if GLHS > GRHS         counted only when the guard holds there
//                              (also <, >=, <=)
//   ..., up | down | either    direction of the crossing (for '=')
//   ..., stop                  end the run at the event
//   ..., name=LABEL            label in the output (default: the text)
//
// e.g. "beta = 0 if p > 0, name=section" (a Poincare section) or
// "abs(phi) > 1.5, stop" (a departure limit). Expressions may use states,
// parameters, inputs and time t.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "bifctl/model/model.hpp"
#include "bifctl/simulate/model_expression.hpp"

namespace bifctl {

enum class CrossingDirection { kEither, kRising, kFalling };
std::string ToString(CrossingDirection d);

enum class GuardComparison { kGreater, kGreaterEqual, kLess, kLessEqual };

struct EventSpec {
  std::string name;
  std::string text;
  // g = LHS - RHS; the event is at g = 0.
  std::shared_ptr<const ModelExpression> function;
  CrossingDirection direction = CrossingDirection::kEither;
  // '>' or '<': fires at the start when it already holds.
  bool limit = false;
  // guard = GLHS - GRHS compared with zero.
  std::shared_ptr<const ModelExpression> guard;
  GuardComparison guard_comparison = GuardComparison::kGreater;
  bool stop = false;

  // Whether a change of g from `before` to `after` is a crossing.
  bool Crosses(double before, double after) const;
  bool GuardHolds(double guard_value) const;
  // Whether a limit already holds at the start (g = `value`).
  bool HoldsAtStart(double value) const;
};

// `info` is the driven model's (with time). InputError quoting the text.
EventSpec ParseEvent(const std::string& text, const ModelInfo& info);

struct EventRecord {
  int event = 0;  // index of the EventSpec
  std::string name;
  double t = 0.0;
  Eigen::VectorXd x;
  bool stopped = false;  // this event ended the run
};

}  // namespace bifctl
