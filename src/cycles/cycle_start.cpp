#include "bifctl/cycles/cycle_start.hpp"

#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <vector>

#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/cycles/condensed_solver.hpp"
#include "bifctl/cycles/mesh_adaptation.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

CycleStart StartFromHopf(const Model& model, const HopfNormalForm& hopf,
                         const CycleOptions& options) {
  using Complex = std::complex<double>;
  const int n = static_cast<int>(hopf.point.x.size());
  CheckCycleOptions(n, options);
  const double eps = options.initial_step * std::sqrt(2.0) / hopf.r.norm();
  const double mu = hopf.mu_c + hopf.mu2 * eps * eps;
  const double T0 = hopf.period();
  // The equilibrium at mu (it moves with the parameter).
  OperatingPoint at = hopf.point;
  at.p[hopf.parameter] = mu;
  Eigen::VectorXd center = hopf.point.x;
  const EquilibriumResult eq = SolveEquilibrium(model, at);
  if (eq.converged()) center = eq.point.x;

  CycleStart start;
  PeriodicOrbit& orbit = start.guess.orbit;
  orbit.mesh = PeriodicOrbit::UniformMesh(options.ntst);
  orbit.ncol = options.ncol;
  orbit.period = T0 * (1.0 + hopf.tau2 * eps * eps);
  orbit.nodes.resize(n, options.ntst * options.ncol + 1);
  for (int c = 0; c < orbit.node_count(); ++c) {
    const double theta = 2.0 * M_PI * orbit.NodeTime(c);
    const Complex e1 = std::polar(1.0, theta), e2 = std::polar(1.0, 2.0 * theta);
    orbit.nodes.col(c) = center + eps * (hopf.r * e1).real() +
                         eps * eps * (2.0 * hopf.a.real() + (hopf.b * e2).real());
  }
  orbit.nodes.col(orbit.node_count() - 1) = orbit.nodes.col(0);
  start.guess.parameter = mu;
  // Secant from the Hopf point (the zero-amplitude orbit).
  start.direction = start.guess;
  start.direction.orbit.nodes.colwise() -= hopf.point.x;
  start.direction.orbit.period -= T0;
  start.direction.parameter -= hopf.mu_c;
  start.correction = CycleStart::Correction::kHyperplane;
  start.origin = fmt::format("Hopf point at {} = {:.10g}", hopf.parameter_name, hopf.mu_c);
  return start;
}

CycleStart StartFromOrbit(const OperatingPoint& at, int parameter, const PeriodicOrbit& orbit,
                          const CycleOptions& options) {
  CheckCycleOptions(orbit.dimension(), options);
  PeriodicOrbit given = orbit;
  if (given.ncol != options.ncol) given = Remesh(given, given.mesh, options.ncol);
  CycleStart start;
  start.guess.orbit = Remesh(given, EquidistributedMesh(given, options.ntst));
  start.guess.parameter = at.p[parameter];
  start.direction.orbit = start.guess.orbit;
  start.direction.orbit.nodes.setZero();
  start.direction.orbit.period = 0.0;
  start.direction.parameter = options.direction;
  start.correction = CycleStart::Correction::kFixedParameter;
  start.origin = fmt::format("a given orbit of period {:.8g}", orbit.period);
  return start;
}

CycleStart StartFromPeriodDoubling(const Model& model, const CycleBranch& branch, int point_index,
                                   const CycleOptions& options) {
  if (point_index < 0 || point_index >= static_cast<int>(branch.points.size()))
    throw InputError("period-doubling point index out of range");
  CheckCycleOptions(model.info().state_count(), options);
  const CyclePoint& point = branch.points[point_index];
  // A non-owning pointer: the system lives only in this call.
  const ModelPtr model_ptr(ModelPtr(), &model);
  const CollocationSystem system(model_ptr, branch.base, branch.parameter, point.orbit.ncol);
  CondensedSolver solver;
  CycleState y{point.orbit, point.parameter};
  if (!system.FactorJacobian(y, &solver))
    throw NumericalError("the Jacobian at the period-doubling point is singular");
  const FloquetMultipliers m =
      ComputeFloquetMultipliers(solver.monodromy_left(), solver.monodromy_right());
  int best = -1;
  for (int k = 0; k < m.values.size(); ++k) {
    if (k == m.trivial) continue;
    if (best < 0 || std::abs(m.values[k] + 1.0) < std::abs(m.values[best] + 1.0)) best = k;
  }
  if (best < 0 || std::abs(m.values[best] + 1.0) > 1e-2)
    throw NumericalError(
        fmt::format("no Floquet multiplier near -1 at {} = {}: not a period-doubling point",
                    branch.parameter_name, point.parameter));
  const double mu_pd = m.values[best].real();
  const Eigen::VectorXd v0 =
      FloquetVector(solver.monodromy_left(), solver.monodromy_right(), mu_pd);
  const Eigen::MatrixXd w = solver.HomogeneousSolution(v0, mu_pd * v0);

  const PeriodicOrbit doubled = DoubleOrbit(point.orbit);
  PeriodicOrbit direction = doubled;
  const int columns = point.orbit.ntst() * point.orbit.ncol;
  direction.nodes.leftCols(columns) = w.leftCols(columns);
  direction.nodes.middleCols(columns, columns + 1) = -w;
  direction.nodes.col(2 * columns) = direction.nodes.col(0);
  direction.period = 0.0;

  PeriodicOrbit orbit = doubled;
  if (orbit.ncol != options.ncol) {
    orbit = Remesh(orbit, orbit.mesh, options.ncol);
    direction = Remesh(direction, direction.mesh, options.ncol);
  }
  const Eigen::VectorXd mesh = EquidistributedMesh(orbit, options.ntst);
  CycleStart start;
  start.guess.orbit = Remesh(orbit, mesh);
  start.guess.parameter = point.parameter;
  start.direction.orbit = Remesh(direction, mesh);
  start.direction.orbit.period = 0.0;
  start.direction.parameter = 0.0;
  start.correction = CycleStart::Correction::kNone;
  start.origin =
      fmt::format("period doubling at {} = {:.10g} (period {:.8g} -> {:.8g})",
                  branch.parameter_name, point.parameter, point.orbit.period, doubled.period);
  return start;
}

std::vector<CycleStart> StartsFromCycleBranchPoint(const Model& model, const CycleBranch& branch,
                                                   int point_index, const CycleOptions& options) {
  if (point_index < 0 || point_index >= static_cast<int>(branch.points.size()))
    throw InputError("branch point index out of range");
  CheckCycleOptions(model.info().state_count(), options);
  const CyclePoint& point = branch.points[point_index];
  if (point.orbit.nodes.size() == 0)
    throw NumericalError("the branch point kept no orbit to switch from");
  const ModelPtr model_ptr(ModelPtr(), &model);  // non-owning, lives in this call
  const CollocationSystem system(model_ptr, branch.base, branch.parameter, point.orbit.ncol);
  CondensedSolver solver;
  const CycleState y{point.orbit, point.parameter};
  if (!system.FactorJacobian(y, &solver))
    throw NumericalError("the Jacobian at the branch point of cycles is singular");
  // The kernel of E + F (the multiplier 1, twice at a branch point): the
  // two right singular vectors of least singular value.
  const Eigen::MatrixXd pencil = solver.monodromy_left() + solver.monodromy_right();
  const int n = static_cast<int>(pencil.cols());
  if (n < 2) throw NumericalError("a branch point of cycles needs at least two states");
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(pencil, Eigen::ComputeFullV);
  const Eigen::VectorXd sigma = svd.singularValues();
  if (sigma[n - 2] > 1e-3 * std::max(1.0, sigma[0]))
    throw NumericalError(fmt::format(
        "no second multiplier at 1 at {} = {:.10g} (the kernel of E + F is one-dimensional: "
        "singular values {:.3g}, {:.3g}): not a branch point of cycles",
        branch.parameter_name, point.parameter, sigma[n - 2], sigma[n - 1]));
  const Eigen::VectorXd v1 = svd.matrixV().col(n - 1), v2 = svd.matrixV().col(n - 2);
  const Eigen::MatrixXd w1 = solver.HomogeneousSolution(v1, v1);
  const Eigen::MatrixXd w2 = solver.HomogeneousSolution(v2, v2);
  // The combination that satisfies the phase condition: the trivial
  // solution u' does not, so this removes it.
  const Eigen::MatrixXd phase = system.PhaseRow(point.orbit);
  const double c1 = (phase.array() * w1.array()).sum(), c2 = (phase.array() * w2.array()).sum();
  CycleState direction = y;
  direction.orbit.nodes = c2 * w1 - c1 * w2;
  direction.orbit.period = 0.0;
  direction.parameter = 0.0;
  // Against the branch's tangent, the secant from the nearest regular point
  // before it (or after it) that kept its orbit; another special point
  // located in the same step would give a secant of rounding noise.
  auto usable = [&](int k) {
    const CyclePointType t = branch.points[k].type;
    return (t == CyclePointType::kRegular || t == CyclePointType::kStart ||
            t == CyclePointType::kEnd) &&
           branch.points[k].orbit.nodes.size() > 0;
  };
  int before = -1;
  for (int k = point_index - 1; k >= 0 && before < 0; --k)
    if (usable(k)) before = k;
  for (int k = point_index + 1; k < static_cast<int>(branch.points.size()) && before < 0; ++k)
    if (usable(k)) before = k;
  if (before >= 0) {
    const CyclePoint& other = branch.points[before];
    PeriodicOrbit neighbour = other.orbit;
    if (neighbour.ncol != point.orbit.ncol)
      neighbour = Remesh(neighbour, neighbour.mesh, point.orbit.ncol);
    neighbour = Remesh(neighbour, point.orbit.mesh);
    CycleState secant = y;
    secant.orbit.nodes -= neighbour.nodes;
    secant.orbit.period = 0.0;
    secant.parameter -= other.parameter;
    auto inner = [&](const CycleState& a, const CycleState& b) {
      return system.InnerProduct(a.orbit, b.orbit) + a.parameter * b.parameter;
    };
    const double secant_norm = inner(secant, secant);
    if (secant_norm > 0)
      direction = Combine(direction, -inner(direction, secant) / secant_norm, secant);
  }
  const double norm = std::sqrt(system.InnerProduct(direction.orbit, direction.orbit) +
                                direction.parameter * direction.parameter);
  if (!(norm > 0) || !std::isfinite(norm))
    throw NumericalError("the direction of the other branch is zero or not finite");
  direction.orbit.nodes /= norm;
  direction.parameter /= norm;

  CycleState guess = y;
  if (point.orbit.ncol != options.ncol || point.orbit.ntst() != options.ntst) {
    PeriodicOrbit orbit = point.orbit, along = direction.orbit;
    if (orbit.ncol != options.ncol) {
      orbit = Remesh(orbit, orbit.mesh, options.ncol);
      along = Remesh(along, along.mesh, options.ncol);
    }
    const Eigen::VectorXd mesh = EquidistributedMesh(orbit, options.ntst);
    guess.orbit = Remesh(orbit, mesh);
    direction.orbit = Remesh(along, mesh);
  }
  // The first orbit one initial step along each side, corrected on the
  // hyperplane through it orthogonal to the direction: at the branch point
  // itself the bordered Jacobian is singular (the kernel of the
  // collocation Jacobian is two-dimensional), one step away it is not.
  std::vector<CycleStart> starts;
  for (int side : {+1, -1}) {
    CycleStart start;
    start.direction = direction;
    start.direction.orbit.nodes *= side;
    start.direction.parameter *= side;
    start.guess = Combine(guess, options.initial_step, start.direction);
    start.correction = CycleStart::Correction::kHyperplane;
    start.origin = fmt::format(
        "the branch point of cycles at {} = {:.10g} (period {:.8g}), {} side",
        branch.parameter_name, point.parameter, point.orbit.period, side > 0 ? "one" : "the other");
    starts.push_back(std::move(start));
  }
  return starts;
}

}  // namespace bifctl
