// Mesh adaptation by equidistribution of the collocation error, as AUTO-07p
// does (its routines EQDF and NEWMSH). On interval j the NCOL-th derivative
// of the piecewise polynomial is a constant D_j; differences of neighbouring
// D_j estimate the (NCOL+1)-st derivative d_j, to which the local error is
// proportional (h^(NCOL+1) |u^(NCOL+1)|). The new mesh makes the integral of
// |d|^(1/(NCOL+1)) (summed over the components, averaged over the two
// neighbouring differences) equal on every interval.
#pragma once

#include <Eigen/Dense>

#include "bifctl/cycles/periodic_orbit.hpp"

namespace bifctl {

// A mesh of `ntst` intervals on [0, 1] equidistributing the error estimate
// of `orbit` (uniform when the orbit's NCOL-th derivative vanishes).
Eigen::VectorXd EquidistributedMesh(const PeriodicOrbit& orbit, int ntst);

// The same estimate: the equidistribution function (ntst + 1 values, 0
// first), for tests and diagnostics.
Eigen::VectorXd EquidistributionFunction(const PeriodicOrbit& orbit);

}  // namespace bifctl
