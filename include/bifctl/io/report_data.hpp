// Plots and tables of analysis results for the HTML reports (report.hpp):
// bifurcation diagrams (stable solid, unstable dashed, special points
// marked with their coefficients on hover), eigenvalue loci, Floquet
// multipliers, time histories, phase portraits, basin maps and the
// open-loop/closed-loop comparison of a design.
//
// Trace layout, which tools reading a report can rely on:
//  * BifurcationDiagramPlot, per study: two traces per equilibrium branch
//    (stable, unstable), four per orbit branch (maximum stable/unstable,
//    minimum stable/unstable), then one marker trace for the study's
//    equilibrium special points and one for its orbit special points (each
//    only when there are any). A menu chooses the quantity on the vertical
//    axis: any state (orbits: its maximum and minimum) or the norm (|x| for
//    equilibria, the L2 norm of orbits).
//  * EigenvalueLocusPlot: one trace per branch, plus one for the
//    eigenvalues at special points when there are any.
//  * FloquetPlot: the unit circle, then one trace per orbit branch.
//  * TimeHistoryPlot: one trace per state; PhasePortraitPlot: the path, its
//    start and its end.
//  * BasinPlot: one heatmap (two axes) or one scatter (one axis, or random
//    samples).
//  * ComparisonTimePlot: one trace per run.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bifctl/continuation/continuation.hpp"
#include "bifctl/cycles/cycle_continuation.hpp"
#include "bifctl/io/report.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/simulate/basin.hpp"
#include "bifctl/simulate/simulation.hpp"

namespace bifctl {

// The results of a one-parameter study of one model.
struct BifurcationStudy {
  std::string name;  // legend prefix ("" for a single model, "open loop", ...)
  ModelInfo info;
  std::vector<Branch> branches;
  // Normal forms of special points as json.hpp writes them, each with
  // "label" (HB1, LP1, ...), "index" (into its branch's points) and
  // "branch" (index into `branches`).
  std::vector<nlohmann::json> normal_forms;
  std::vector<CycleBranch> cycles;
};

// The model's name, description, source and its states, parameters and
// inputs with units, descriptions and values at `at`.
ReportSection ModelSection(const ModelInfo& info, const OperatingPoint& at);

ReportPlot BifurcationDiagramPlot(const std::vector<BifurcationStudy>& studies,
                                  const std::string& id);
// One row per special point: label, type, parameter, coefficients.
ReportTable SpecialPointTable(const BifurcationStudy& study);
// One row per orbit branch: origin, points, parameter range, period range,
// termination.
ReportTable CycleBranchTable(const BifurcationStudy& study);

ReportPlot EigenvalueLocusPlot(const ModelInfo& info, const std::vector<Branch>& branches,
                               const std::string& id);
ReportPlot FloquetPlot(const ModelInfo& info, const std::vector<CycleBranch>& cycles,
                       const std::string& id);

ReportPlot TimeHistoryPlot(const ModelInfo& info, const SimulationResult& run,
                           const std::string& id, const std::string& title);
// States `a` (horizontal) and `b` (vertical).
ReportPlot PhasePortraitPlot(const ModelInfo& info, const SimulationResult& run, int a, int b,
                             const std::string& id, const std::string& title);
// The two states that vary most over the run (by range relative to the
// largest), in model order: the natural phase portrait.
std::pair<int, int> MostActiveStates(const SimulationResult& run);

ReportPlot BasinPlot(const ModelInfo& info, const BasinResult& basin, const std::string& id,
                     const std::string& title);

// One state of several runs (e.g. open and closed loop) over time; `names`
// label the runs, `state` is the index of the state in each run.
ReportPlot ComparisonTimePlot(const std::vector<std::string>& names,
                              const std::vector<const SimulationResult*>& runs,
                              const std::vector<int>& state, const std::string& axis_title,
                              const std::string& id, const std::string& title);

// The sections of a one-parameter study, each only when it has data:
// "Bifurcation diagram" (diagram and special points, id `prefix`-diagram),
// "Eigenvalues" (locus, `prefix`-eigenvalues), "Periodic orbits" (branch
// table and multipliers, `prefix`-floquet).
std::vector<ReportSection> StudySections(const BifurcationStudy& study, const std::string& prefix,
                                         const std::string& heading_suffix = "");
// A run: time history (`prefix`-time) and phase portrait (`prefix`-phase).
ReportSection SimulationSection(const ModelInfo& info, const SimulationResult& run,
                                const std::string& prefix, const std::string& heading,
                                const std::string& description);
ReportSection BasinSection(const ModelInfo& info, const BasinResult& basin,
                           const std::string& prefix, const std::string& description);

// "name [unit]" (or just the name), HTML-escaped for plotly labels.
std::string AxisTitle(const Symbol& symbol);

}  // namespace bifctl
