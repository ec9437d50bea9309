// Trim as equilibria: a trim problem is a model (TrimModel) whose states are
// the trim unknowns and whose right-hand side is the vector of trim
// conditions, so SolveEquilibrium solves it and Continue continues it in any
// of its parameters (a control held fixed, the speed, the flight-path angle,
// the turn rate, ...). Works on aircraft models whose states are named V,
// alpha, beta, phi, theta, p, q, r (any subset; f16_flight, f16_long,
// f16_roll, aircraft files) with controls as parameters throttle, elevator,
// aileron, rudder.
//
// Conditions (angular velocity omega = (p, q, r) in body axes):
//   level  steady straight flight: omega = 0, V and flight-path angle gamma
//          given, phi given (0: wings level); unknowns alpha, beta, theta
//          and the controls. Equations: V' = alpha' = beta' = p' = q' = r' = 0
//          and sin(gamma) = cos(alpha) cos(beta) sin(theta)
//            - (sin(beta) sin(phi) + sin(alpha) cos(beta) cos(phi)) cos(theta).
//   turn   steady turn at turn rate Omega (psi' = Omega) about the vertical:
//          omega = Omega (-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta)),
//          beta given (0: coordinated); unknowns alpha, phi, theta and the
//          controls; the same equations as level.
//   spin   steady spin: the same kinematics as a turn with the controls
//          given; unknowns V, alpha, beta, phi, theta, Omega; equations
//          V' = alpha' = beta' = p' = q' = r' = 0 (descent rate free).
//   roll   steady roll, the pseudo-steady states of Schy and Hannah: every
//          state equation of the model is zero (use the roll-coupling form
//          f16_roll, fixed speed, gravity neglected); unknowns all states.
// Any unknown can be exchanged for a given quantity (fix / free), e.g. fix
// elevator and free V to trim for the speed at a given elevator.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

enum class TrimCondition { kLevel, kTurn, kSpin, kRoll };
std::string ToString(TrimCondition condition);  // "level", "turn", "spin", "roll"
std::optional<TrimCondition> TrimConditionFromString(const std::string& text);

struct TrimOptions {
  TrimCondition condition = TrimCondition::kLevel;
  std::vector<std::string> fix;   // unknowns held at their given value instead
  std::vector<std::string> free;  // given quantities solved for instead
  bool IsValid(std::string* why) const;
};

class TrimModel final : public Model {
 public:
  // InputError when the aircraft model lacks what the condition needs or the
  // number of unknowns does not match the number of conditions.
  TrimModel(ModelPtr aircraft, const TrimOptions& options);
  ~TrimModel() override;
  const ModelInfo& info() const override;
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override;
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override;
  // The trim conditions, one equation per line.
  std::vector<std::string> EquationText() const override;

  const ModelPtr& aircraft() const;
  TrimCondition condition() const;
  // The aircraft's operating point (states, parameters incl. controls) of a
  // point of the trim model.
  OperatingPoint AircraftPoint(const OperatingPoint& trim) const;
  // A trim-model point (unknowns and given values) from an aircraft point.
  OperatingPoint TrimPoint(const OperatingPoint& aircraft, double gamma = 0.0,
                           double turn_rate = 0.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bifctl
