// The rigid-body equations against conservation laws, the closed-form
// torque-free precession, the wind-axis form (2.8)-(2.9) and the HP115
// model written as a reduction of the general equations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bifctl/aircraft/reduced_forms.hpp"
#include "bifctl/aircraft/rigid_body.hpp"
#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl {
namespace {

// A body with all six inertia components (kg m^2), positive definite.
InertiaTensor<double> FullTensor() { return {1200.0, 3400.0, 4100.0, 150.0, 220.0, -90.0}; }

template <class F>
std::vector<double> Rk4Step(const std::vector<double>& x, double h, F rhs) {
  const int n = static_cast<int>(x.size());
  std::vector<double> k1(n), k2(n), k3(n), k4(n), y(n), out(n);
  rhs(x.data(), k1.data());
  for (int i = 0; i < n; ++i) y[i] = x[i] + 0.5 * h * k1[i];
  rhs(y.data(), k2.data());
  for (int i = 0; i < n; ++i) y[i] = x[i] + 0.5 * h * k2[i];
  rhs(y.data(), k3.data());
  for (int i = 0; i < n; ++i) y[i] = x[i] + h * k3[i];
  rhs(y.data(), k4.data());
  for (int i = 0; i < n; ++i) out[i] = x[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return out;
}

// Body vector to earth axes with the quaternion (C^T v).
Vec3<double> ToEarth(const double* e, const Vec3<double>& v) {
  const double n2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
  const double a0 = e[0], a1 = e[1], a2 = e[2], a3 = e[3];
  const double c[3][3] = {
      {a0 * a0 + a1 * a1 - a2 * a2 - a3 * a3, 2 * (a1 * a2 + a0 * a3), 2 * (a1 * a3 - a0 * a2)},
      {2 * (a1 * a2 - a0 * a3), a0 * a0 - a1 * a1 + a2 * a2 - a3 * a3, 2 * (a2 * a3 + a0 * a1)},
      {2 * (a1 * a3 + a0 * a2), 2 * (a2 * a3 - a0 * a1), a0 * a0 - a1 * a1 - a2 * a2 + a3 * a3}};
  Vec3<double> out{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i] += c[j][i] * v[j] / n2;
  return out;
}

TEST(RigidBody, TorqueFreeMotionConservesEnergyAndAngularMomentum) {
  RigidBodyLoads<double> loads;
  loads.mass = 9000.0;  // kg
  loads.inertia = FullTensor();
  loads.force = {0, 0, 0};
  loads.moment = {0, 0, 0};
  loads.rotor_momentum = {80.0, 0.0, 0.0};  // kg m^2/s
  loads.gravity = 0.0;
  const Quaternion<double> e0 = QuaternionFromEuler(0.3, -0.4, 1.1);
  std::vector<double> x = {120.0, -7.0, 15.0, 0.9, -0.6, 1.3, e0[0], e0[1], e0[2], e0[3], 0, 0, 0};
  auto rhs = [&](const double* s, double* d) { BodyAxisQuaternionRates(s, loads, true, d); };
  auto invariants = [&](const std::vector<double>& s) {
    const Vec3<double> w = {s[3], s[4], s[5]};
    Vec3<double> h = Multiply(loads.inertia, w);
    const double energy =
        0.5 * Dot(w, h) + 0.5 * loads.mass * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    for (int k = 0; k < 3; ++k) h[k] += loads.rotor_momentum[k];
    const Vec3<double> h_earth = ToEarth(&s[6], h);
    const Vec3<double> v_earth = ToEarth(&s[6], {s[0], s[1], s[2]});
    return std::array<double, 7>{energy,     h_earth[0], h_earth[1], h_earth[2],
                                 v_earth[0], v_earth[1], v_earth[2]};
  };
  const auto start = invariants(x);
  const double h = 1e-3;
  const int steps = 5000;  // 5 s, several tumbling periods
  for (int i = 0; i < steps; ++i) x = Rk4Step(x, h, rhs);
  const auto end = invariants(x);
  EXPECT_NEAR(end[0], start[0], 1e-9 * start[0]);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(end[k], start[k], 1e-8 * 3000.0) << "H_earth " << k;
  for (int k = 4; k < 7; ++k) EXPECT_NEAR(end[k], start[k], 1e-8 * 120.0) << "v_earth " << k;
  // Straight-line motion: the position moved by v_earth * t (altitude up).
  EXPECT_NEAR(x[10], start[4] * steps * h, 1e-6);
  EXPECT_NEAR(x[11], start[5] * steps * h, 1e-6);
  EXPECT_NEAR(x[12], -start[6] * steps * h, 1e-6);
}

// Axisymmetric body (I1 = I1 != I3), in principal axes and in body axes
// rotated away from them (all products of inertia non-zero): omega_x, omega_y
// precess at Omega = (I3 - I1) / I1 * n about the symmetry axis.
TEST(RigidBody, TorqueFreePrecessionMatchesClosedForm) {
  const double i1 = 2000.0, i3 = 3500.0, w0 = 0.7, n = 1.9;
  const double omega = (i3 - i1) / i1 * n;
  // Rotation R from principal to body axes.
  const double a = 0.4, b = -0.7, c = 0.25;
  Eigen::Matrix3d rot = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
  for (bool rotated : {false, true}) {
    const Eigen::Matrix3d r = rotated ? rot : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d tensor = r * Eigen::Vector3d(i1, i1, i3).asDiagonal() * r.transpose();
    const InertiaTensor<double> inertia{tensor(0, 0),  tensor(1, 1),  tensor(2, 2),
                                        -tensor(0, 1), -tensor(0, 2), -tensor(1, 2)};
    const Eigen::Vector3d w_start = r * Eigen::Vector3d(w0, 0.0, n);
    std::vector<double> w = {w_start[0], w_start[1], w_start[2]};
    auto rhs = [&](const double* s, double* d) {
      const Vec3<double> dw =
          AngularAcceleration(inertia, {s[0], s[1], s[2]}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
      for (int k = 0; k < 3; ++k) d[k] = dw[k];
    };
    const double h = 1e-3;
    for (int step = 1; step <= 4000; ++step) {
      w = Rk4Step(w, h, rhs);
      if (step % 1000 != 0) continue;
      const double t = step * h;
      const Eigen::Vector3d exact =
          r * Eigen::Vector3d(w0 * std::cos(omega * t), w0 * std::sin(omega * t), n);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(w[k], exact[k], 1e-10) << (rotated ? "rotated " : "principal ") << t;
      }
    }
  }
}

TEST(RigidBody, WindAxisFormAgreesWithBodyAxisFormAtRandomStates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double speed = 100.0 + 400.0 * std::abs(unit(rng));
    const double alpha = 1.4 * unit(rng), beta = 1.2 * unit(rng);
    const Vec3<double> omega = {2 * unit(rng), 2 * unit(rng), 2 * unit(rng)};
    const Vec3<double> a = {30 * unit(rng), 30 * unit(rng), 30 * unit(rng)};
    // Body-axis (2.1)-(2.3), then (2.8) differentiated exactly (dual
    // numbers seeded with the body acceleration).
    const Vec3<double> v = BodyVelocity(speed, alpha, beta);
    const Vec3<double> vdot = BodyAcceleration(v, omega, a);
    Vec3<Dual> vd;
    for (int k = 0; k < 3; ++k) {
      vd[k] = Dual(v[k]);
      vd[k][1] = vdot[k];
    }
    const Vec3<Dual> angles = WindAngles(vd);
    EXPECT_NEAR(angles[0].base(), speed, 1e-10);
    EXPECT_NEAR(angles[1].base(), alpha, 1e-12);
    EXPECT_NEAR(angles[2].base(), beta, 1e-12);
    const Vec3<double> wind = WindAxisRates(speed, alpha, beta, omega, a);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(wind[k], angles[k][1], 1e-11 * (1.0 + std::abs(wind[k]))) << trial << " " << k;
    }
  }
}

TEST(RigidBody, LiftAndDragResolveIntoBodyAxesAsIn29) {
  const double m = 1000.0, speed = 200.0;
  for (double alpha : {-0.3, 0.2, 0.9}) {
    for (double beta : {-0.4, 0.0, 0.3}) {
      // Pure drag decelerates along the velocity, turns nothing.
      const Vec3<double> drag = WindForceToBody(0.0, 5000.0, 0.0, alpha, beta);
      const Vec3<double> r1 = WindAxisRates(speed, alpha, beta, {0.0, 0.0, 0.0},
                                            {drag[0] / m, drag[1] / m, drag[2] / m});
      EXPECT_NEAR(r1[0], -5.0, 1e-12);
      EXPECT_NEAR(r1[1], 0.0, 1e-12);
      EXPECT_NEAR(r1[2], 0.0, 1e-12);
      // Pure lift: speed unchanged, alpha' = -L / (m V cos beta).
      const Vec3<double> lift = WindForceToBody(8000.0, 0.0, 0.0, alpha, beta);
      const Vec3<double> r2 = WindAxisRates(speed, alpha, beta, {0.0, 0.0, 0.0},
                                            {lift[0] / m, lift[1] / m, lift[2] / m});
      EXPECT_NEAR(r2[0], 0.0, 1e-12);
      EXPECT_NEAR(r2[1], -8.0 / speed / std::cos(beta), 1e-12);
      EXPECT_NEAR(r2[2], 0.0, 1e-12);
      // The printed components of (2.9) (with Y = -D sin beta).
      EXPECT_NEAR(drag[1], -5000.0 * std::sin(beta), 1e-9);
      EXPECT_NEAR(lift[0], 8000.0 * std::sin(alpha), 1e-9);
      EXPECT_NEAR(lift[2], -8000.0 * std::cos(alpha), 1e-9);
    }
  }
}

// Quaternion and Euler-angle attitude describe the same kinematics.
TEST(RigidBody, QuaternionKinematicsAgreeWithEulerAngles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double phi = 3.0 * unit(rng), theta = 1.4 * unit(rng), psi = 3.0 * unit(rng);
    const Vec3<double> omega = {unit(rng), unit(rng), unit(rng)};
    const Quaternion<double> e = QuaternionFromEuler(phi, theta, psi);
    const Vec3<double> ge = GravityInBody(9.81, phi, theta), gq = GravityInBody(9.81, e);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ge[k], gq[k], 1e-12);
    const Quaternion<double> edot = QuaternionRate(e, omega);
    Quaternion<Dual> ed;
    for (int k = 0; k < 4; ++k) {
      ed[k] = Dual(e[k]);
      ed[k][1] = edot[k];
    }
    const Dual phi_d =
        atan2(2.0 * (ed[0] * ed[1] + ed[2] * ed[3]), 1.0 - 2.0 * (ed[1] * ed[1] + ed[2] * ed[2]));
    const Dual theta_d = asin(2.0 * (ed[0] * ed[2] - ed[3] * ed[1]));
    const Dual psi_d =
        atan2(2.0 * (ed[0] * ed[3] + ed[1] * ed[2]), 1.0 - 2.0 * (ed[2] * ed[2] + ed[3] * ed[3]));
    const Vec3<double> rates = EulerAngleRates(phi, theta, omega);
    EXPECT_NEAR(phi_d[1], rates[0], 1e-10);
    EXPECT_NEAR(theta_d[1], rates[1], 1e-10);
    EXPECT_NEAR(psi_d[1], rates[2], 1e-10);
  }
}

// HP115 (models/hp115.toml) as the lateral reduction of the general
// equations: q = 0, theta = alpha, small beta and phi in the force and
// kinematic terms, Ixy = Iyz = 0.
TEST(RigidBody, Hp115IsTheLateralReductionOfTheGeneralEquations) {
  const auto text = TextModel::LoadFile(std::string(BIFCTL_SOURCE_DIR) + "/models/hp115.toml");
  const ModelInfo& info = text->info();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    OperatingPoint at = OperatingPoint::Defaults(*text);
    for (int i = 0; i < 4; ++i) at.x[i] = 0.5 * unit(rng);
    for (int i = 0; i < at.p.size(); ++i) at.p[i] *= 1.0 + 0.3 * unit(rng);
    at.u << 0.01 * unit(rng), 0.01 * unit(rng);
    auto par = [&](const char* name) { return at.p[info.ParameterIndex(name)]; };
    const double alpha = par("alpha"), rho = par("rho"), speed = par("V"), s = par("s"),
                 area = par("S"), qf = par("qbar_factor");
    const double beta = at.x[0], p = at.x[1], r = at.x[2];
    const double ps = p * s / speed, rs = r * s / speed;
    const double yp = 0.014 + 0.505 * alpha - 0.47 * alpha * alpha;
    const double lp = -0.132 + 0.08 * alpha, np = 0.0125 * alpha - 0.938 * alpha * alpha;
    const double lr = 0.006 + 0.54 * alpha, nr = -0.351 - 0.089 * alpha;
    const double b3 = beta * beta * beta;
    const double cy = par("y1") * beta + par("y3") * b3 + yp * ps;
    const double cl = par("l1") * beta + par("l3") * b3 + lp * ps + lr * rs + at.u[0];
    const double cn = par("n1") * beta + par("n3") * b3 + np * ps + nr * rs + at.u[1];
    const double qbar = qf * rho * speed * speed;
    RigidBodyLoads<double> loads;
    loads.mass = par("m");
    loads.inertia = {par("Ix"), 5000.0, par("Iz"), 0.0, par("Ixz"), 0.0};
    loads.moment = {qbar * area * s * cl, 0.0, qbar * area * s * cn};
    loads.gravity = par("g");
    double reduced[4];
    const double x[4] = {at.x[0], at.x[1], at.x[2], at.x[3]};
    LateralAtFixedAlphaRates(alpha, speed, x, qbar * area * cy, loads, reduced);
    const Eigen::VectorXd f = Rhs(*text, at);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(reduced[i], f[i], 1e-12 * (1.0 + std::abs(f[i]))) << info.states[i].name;
    }
  }
}

}  // namespace
}  // namespace bifctl
