// Bifurcation detection over one step of an equilibrium branch, and the
// location of what it finds. An event is a test function that changes sign:
// folds (LP) the parameter component of the tangent, branch points (BP) the
// determinant of the bordered Jacobian [f_x f_p; t^T], Hopf points (HB) the
// real part of each complex pair, followed from the start of the step to its
// end by a minimum-cost matching of the eigenvalues predicted from their
// exact rates (eigenvalue_tracking.hpp).
//
// What is guaranteed: every sign change of a test function between the two
// ends of a step is found. A pair whose real part crosses zero twice within
// one step (no sign change at the ends) is found when its real part has one
// turning point inside the step, known from the exact derivative at both
// ends: the turning point is located on the branch and the real part
// evaluated there, so the two crossings are found however close together
// they lie, down to the point where the real part at the turning point is
// below rounding (then one Hopf point is reported, flagged as a tangency).
// The step is halved (down to 1/1024 of it) where the matching of
// eigenvalues is ambiguous, where a pair forms or splits while changing
// side, or where the number of unstable eigenvalues changes by more than the
// events found explain; what stays unresolved then is a warning.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/continuation/point_type.hpp"
#include "bifctl/linalg/spectrum.hpp"

namespace bifctl {

// A corrected point of a branch with what event detection needs.
struct BranchSample {
  Eigen::VectorXd y;  // (x, parameter)
  Eigen::VectorXd t;  // unit tangent
  Spectrum spectrum;
  Eigen::VectorXcd eigenvalue_rate;  // d lambda / ds along t, exact
  double bordered_det = 0.0;         // det [f_x f_p; t^T]
};

// The corrected point at pseudo-arclength `sigma` from the start of the
// step, along the step's tangent; nullopt where the corrector fails.
using SampleAt = std::function<std::optional<BranchSample>(double sigma)>;

// What the detection works on: the step's start (sigma = 0) and a way to
// compute points inside the step.
struct StepContext {
  const BranchSample* start = nullptr;
  SampleAt sample_at;
  std::string parameter_name = "parameter";  // for warnings
};

// A test function that changes sign over [a, b] (sigma from the start of the
// step).
struct BranchEvent {
  PointType type = PointType::kRegular;
  double a = 0.0, b = 0.0;
  double psi_a = 0.0, psi_b = 0.0;
  // Hopf: the tracked eigenvalue (upper half plane) at both ends and its
  // rate d lambda / d sigma there.
  std::complex<double> lambda_a, lambda_b, rate_a, rate_b;
  // Hopf: the pair's real part touches zero at sigma = a = b to within
  // rounding, and rounding cannot tell whether it crosses twice or not at all.
  bool tangency = false;
  // The samples at a and b (the better one stands for the event when it
  // cannot be located).
  std::optional<BranchSample> sample_a, sample_b;
};

struct EventScan {
  std::vector<BranchEvent> events;
  std::vector<std::string> warnings;
};

// Events over the step from the context's start to `end` (at sigma = h).
EventScan ScanStep(const StepContext& context, const BranchSample& end, double h);

struct LocatedEvent {
  bool located = false;
  double sigma = 0.0;
  BranchSample sample;          // at sigma (the best point found when not located)
  std::complex<double> lambda;  // Hopf: the tracked eigenvalue there
  std::string reason;           // why it could not be located
};

// The zero of the event's test function, by the Illinois variant of regula
// falsi on its bracket, to `tolerance` in sigma.
LocatedEvent LocateEvent(const StepContext& context, const BranchEvent& event, double tolerance);

// The eigenvalue rates of a sample in d lambda / d sigma for a step along
// `step_tangent` (d sigma / ds = step_tangent . t).
Eigen::VectorXcd SigmaRates(const BranchSample& sample, const Eigen::VectorXd& step_tangent);

// Imaginary parts below this count as real eigenvalues.
double FrequencyTolerance(const Spectrum& spectrum);

// The eigenvalue of `spectrum` in the upper half plane nearest to
// `predicted` (a complex one if there is any; a real one otherwise).
int TrackPair(const Spectrum& spectrum, std::complex<double> predicted);

}  // namespace bifctl
