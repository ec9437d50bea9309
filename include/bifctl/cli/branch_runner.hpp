// Equilibrium continuation from the command line, shared by `bifctl
// continue`, `bifctl hopf` and `bifctl report`: the branches (with --switch
// the other branch at each branch point), drawn as a progress bar on a
// terminal, and the normal forms at their special points.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bifctl/bifurcation/hopf.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/continuation/continuation.hpp"

namespace bifctl {

// Continue() with a progress bar on `progress` when given: the fraction of
// the parameter range covered (or of the step budget, whichever is
// further).
Branch ContinueWithProgress(ModelPtr model, const OperatingPoint& start, int parameter,
                            const ContinuationOptions& options, std::ostream* progress,
                            std::optional<Eigen::VectorXd> initial_tangent = std::nullopt);

// The main branch from --from (default: the current value) to --to, and
// with --switch the two halves of the other branch at each branch point.
// `from_out` receives the start value.
std::vector<Branch> ComputeBranches(const Setup& setup, const BranchArgs& args, int parameter,
                                    double* from_out, std::ostream* progress);

struct SpecialAnalysis {
  std::string text;
  // json.hpp's normal forms, each with "label" and "index" added.
  nlohmann::json normal_forms = nlohmann::json::array();
  std::vector<HopfNormalForm> hopf;
};

// Normal forms at every special point of `branch`; `full` prints the
// complete blocks, otherwise one line each. Hopf points are numbered from
// *hopf_count + 1 on (and the count advanced), so labels run on across
// branches.
SpecialAnalysis AnalyseSpecialPoints(const Model& model, const Branch& branch, int normalise,
                                     bool full, int* hopf_count);

// At a Hopf point whose beta2 is zero or nearly zero: the second Lyapunov
// coefficient and what it says (twoparam/degenerate_hopf.hpp), as lines of
// the summary (`full`: a block, otherwise one line) and as "degenerate" in
// the point's JSON `j`. Nothing for any other Hopf point.
std::string DescribeDegenerateHopf(const Model& model, const HopfNormalForm& h, bool full,
                                   nlohmann::json* j);

}  // namespace bifctl
