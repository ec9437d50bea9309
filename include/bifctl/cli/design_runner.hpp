// Hopf bifurcation control design from the command line, shared by `bifctl
// design` and `bifctl report`: the goal options, the design, the closed
// loop written as a model file and verified from scratch.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/cli/common.hpp"
#include "bifctl/control/design.hpp"
#include "bifctl/control/export.hpp"
#include "bifctl/control/range_check.hpp"
#include "bifctl/control/verify.hpp"

namespace bifctl {

struct DesignArgs {
  std::vector<std::string> inputs, measured, terms, weights;
  std::string target_beta2, target_amplitude, at, washout, normalise;
  std::string max_amplitude;  // --max-amplitude: bound of the range check
  // A goal was given (--target-beta2 or --target-amplitude).
  bool has_goal() const { return !target_beta2.empty() || !target_amplitude.empty(); }
};

// --input (the control inputs the law may drive; required when
// `inputs_required`), --measure, --terms, --target-beta2, --target-amplitude,
// --at, --weight, --washout, --normalise, --max-amplitude.
void AddDesignOptions(CLI::App* cmd, DesignArgs* args, bool inputs_required);

// InputError for anything malformed or missing.
DesignOptions MakeDesignOptions(const DesignArgs& args, const ModelInfo& info);

struct VerifiedDesign {
  HopfDesign design;
  std::string closed_loop_toml;  // the closed loop as a model file
  DesignVerification verification;
};

// The closed loop of `design` as a model file: the open-loop file of `model`
// with the design point's parameter values and equilibrium as initial
// state, and a comment with the law.
std::string ClosedLoopFileFor(const ModelPtr& model, const HopfDesign& design);
// The same for any designed law (a stationary design, say) at `at`.
std::string ClosedLoopFileAt(const ModelPtr& model, const DesignedLaw& law,
                             const OperatingPoint& at);

// VerifyDesign over mu_c +- 10% (at least +- 0.01).
DesignVerification VerifyNearHopfPoint(const HopfDesign& design, const std::string& closed_loop);

// Designs at the Hopf point near `guess`, writes the closed loop (the
// open-loop file with this run's parameter values and the design
// equilibrium as initial state) and verifies it over mu_c +- 10%. An
// unreachable goal leaves `closed_loop_toml` empty (status kUnreachable).
VerifiedDesign DesignAndVerify(const Setup& setup, const OperatingPoint& guess, int parameter,
                               const DesignOptions& options);

// The range check's options: --max-amplitude on the normalising state.
RangeCheckOptions MakeRangeCheckOptions(const DesignArgs& args, const ModelInfo& info);

// CheckOrbitsOverRange on the orbit branch among `cycles` that starts at the
// Hopf point at `mu_c` (nullopt when there is none: orbits not computed).
std::optional<RangeCheck> CheckRangeOf(const std::vector<Branch>& equilibria,
                                       const std::vector<CycleBranch>& cycles, double mu_c,
                                       const RangeCheckOptions& options);

// The summary lines of the range checks of the open and the closed loop,
// and what the verification as a whole says.
std::string FormatRangeChecks(const std::optional<RangeCheck>& open,
                              const std::optional<RangeCheck>& closed, bool local_passed);

}  // namespace bifctl
