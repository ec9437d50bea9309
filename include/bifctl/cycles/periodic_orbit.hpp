// A periodic orbit x(t) = u(t / T) of period T, with u on scaled time
// s in [0, 1] a continuous piecewise polynomial of degree NCOL on a mesh of
// NTST intervals (the collocation solution). Node values are stored at the
// NCOL + 1 equally spaced points of each interval, shared at mesh points:
// column j * NCOL + i is u(mesh[j] + (i / NCOL) (mesh[j+1] - mesh[j])), and
// the last column (s = 1) equals the first.
#pragma once

#include <Eigen/Dense>

namespace bifctl {

struct PeriodicOrbit {
  Eigen::VectorXd mesh;  // ntst + 1 points, 0 = mesh[0] < ... < mesh[ntst] = 1
  int ncol = 4;
  Eigen::MatrixXd nodes;  // dimension x (ntst * ncol + 1)
  double period = 0.0;

  int ntst() const { return static_cast<int>(mesh.size()) - 1; }
  int dimension() const { return static_cast<int>(nodes.rows()); }
  int node_count() const { return static_cast<int>(nodes.cols()); }
  // Scaled time of node column `column`.
  double NodeTime(int column) const;
  // Interval containing s (wrapped into [0, 1)) and the local coordinate;
  // `from` an interval known not to lie after it (for increasing s).
  int Locate(double s, double* z, int from = 0) const;
  // u(s) and du/ds (the derivative in scaled time: T f(u)).
  Eigen::VectorXd Evaluate(double s) const;
  Eigen::VectorXd Derivative(double s) const;
  // A uniform mesh with the given node values (for tests and starts).
  static Eigen::VectorXd UniformMesh(int ntst);
};

// Extremes of every state over the orbit (of the piecewise polynomial, not
// just its nodes), and the L2 norm sqrt(int_0^1 |u(s)|^2 ds) as AUTO-07p
// defines it.
struct OrbitMeasures {
  Eigen::VectorXd minimum;
  Eigen::VectorXd maximum;
  double l2_norm = 0.0;
  // (max - min) / 2 of state k.
  double Amplitude(int state) const { return 0.5 * (maximum[state] - minimum[state]); }
};
OrbitMeasures MeasureOrbit(const PeriodicOrbit& orbit);

// The same function on another mesh (same NCOL unless `ncol` > 0): the old
// piecewise polynomial evaluated at the new nodes.
PeriodicOrbit Remesh(const PeriodicOrbit& orbit, const Eigen::VectorXd& mesh, int ncol = 0);

// The orbit traversed twice: period 2T on a mesh of 2 NTST intervals.
PeriodicOrbit DoubleOrbit(const PeriodicOrbit& orbit);

// An orbit from samples over exactly one period: times t_0 < ... < t_K with
// t_K - t_0 the period and states (dimension x (K + 1)), the last close to
// the first. Interpolated (cubic, periodic) onto a uniform mesh. Throws
// InputError for fewer than 8 samples, non-increasing times or a last
// sample far from the first.
PeriodicOrbit OrbitFromTimeSeries(const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                                  int ntst, int ncol);

}  // namespace bifctl
