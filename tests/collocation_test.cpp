// The pieces of the collocation discretisation against closed forms: Gauss
// rules, the Lagrange basis, orbit evaluation and measures, remeshing, mesh
// adaptation, and the condensed block solver against a dense solve.
#include "bifctl/cycles/collocation.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/mesh_adaptation.hpp"
#include "bifctl/cycles/periodic_orbit.hpp"

namespace bifctl {
namespace {

TEST(GaussLegendre, IntegratesPolynomialsUpToDegreeTwiceTheCountMinusOne) {
  for (int count = 1; count <= 8; ++count) {
    Eigen::VectorXd z, w;
    GaussLegendre(count, &z, &w);
    for (int degree = 0; degree <= 2 * count - 1; ++degree) {
      double sum = 0.0;
      for (int k = 0; k < count; ++k) sum += w[k] * std::pow(z[k], degree);
      EXPECT_NEAR(sum, 1.0 / (degree + 1), 1e-15) << count << " points, degree " << degree;
    }
    for (int k = 1; k < count; ++k) EXPECT_LT(z[k - 1], z[k]);
  }
  // The two-point rule: 1/2 -+ 1/(2 sqrt 3).
  Eigen::VectorXd z, w;
  GaussLegendre(2, &z, &w);
  EXPECT_NEAR(z[0], 0.5 - 0.5 / std::sqrt(3.0), 1e-16);
  EXPECT_NEAR(w[0], 0.5, 1e-15);
}

TEST(LagrangeBasis, InterpolatesAndDifferentiatesPolynomialsExactly) {
  for (int degree = 2; degree <= 7; ++degree) {
    // p(z) = (z - 0.3)^degree at the nodes i / degree.
    Eigen::VectorXd values(degree + 1);
    for (int i = 0; i <= degree; ++i)
      values[i] = std::pow(static_cast<double>(i) / degree - 0.3, degree);
    for (double z : {0.0, 0.17, 0.5, 0.93}) {
      EXPECT_NEAR(LagrangeBasis(degree, z).dot(values), std::pow(z - 0.3, degree), 1e-13);
      EXPECT_NEAR(LagrangeBasisDerivative(degree, z).dot(values),
                  degree * std::pow(z - 0.3, degree - 1), 1e-11);
      EXPECT_NEAR(LagrangeBasis(degree, z).sum(), 1.0, 1e-14);
    }
    // At the nodes: exactly the unit vectors (remeshing onto shared mesh
    // points copies the values unchanged).
    for (int j = 0; j <= degree; ++j) {
      const Eigen::VectorXd l = LagrangeBasis(degree, static_cast<double>(j) / degree);
      EXPECT_EQ(l, Eigen::VectorXd::Unit(degree + 1, j)) << degree << " " << j;
    }
  }
}

// The circle (cos 2 pi s, sin 2 pi s) on a mesh.
PeriodicOrbit Circle(int ntst, int ncol, double radius = 1.0) {
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(ntst);
  o.ncol = ncol;
  o.period = 2 * M_PI;
  o.nodes.resize(2, ntst * ncol + 1);
  for (int c = 0; c < o.node_count(); ++c) {
    const double s = o.NodeTime(c);
    o.nodes(0, c) = radius * std::cos(2 * M_PI * s);
    o.nodes(1, c) = radius * std::sin(2 * M_PI * s);
  }
  return o;
}

TEST(PeriodicOrbit, MeasuresTheExtremesBetweenNodesAndTheL2Norm) {
  // With 7 intervals the maximum of cos is at a node, that of sin between
  // nodes: both must come out at the radius to the interpolation accuracy.
  const PeriodicOrbit o = Circle(7, 4, 2.0);
  const OrbitMeasures m = MeasureOrbit(o);
  EXPECT_NEAR(m.maximum[0], 2.0, 1e-4);
  EXPECT_NEAR(m.maximum[1], 2.0, 1e-4);
  EXPECT_NEAR(m.minimum[1], -2.0, 1e-4);
  EXPECT_NEAR(m.Amplitude(0), 2.0, 1e-4);
  // L2 norm of a circle of radius R over scaled time: R.
  EXPECT_NEAR(m.l2_norm, 2.0, 1e-4);
  // Converges at the interpolation order: 40 intervals.
  const OrbitMeasures fine = MeasureOrbit(Circle(40, 4, 2.0));
  EXPECT_NEAR(fine.maximum[1], 2.0, 1e-8);
  EXPECT_NEAR(fine.l2_norm, 2.0, 1e-8);
}

TEST(PeriodicOrbit, LocateFromAHintFindsTheSameInterval) {
  PeriodicOrbit o = Circle(30, 5);
  for (int k = 0; k <= 30; ++k) o.mesh[k] = std::pow(k / 30.0, 1.3);
  for (double s : {0.0, 0.004, 0.37, 0.5, 0.999, 1.0, 1.25}) {
    double z = 0.0;
    const int j = o.Locate(s, &z);
    for (int from : {-3, 0, 1, j - 1, j, j + 1, 29, 40}) {
      double zh = -1.0;
      EXPECT_EQ(o.Locate(s, &zh, from), j) << s << " from " << from;
      EXPECT_EQ(zh, z) << s << " from " << from;
    }
  }
}

TEST(PeriodicOrbit, RemeshAndDoubleKeepTheFunction) {
  const PeriodicOrbit o = Circle(30, 5);
  Eigen::VectorXd mesh(31);
  for (int k = 0; k <= 30; ++k) mesh[k] = std::pow(k / 30.0, 1.3);
  const PeriodicOrbit r = Remesh(o, mesh);
  for (double s : {0.01, 0.37, 0.8}) {
    EXPECT_NEAR((r.Evaluate(s) - o.Evaluate(s)).norm(), 0.0, 1e-8);
    EXPECT_NEAR(r.Derivative(s)[1], 2 * M_PI * std::cos(2 * M_PI * s), 1e-5);
  }
  const PeriodicOrbit d = DoubleOrbit(o);
  EXPECT_EQ(d.ntst(), 60);
  EXPECT_DOUBLE_EQ(d.period, 4 * M_PI);
  for (double s : {0.1, 0.3}) {
    EXPECT_NEAR((d.Evaluate(0.5 * s) - o.Evaluate(s)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((d.Evaluate(0.5 + 0.5 * s) - o.Evaluate(s)).norm(), 0.0, 1e-14);
  }
}

TEST(PeriodicOrbit, FromATimeSeriesOverOnePeriod) {
  // Samples of (cos t, sin 3t ...) over 1.3 periods: the first return
  // gives the period.
  const double period = 2.5;
  const int count = 400;
  Eigen::VectorXd t(count);
  Eigen::MatrixXd x(2, count);
  for (int k = 0; k < count; ++k) {
    t[k] = 1.3 * period * k / (count - 1);
    x(0, k) = std::cos(2 * M_PI * t[k] / period);
    x(1, k) = std::sin(2 * M_PI * t[k] / period) + 0.3 * std::cos(4 * M_PI * t[k] / period);
  }
  const PeriodicOrbit o = OrbitFromTimeSeries(t, x, 20, 4);
  EXPECT_NEAR(o.period, period, 1.3 * period / (count - 1));
  EXPECT_NEAR(o.Evaluate(0.25)[1], 1.0 - 0.3, 1e-2);
  // Not closing: an error, not a guess.
  Eigen::VectorXd t2 = Eigen::VectorXd::LinSpaced(50, 0.0, 1.0);
  Eigen::MatrixXd x2(1, 50);
  x2.row(0) = t2.transpose();
  EXPECT_ANY_THROW(OrbitFromTimeSeries(t2, x2, 10, 4));
}

TEST(MeshAdaptation, ConcentratesPointsWhereTheSolutionIsSteep) {
  // u(s) = tanh(20 sin(2 pi s)): steep at s = 0 and 1/2, flat at 1/4, 3/4.
  PeriodicOrbit o;
  o.mesh = PeriodicOrbit::UniformMesh(80);
  o.ncol = 4;
  o.period = 1.0;
  o.nodes.resize(1, 80 * 4 + 1);
  for (int c = 0; c < o.node_count(); ++c)
    o.nodes(0, c) = std::tanh(20 * std::sin(2 * M_PI * o.NodeTime(c)));
  const Eigen::VectorXd mesh = EquidistributedMesh(o, 40);
  ASSERT_EQ(mesh.size(), 41);
  EXPECT_DOUBLE_EQ(mesh[0], 0.0);
  EXPECT_DOUBLE_EQ(mesh[40], 1.0);
  auto width_near = [&](double s) {
    for (int j = 0; j < 40; ++j)
      if (mesh[j] <= s && s < mesh[j + 1]) return mesh[j + 1] - mesh[j];
    return 0.0;
  };
  EXPECT_LT(width_near(0.5) * 5, width_near(0.25));
  // The point of it: the same number of intervals represents the function
  // far better than the uniform mesh does.
  auto max_error = [&](const Eigen::VectorXd& m) {
    PeriodicOrbit coarse;
    coarse.mesh = m;
    coarse.ncol = 4;
    coarse.period = 1.0;
    coarse.nodes.resize(1, 40 * 4 + 1);
    for (int c = 0; c < coarse.node_count(); ++c)
      coarse.nodes(0, c) = std::tanh(20 * std::sin(2 * M_PI * coarse.NodeTime(c)));
    double error = 0.0;
    for (int q = 0; q < 4000; ++q) {
      const double s = q / 4000.0;
      error =
          std::max(error, std::abs(coarse.Evaluate(s)[0] - std::tanh(20 * std::sin(2 * M_PI * s))));
    }
    return error;
  };
  EXPECT_LT(max_error(mesh) * 10, max_error(PeriodicOrbit::UniformMesh(40)));
  // A constant solution keeps a uniform mesh.
  o.nodes.setConstant(2.0);
  EXPECT_NEAR((EquidistributedMesh(o, 10) - PeriodicOrbit::UniformMesh(10)).norm(), 0.0, 1e-15);
}

// The condensed solver against a dense LU of the same system.
TEST(CondensedSolver, AgreesWithADenseSolve) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  for (const auto& [n, ntst, ncol] :
       {std::tuple{3, 6, 4}, std::tuple{2, 1, 2}, std::tuple{4, 5, 7},
        // Past the fixed-dimension kernels (n <= 8): the run-time path.
        std::tuple{9, 4, 3}, std::tuple{11, 3, 5}}) {
    const int e = 2;
    CondensedSolver solver(n, ntst, ncol, e);
    const int nodes = ntst * ncol + 1;
    const int size = n * nodes + e;
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(size, size);
    for (int j = 0; j < ntst; ++j) {
      auto block = solver.Block(j);
      for (int r = 0; r < ncol * n; ++r) {
        for (int i = 0; i <= ncol; ++i) {
          for (int p = 0; p < n; ++p) {
            // Diagonally weighted so the system is well conditioned.
            double v = normal(random) + (p == r % n && i == r / n + 1 ? 4.0 : 0.0);
            block(r, solver.BlockColumn(i) + p) = v;
            dense(j * ncol * n + r, (j * ncol + i) * n + p) = v;
          }
        }
        for (int q = 0; q < e; ++q) {
          const double v = normal(random);
          block(r, solver.ExtraColumn() + q) = v;
          dense(j * ncol * n + r, n * nodes + q) = v;
        }
      }
    }
    for (int q = 0; q < n; ++q) {
      dense(ntst * ncol * n + q, q) = -1.0;
      dense(ntst * ncol * n + q, ntst * ncol * n + q) = 1.0;
    }
    std::vector<Eigen::MatrixXd> border(e, Eigen::MatrixXd(n, nodes));
    Eigen::MatrixXd border_extra(e, e);
    for (int b = 0; b < e; ++b) {
      for (int c = 0; c < nodes; ++c)
        for (int q = 0; q < n; ++q) {
          border[b](q, c) = normal(random);
          dense(size - e + b, c * n + q) = border[b](q, c);
        }
      for (int q = 0; q < e; ++q) {
        border_extra(b, q) = normal(random);
        dense(size - e + b, n * nodes + q) = border_extra(b, q);
      }
    }
    ASSERT_TRUE(solver.Factor());
    ASSERT_TRUE(solver.SetBorders(border, border_extra));
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(size);
    Eigen::MatrixXd rhs_collocation(ncol * n, ntst);
    for (int j = 0; j < ntst; ++j) rhs_collocation.col(j) = rhs.segment(j * ncol * n, ncol * n);
    Eigen::MatrixXd x_nodes;
    Eigen::VectorXd x_extra;
    ASSERT_TRUE(solver.Solve(rhs_collocation, rhs.segment(ntst * ncol * n, n), rhs.tail(e),
                             &x_nodes, &x_extra));
    const Eigen::VectorXd expected = dense.fullPivLu().solve(rhs);
    Eigen::VectorXd got(size);
    got << Eigen::Map<const Eigen::VectorXd>(x_nodes.data(), n * nodes), x_extra;
    EXPECT_LT((got - expected).lpNorm<Eigen::Infinity>(),
              1e-10 * expected.lpNorm<Eigen::Infinity>())
        << n << " " << ntst << " " << ncol;
    // Changing one border row alone gives the solve with the new row.
    Eigen::MatrixXd other = border[1] * 0.5;
    solver.SetBorderRow(1, other);
    ASSERT_TRUE(solver.FinishBorders(border_extra));
    for (int c = 0; c < nodes; ++c)
      for (int q = 0; q < n; ++q) dense(size - 1, c * n + q) = other(q, c);
    ASSERT_TRUE(solver.Solve(rhs_collocation, rhs.segment(ntst * ncol * n, n), rhs.tail(e),
                             &x_nodes, &x_extra));
    const Eigen::VectorXd expected2 = dense.fullPivLu().solve(rhs);
    got << Eigen::Map<const Eigen::VectorXd>(x_nodes.data(), n * nodes), x_extra;
    EXPECT_LT((got - expected2).lpNorm<Eigen::Infinity>(),
              1e-10 * expected2.lpNorm<Eigen::Infinity>());
  }
}

}  // namespace
}  // namespace bifctl

namespace bifctl {
namespace {

// The estimate made before allocating is what a solver holds once it has
// factored, bordered and solved (its work arrays sized), heap overhead
// aside: within 1% and a few KB above it, never below.
TEST(CondensedSolver, StorageEstimateIsWhatItAllocates) {
  for (const auto& [n, ntst, ncol] :
       {std::tuple{4, 50, 4}, std::tuple{4, 2000, 4}, std::tuple{3, 100, 7}, std::tuple{2, 10, 2},
        std::tuple{11, 30, 5}}) {
    SCOPED_TRACE(fmt::format("n {} ntst {} ncol {}", n, ntst, ncol));
    const int e = 2;
    CondensedSolver solver(n, ntst, ncol, e);
    const int nodes = ntst * ncol + 1;
    for (int j = 0; j < ntst; ++j) {
      auto block = solver.Block(j);
      block.setZero();
      for (int r = 0; r < ncol * n; ++r) {
        // The interior nodes' coefficients on the diagonal, the ends beside.
        block(r, r < (ncol - 1) * n ? r : solver.BlockColumn(ncol) + r % n) = 1.0;
        block(r, solver.BlockColumn(0) + r % n) = 0.5;
      }
    }
    ASSERT_TRUE(solver.Factor());
    std::vector<Eigen::MatrixXd> border(e, Eigen::MatrixXd::Ones(n, nodes));
    solver.SetBorders(border, Eigen::MatrixXd::Identity(e, e));
    Eigen::MatrixXd x;
    Eigen::VectorXd extra;
    solver.Solve(Eigen::MatrixXd::Ones(ncol * n, ntst), Eigen::VectorXd::Zero(n),
                 Eigen::VectorXd::Zero(e), &x, &extra);
    const double estimate = CondensedSolver::StorageBytes(n, ntst, ncol, e);
    const double allocated = solver.allocated_bytes();
    EXPECT_GE(estimate, allocated);
    EXPECT_LE(estimate, 1.01 * allocated + 4096);
  }
}

}  // namespace
}  // namespace bifctl
