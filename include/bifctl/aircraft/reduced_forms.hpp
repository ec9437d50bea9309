// The reduced forms of the rigid-body equations (rigid_body.hpp) that are
// analysed on their own. Each is the general equations with stated
// assumptions; states are listed in order.
#pragma once

#include "bifctl/aircraft/rigid_body.hpp"

namespace bifctl {

// Roll coupling (Schy and Hannah): alpha, beta, p, q, r at a fixed speed V.
// with_gravity = false: gravity neglected (the classical five-state form;
// steady rolls are its equilibria, the "pseudo-steady states"). With
// with_gravity = true two more states phi, theta carry the gravity terms
// (seven states). `loads.gravity` is used only with gravity.
template <class T>
void RollCouplingRates(const T& speed, const T* x, const RigidBodyLoads<T>& loads,
                       bool with_gravity, T* xdot) {
  const Vec3<T> omega = {x[2], x[3], x[4]};
  const T inv_m = T(1.0) / loads.mass;
  Vec3<T> a = {loads.force[0] * inv_m, loads.force[1] * inv_m, loads.force[2] * inv_m};
  if (with_gravity) {
    const Vec3<T> g = GravityInBody(loads.gravity, x[5], x[6]);
    for (int k = 0; k < 3; ++k) a[k] = a[k] + g[k];
  }
  const Vec3<T> wind = WindAxisRates(speed, x[0], x[1], omega, a);
  const Vec3<T> wdot =
      AngularAcceleration(loads.inertia, omega, loads.moment, loads.rotor_momentum);
  xdot[0] = wind[1];
  xdot[1] = wind[2];
  for (int k = 0; k < 3; ++k) xdot[2 + k] = wdot[k];
  if (with_gravity) {
    const Vec3<T> euler = EulerAngleRates(x[5], x[6], omega);
    xdot[5] = euler[0];
    xdot[6] = euler[1];
  }
}

// Longitudinal motion: V, alpha, q, theta with beta = p = r = phi = 0 held
// (symmetric aircraft, Ixy = Iyz = 0; the lateral equations are dropped):
// V' and alpha' of the wind-axis equations, q' = M / Iyy, theta' = q.
template <class T>
void LongitudinalRates(const T* x, const RigidBodyLoads<T>& loads, T* xdot) {
  const T zero(0.0);
  const Vec3<T> omega = {zero, x[2], zero};
  const Vec3<T> g = GravityInBody(loads.gravity, zero, x[3]);
  const T inv_m = T(1.0) / loads.mass;
  const Vec3<T> a = {loads.force[0] * inv_m + g[0], loads.force[1] * inv_m + g[1],
                     loads.force[2] * inv_m + g[2]};
  const Vec3<T> wind = WindAxisRates(x[0], x[1], zero, omega, a);
  xdot[0] = wind[0];
  xdot[1] = wind[1];
  xdot[2] = loads.moment[1] / loads.inertia.iyy;
  xdot[3] = x[2];
}

// Lateral-directional motion at fixed angle of attack and speed (the form of
// Ross's HP115 model, paper eq. (4.1)): states beta, p, r, phi with q = 0,
// theta = alpha, and small sideslip and roll angle in the force and
// kinematic terms (sin beta -> 0, cos beta -> 1 there, sin phi -> phi,
// cos phi -> 1). `side_force` Y is the aerodynamic side force; `loads.force`
// is not used. Then
//   beta' = p sin(alpha) - r cos(alpha) + (Y / m + g cos(alpha) phi) / V
//   (p', r') from I omega' = M - omega x I omega with omega = (p, 0, r)
//   phi'  = p + tan(alpha) r.
template <class T>
void LateralAtFixedAlphaRates(const T& alpha, const T& speed, const T* x, const T& side_force,
                              const RigidBodyLoads<T>& loads, T* xdot) {
  using std::cos, std::tan;
  const T zero(0.0);
  const Vec3<T> omega = {x[1], zero, x[2]};
  // Specific force with the small-angle gravity term g cos(theta) phi.
  const Vec3<T> a = {zero, side_force / loads.mass + loads.gravity * cos(alpha) * x[3], zero};
  const Vec3<T> wind = WindAxisRates(speed, alpha, zero, omega, a);
  const Vec3<T> wdot =
      AngularAcceleration(loads.inertia, omega, loads.moment, loads.rotor_momentum);
  xdot[0] = wind[2];
  xdot[1] = wdot[0];
  xdot[2] = wdot[2];
  xdot[3] = x[1] + tan(alpha) * x[2];
}

// The state sets an aircraft model offers: kFull V, alpha, beta, phi, theta,
// psi, p, q, r, north, east, altitude (and the engine state, which the
// model adds); kFlight the first eight without psi; kLongitudinal V, alpha,
// theta, q; the roll-coupling forms above.
enum class AircraftForm { kFull, kFlight, kLongitudinal, kRollCoupling, kRollCouplingWithGravity };

// The motion variables of every form (zero where a form does not have them).
template <class T>
struct MotionVariables {
  T speed, alpha, beta, phi, theta, psi, p, q, r;
};

// The motion variables of `form` from its state x, and the altitude. What a
// form has no state for comes from the fixed flight condition `condition`:
// the altitude, and for the roll-coupling forms the speed before it.
template <class T>
MotionVariables<T> UnpackMotion(AircraftForm form, const T* x, const T* condition, T* altitude) {
  const T zero(0.0);
  MotionVariables<T> m{zero, zero, zero, zero, zero, zero, zero, zero, zero};
  switch (form) {
    case AircraftForm::kFull:
      m = {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8]};
      *altitude = x[11];
      break;
    case AircraftForm::kFlight:
      m = {x[0], x[1], x[2], x[3], x[4], zero, x[5], x[6], x[7]};
      *altitude = condition[0];
      break;
    case AircraftForm::kLongitudinal:
      m.speed = x[0], m.alpha = x[1], m.theta = x[2], m.q = x[3];
      *altitude = condition[0];
      break;
    case AircraftForm::kRollCoupling:
    case AircraftForm::kRollCouplingWithGravity:
      m.alpha = x[0], m.beta = x[1], m.p = x[2], m.q = x[3], m.r = x[4];
      m.speed = condition[0];
      *altitude = condition[1];
      if (form == AircraftForm::kRollCouplingWithGravity) m.phi = x[5], m.theta = x[6];
      break;
  }
  return m;
}

// The right-hand side of `form` from the loads, in the form's state order
// (kFull: the first twelve rates). One place for every aircraft model.
template <class T>
void MotionRates(AircraftForm form, const MotionVariables<T>& m, const RigidBodyLoads<T>& loads,
                 T* f) {
  if (form == AircraftForm::kRollCoupling || form == AircraftForm::kRollCouplingWithGravity) {
    const T xs[7] = {m.alpha, m.beta, m.p, m.q, m.r, m.phi, m.theta};
    RollCouplingRates(m.speed, xs, loads, form == AircraftForm::kRollCouplingWithGravity, f);
    return;
  }
  if (form == AircraftForm::kLongitudinal) {
    const T xs[4] = {m.speed, m.alpha, m.q, m.theta};
    T rates[4];
    LongitudinalRates(xs, loads, rates);
    f[0] = rates[0], f[1] = rates[1], f[2] = rates[3], f[3] = rates[2];
    return;
  }
  const Vec3<T> omega = {m.p, m.q, m.r};
  const Vec3<T> g = GravityInBody(loads.gravity, m.phi, m.theta);
  const T inv_m = T(1.0) / loads.mass;
  const Vec3<T> a = {loads.force[0] * inv_m + g[0], loads.force[1] * inv_m + g[1],
                     loads.force[2] * inv_m + g[2]};
  const Vec3<T> wind = WindAxisRates(m.speed, m.alpha, m.beta, omega, a);
  const Vec3<T> wdot =
      AngularAcceleration(loads.inertia, omega, loads.moment, loads.rotor_momentum);
  const Vec3<T> euler = EulerAngleRates(m.phi, m.theta, omega);
  f[0] = wind[0], f[1] = wind[1], f[2] = wind[2];
  f[3] = euler[0], f[4] = euler[1];
  if (form == AircraftForm::kFlight) {
    f[5] = wdot[0], f[6] = wdot[1], f[7] = wdot[2];
    return;
  }
  f[5] = euler[2];
  f[6] = wdot[0], f[7] = wdot[1], f[8] = wdot[2];
  const Vec3<T> nav =
      NavigationRates(BodyVelocity(m.speed, m.alpha, m.beta), m.phi, m.theta, m.psi);
  f[9] = nav[0], f[10] = nav[1], f[11] = nav[2];
}

}  // namespace bifctl
