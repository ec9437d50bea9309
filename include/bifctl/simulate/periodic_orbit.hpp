// A stable periodic orbit found by simulation: integrate until the run
// settles on a cycle (steady_state.hpp), then sample one period from a point
// on it. This is the independent check for periodic orbits computed by
// collocation (same period and amplitudes), and a starting guess for them.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/simulate/simulation.hpp"

namespace bifctl {

struct SimulatedOrbit {
  double period = 0.0;
  Eigen::VectorXd minimum, maximum, amplitude;  // per state, (max - min) / 2
  int section_state = -1;
  Eigen::VectorXd point;     // on the orbit: the last upward section crossing
  double settle_time = 0.0;  // when the run was found periodic
  double period_spread = 0.0;
  double orbit_mismatch = 0.0;
  int cycles = 0;
  // One period from `point`: times 0 .. period and the states (rows).
  std::vector<double> times;
  Eigen::MatrixXd states;
};

// Integrates from `start` (x, base parameters, constant inputs) with
// `options` (t_end is the longest run; the steady-state window must hold a
// few cycles) until the run settles on a periodic orbit. NumericalError with
// the verdict when it settles on something else or not at all.
SimulatedOrbit SimulatePeriodicOrbit(std::shared_ptr<const DrivenModel> model,
                                     const OperatingPoint& start, const SimulationOptions& options,
                                     int samples_per_period = 100);
// The open-loop model, inputs held at start.u.
SimulatedOrbit SimulatePeriodicOrbit(const ModelPtr& model, const OperatingPoint& start,
                                     const SimulationOptions& options,
                                     int samples_per_period = 100);

// A start near the Hopf cycle at parameter value `mu`: the equilibrium
// there (Newton from the Hopf point) displaced by eps Re(r), with eps from
// the normal form (mu - mu_c = mu2 eps^2). InputError when `mu` is on the
// side without orbits.
OperatingPoint StartNearHopfCycle(const Model& model, const HopfNormalForm& hopf, double mu);

}  // namespace bifctl
