// The first orbit of a branch: from a Hopf point (normal-form prediction),
// from a given orbit (a time series), or the doubled orbit at a
// period-doubling point.
#pragma once

#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"

namespace bifctl {

// From the Hopf normal form (hopf.hpp): with eps chosen so that the first
// orbit is one initial step (in the L2 norm) from the Hopf point,
//   mu = mu_c + mu2 eps^2,  T = (2 pi / omega)(1 + tau2 eps^2),
//   u(s) = x_eq(mu) + eps Re(r e^{2 pi i s})
//          + eps^2 (2 a + Re(b e^{4 pi i s})),
// corrected on the hyperplane through this prediction orthogonal to the
// secant from the Hopf point (robust even when mu2 is nearly 0).
CycleStart StartFromHopf(const Model& model, const HopfNormalForm& hopf,
                         const CycleOptions& options);

// From a given orbit (e.g. OrbitFromTimeSeries), corrected at the
// parameter value of `at`; the mesh is first equidistributed for it.
CycleStart StartFromOrbit(const OperatingPoint& at, int parameter, const PeriodicOrbit& orbit,
                          const CycleOptions& options);

// At a period-doubling point of `branch`: the orbit traversed twice (period
// 2T) on options.ntst equidistributed intervals, and the direction of the
// doubled branch, the Floquet eigenfunction w of the multiplier -1
// continued as -w over the second period.
CycleStart StartFromPeriodDoubling(const Model& model, const CycleBranch& branch, int point_index,
                                   const CycleOptions& options);

// At a branch point of cycles (a nontrivial multiplier +1) of `branch`:
// the two starts of the other branch through it, one each way. Its
// direction is the second null vector of the collocation Jacobian, the
// periodic solution w of the variational equation whose value at s = 0
// spans, with f(u(0)), the kernel of E + F, combined so that w satisfies
// the phase condition (then (w, 0, 0) is a null vector) and orthogonalised
// against the branch's own tangent (its secant from the point before, when
// that point kept its orbit): the corrector then cannot fall back onto the
// branch it came from. A symmetry-breaking pitchfork gives w itself. Each
// start is one initial step from the point along its side, corrected on the
// hyperplane orthogonal to the direction.
std::vector<CycleStart> StartsFromCycleBranchPoint(const Model& model, const CycleBranch& branch,
                                                   int point_index, const CycleOptions& options);

}  // namespace bifctl
