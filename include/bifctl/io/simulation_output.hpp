// Output forms of simulation results: JSON (nlohmann::json; vectors of
// states keyed by state name, NaN and Inf as null), CSV time histories, and
// text summaries for the terminal.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bifctl/simulate/basin.hpp"
#include "bifctl/simulate/driven_model.hpp"
#include "bifctl/simulate/simulation.hpp"
#include "bifctl/simulate/steady_state.hpp"

namespace bifctl {

nlohmann::json ToJson(const ModelInfo& info, const SteadyState& s);
// Everything but the samples, which `samples` adds as columns.
nlohmann::json ToJson(const ModelInfo& info, const SimulationResult& r, bool samples);
nlohmann::json ToJson(const ModelInfo& info, const BasinResult& r);

// One row per sample: t, the states, the inputs in effect, and the model's
// outputs when it has any. `problem` supplies the parameters.
std::string SamplesToCsv(const SimulationProblem& problem, const SimulationResult& r);
// One row per event: event, t, the states.
std::string EventsToCsv(const ModelInfo& info, const SimulationResult& r);

// The verdict with its figures (a few lines, indented by two spaces).
std::string FormatSteadyState(const ModelInfo& info, const SteadyState& s);
std::string FormatBasin(const ModelInfo& info, const BasinResult& r);

}  // namespace bifctl
