// Six-degree-of-freedom rigid-body equations, generic in the scalar type T
// (double or a jet of model/jet.hpp) so that models built on them have exact
// derivatives. Units are those of the caller, consistently (e.g. ft, slug,
// lbf, s, rad; or m, kg, N, s, rad).
//
// Axes: body x forward, y right, z down; earth axes north, east, down
// (altitude positive up). Angular velocity omega = (p, q, r) in rad/s.
// Inertia: Ixx, Iyy, Izz and the products Ixy = int x y dm, Ixz = int x z dm,
// Iyz = int y z dm; the tensor is [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz],
// [-Ixz, -Iyz, Izz]]. The moment equations are the vector form
//   I omega' = M - omega x (I omega + h)
// with h the angular momentum of spinning rotors (engine), fixed in the body.
// This is the paper's (2.4)-(2.6) for Ixy = Iyz = 0 up to two sign misprints
// there (see docs/aircraft.md); the F-16 check case confirms the form.
#pragma once

#include <array>
#include <cmath>

#include "bifctl/model/jet.hpp"

namespace bifctl {

template <class T>
using Vec3 = std::array<T, 3>;

template <class T>
Vec3<T> Cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

template <class T>
T Dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class T>
struct InertiaTensor {
  T ixx, iyy, izz;                             // mass * length^2
  T ixy = T(0.0), ixz = T(0.0), iyz = T(0.0);  // products, int x y dm etc.
};

// I omega (angular momentum of the rigid body).
template <class T>
Vec3<T> Multiply(const InertiaTensor<T>& i, const Vec3<T>& w) {
  return {i.ixx * w[0] - i.ixy * w[1] - i.ixz * w[2], -i.ixy * w[0] + i.iyy * w[1] - i.iyz * w[2],
          -i.ixz * w[0] - i.iyz * w[1] + i.izz * w[2]};
}

// I^-1 m, by the adjugate of the symmetric tensor.
template <class T>
Vec3<T> Solve(const InertiaTensor<T>& i, const Vec3<T>& m) {
  const T a = i.ixx, b = -i.ixy, c = -i.ixz, d = i.iyy, e = -i.iyz, f = i.izz;
  // [[a b c] [b d e] [c e f]]
  const T c00 = d * f - e * e, c01 = c * e - b * f, c02 = b * e - c * d;
  const T c11 = a * f - c * c, c12 = b * c - a * e, c22 = a * d - b * b;
  const T det = a * c00 + b * c01 + c * c02;
  const T inv = T(1.0) / det;
  return {(c00 * m[0] + c01 * m[1] + c02 * m[2]) * inv,
          (c01 * m[0] + c11 * m[1] + c12 * m[2]) * inv,
          (c02 * m[0] + c12 * m[1] + c22 * m[2]) * inv};
}

// omega' (rad/s^2) from I omega' = M - omega x (I omega + h).
template <class T>
Vec3<T> AngularAcceleration(const InertiaTensor<T>& inertia, const Vec3<T>& omega,
                            const Vec3<T>& moment, const Vec3<T>& rotor_momentum) {
  Vec3<T> h = Multiply(inertia, omega);
  for (int k = 0; k < 3; ++k) h[k] = h[k] + rotor_momentum[k];
  const Vec3<T> gyro = Cross(omega, h);
  return Solve(inertia, Vec3<T>{moment[0] - gyro[0], moment[1] - gyro[1], moment[2] - gyro[2]});
}

// (2.1)-(2.3): (u', v', w') = a - omega x v_body, with `specific_force` a the
// total non-gravitational force per mass plus gravity, in body axes.
template <class T>
Vec3<T> BodyAcceleration(const Vec3<T>& velocity, const Vec3<T>& omega,
                         const Vec3<T>& specific_force) {
  const Vec3<T> c = Cross(omega, velocity);
  return {specific_force[0] - c[0], specific_force[1] - c[1], specific_force[2] - c[2]};
}

// Gravity g (down) in body axes, from Euler angles (roll phi, pitch theta).
template <class T>
Vec3<T> GravityInBody(const T& g, const T& phi, const T& theta) {
  using std::cos, std::sin;
  const T ct = cos(theta);
  return {-g * sin(theta), g * ct * sin(phi), g * ct * cos(phi)};
}

// Euler-angle (3-2-1) kinematics: (phi', theta', psi'). Singular at
// theta = +-90 deg: use quaternions there.
template <class T>
Vec3<T> EulerAngleRates(const T& phi, const T& theta, const Vec3<T>& omega) {
  using std::cos, std::sin, std::tan;
  const T sp = sin(phi), cp = cos(phi);
  const T qr = omega[1] * sp + omega[2] * cp;
  return {omega[0] + tan(theta) * qr, omega[1] * cp - omega[2] * sp, qr / cos(theta)};
}

// Attitude quaternion e = (e0, e1, e2, e3), scalar first, rotating earth
// (NED) into body axes; any non-zero norm (the formulas divide by |e|^2).
template <class T>
using Quaternion = std::array<T, 4>;

// e' = (1/2) e * (0, omega) + k (1 - |e|^2) e; the second term (gain k in
// 1/s, 0 for the exact kinematics) pulls the norm back to 1 numerically.
template <class T>
Quaternion<T> QuaternionRate(const Quaternion<T>& e, const Vec3<T>& omega, double norm_gain = 0.0) {
  const T &p = omega[0], &q = omega[1], &r = omega[2];
  Quaternion<T> d = {-0.5 * (p * e[1] + q * e[2] + r * e[3]),
                     0.5 * (p * e[0] + r * e[2] - q * e[3]), 0.5 * (q * e[0] - r * e[1] + p * e[3]),
                     0.5 * (r * e[0] + q * e[1] - p * e[2])};
  if (norm_gain != 0.0) {
    const T c = norm_gain * (1.0 - (e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]));
    for (int k = 0; k < 4; ++k) d[k] = d[k] + c * e[k];
  }
  return d;
}

// Gravity in body axes from the attitude quaternion.
template <class T>
Vec3<T> GravityInBody(const T& g, const Quaternion<T>& e) {
  const T n2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
  const T s = g / n2;
  return {2.0 * s * (e[1] * e[3] - e[0] * e[2]), 2.0 * s * (e[2] * e[3] + e[0] * e[1]),
          s * (e[0] * e[0] - e[1] * e[1] - e[2] * e[2] + e[3] * e[3])};
}

// The quaternion of the Euler angles (3-2-1: yaw psi, pitch theta, roll phi).
inline Quaternion<double> QuaternionFromEuler(double phi, double theta, double psi) {
  const double cr = std::cos(phi / 2), sr = std::sin(phi / 2), cp = std::cos(theta / 2),
               sp = std::sin(theta / 2), cy = std::cos(psi / 2), sy = std::sin(psi / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// Body vector expressed in earth axes (north, east, down), Euler angles.
template <class T>
Vec3<T> BodyToEarth(const Vec3<T>& v, const T& phi, const T& theta, const T& psi) {
  using std::cos, std::sin;
  const T cf = cos(phi), sf = sin(phi), ct = cos(theta), st = sin(theta), cs = cos(psi),
          ss = sin(psi);
  return {ct * cs * v[0] + (sf * st * cs - cf * ss) * v[1] + (cf * st * cs + sf * ss) * v[2],
          ct * ss * v[0] + (sf * st * ss + cf * cs) * v[1] + (cf * st * ss - sf * cs) * v[2],
          -st * v[0] + sf * ct * v[1] + cf * ct * v[2]};
}

// (north', east', altitude') with altitude positive up.
template <class T>
Vec3<T> NavigationRates(const Vec3<T>& velocity, const T& phi, const T& theta, const T& psi) {
  Vec3<T> ned = BodyToEarth(velocity, phi, theta, psi);
  ned[2] = -ned[2];
  return ned;
}

// (2.8): body velocity from airspeed V, angle of attack alpha, sideslip beta.
template <class T>
Vec3<T> BodyVelocity(const T& speed, const T& alpha, const T& beta) {
  using std::cos, std::sin;
  const T cb = cos(beta);
  return {speed * cos(alpha) * cb, speed * sin(beta), speed * sin(alpha) * cb};
}

// (2.8) the other way: (V, alpha, beta) of a body velocity (u > 0 region).
template <class T>
Vec3<T> WindAngles(const Vec3<T>& v) {
  using std::asin, std::atan2, std::sqrt;
  const T speed = sqrt(Dot(v, v));
  return {speed, atan2(v[2], v[0]), asin(v[1] / speed)};
}

// (2.9): the aerodynamic force in body axes from lift L (normal to the
// velocity, in the plane of symmetry), drag D (against the velocity) and
// side force C (along the wind y axis):
//   X = L sin(alpha) - D cos(alpha) cos(beta) - C cos(alpha) sin(beta)
//   Y = -D sin(beta) + C cos(beta)
//   Z = -L cos(alpha) - D sin(alpha) cos(beta) - C sin(alpha) sin(beta).
// (The paper prints Y = D sin(beta): drag opposes the velocity, so the sign
// is minus.)
template <class T>
Vec3<T> WindForceToBody(const T& lift, const T& drag, const T& side, const T& alpha,
                        const T& beta) {
  using std::cos, std::sin;
  const T ca = cos(alpha), sa = sin(alpha), cb = cos(beta), sb = sin(beta);
  return {lift * sa - drag * ca * cb - side * ca * sb, -drag * sb + side * cb,
          -lift * ca - drag * sa * cb - side * sa * sb};
}

// The translational equations in wind axes: (V', alpha', beta') for the
// specific force a (force per mass including gravity, body axes):
//   V'     = a_x cos(alpha) cos(beta) + a_y sin(beta) + a_z sin(alpha) cos(beta)
//   alpha' = q - tan(beta) (p cos(alpha) + r sin(alpha))
//            + (a_z cos(alpha) - a_x sin(alpha)) / (V cos(beta))
//   beta'  = p sin(alpha) - r cos(alpha)
//            + (a_y cos(beta) - (a_x cos(alpha) + a_z sin(alpha)) sin(beta)) / V
// the same motion as (2.1)-(2.3) through (2.8).
template <class T>
Vec3<T> WindAxisRates(const T& speed, const T& alpha, const T& beta, const Vec3<T>& omega,
                      const Vec3<T>& specific_force) {
  using std::cos, std::sin, std::tan;
  const T ca = cos(alpha), sa = sin(alpha), cb = cos(beta), sb = sin(beta);
  const Vec3<T>& a = specific_force;
  const T &p = omega[0], &q = omega[1], &r = omega[2];
  return {a[0] * ca * cb + a[1] * sb + a[2] * sa * cb,
          q - tan(beta) * (p * ca + r * sa) + (a[2] * ca - a[0] * sa) / (speed * cb),
          p * sa - r * ca + (a[1] * cb - (a[0] * ca + a[2] * sa) * sb) / speed};
}

// Everything acting on the body at one instant (body axes).
template <class T>
struct RigidBodyLoads {
  T mass;
  InertiaTensor<T> inertia;
  Vec3<T> force;   // aerodynamic + propulsive, without gravity
  Vec3<T> moment;  // about the centre of mass
  Vec3<T> rotor_momentum = {T(0.0), T(0.0), T(0.0)};
  T gravity = T(0.0);  // g; 0 switches gravity off
};

// Wind-axis six-degree-of-freedom state, in this order:
//   V, alpha, beta, p, q, r, phi, theta, psi [, north, east, altitude]
// (with_position: 12 states, else 9). Writes the derivatives.
template <class T>
void WindAxisSixDofRates(const T* x, const RigidBodyLoads<T>& loads, bool with_position, T* xdot) {
  const Vec3<T> omega = {x[3], x[4], x[5]};
  const Vec3<T> g = GravityInBody(loads.gravity, x[6], x[7]);
  const T inv_m = T(1.0) / loads.mass;
  const Vec3<T> a = {loads.force[0] * inv_m + g[0], loads.force[1] * inv_m + g[1],
                     loads.force[2] * inv_m + g[2]};
  const Vec3<T> wind = WindAxisRates(x[0], x[1], x[2], omega, a);
  const Vec3<T> wdot =
      AngularAcceleration(loads.inertia, omega, loads.moment, loads.rotor_momentum);
  const Vec3<T> euler = EulerAngleRates(x[6], x[7], omega);
  for (int k = 0; k < 3; ++k) {
    xdot[k] = wind[k];
    xdot[3 + k] = wdot[k];
    xdot[6 + k] = euler[k];
  }
  if (with_position) {
    const Vec3<T> nav = NavigationRates(BodyVelocity(x[0], x[1], x[2]), x[6], x[7], x[8]);
    for (int k = 0; k < 3; ++k) xdot[9 + k] = nav[k];
  }
}

// Body-axis state with the attitude quaternion, in this order:
//   u, v, w, p, q, r, e0, e1, e2, e3 [, north, east, altitude]
// valid at every attitude (no Euler-angle singularity).
template <class T>
void BodyAxisQuaternionRates(const T* x, const RigidBodyLoads<T>& loads, bool with_position,
                             T* xdot, double norm_gain = 0.0) {
  const Vec3<T> v = {x[0], x[1], x[2]};
  const Vec3<T> omega = {x[3], x[4], x[5]};
  const Quaternion<T> e = {x[6], x[7], x[8], x[9]};
  const Vec3<T> g = GravityInBody(loads.gravity, e);
  const T inv_m = T(1.0) / loads.mass;
  const Vec3<T> a = {loads.force[0] * inv_m + g[0], loads.force[1] * inv_m + g[1],
                     loads.force[2] * inv_m + g[2]};
  const Vec3<T> vdot = BodyAcceleration(v, omega, a);
  const Vec3<T> wdot =
      AngularAcceleration(loads.inertia, omega, loads.moment, loads.rotor_momentum);
  const Quaternion<T> edot = QuaternionRate(e, omega, norm_gain);
  for (int k = 0; k < 3; ++k) {
    xdot[k] = vdot[k];
    xdot[3 + k] = wdot[k];
  }
  for (int k = 0; k < 4; ++k) xdot[6 + k] = edot[k];
  if (with_position) {
    // Rotate v to earth axes with the quaternion: C^T v.
    const T n2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
    const T &a0 = e[0], &a1 = e[1], &a2 = e[2], &a3 = e[3];
    const T c11 = a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3, c12 = 2.0 * (a1 * a2 + a0 * a3),
            c13 = 2.0 * (a1 * a3 - a0 * a2), c21 = 2.0 * (a1 * a2 - a0 * a3),
            c22 = a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3, c23 = 2.0 * (a2 * a3 + a0 * a1),
            c31 = 2.0 * (a1 * a3 + a0 * a2), c32 = 2.0 * (a2 * a3 - a0 * a1),
            c33 = a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3;
    const T inv = T(1.0) / n2;
    xdot[10] = (c11 * v[0] + c21 * v[1] + c31 * v[2]) * inv;
    xdot[11] = (c12 * v[0] + c22 * v[1] + c32 * v[2]) * inv;
    xdot[12] = -(c13 * v[0] + c23 * v[1] + c33 * v[2]) * inv;
  }
}

}  // namespace bifctl
