// Helpers for the simulation tests: problems from inline model text.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bifctl/simulate/driven_model.hpp"
#include "bifctl/simulate/events.hpp"
#include "bifctl/simulate/simulation.hpp"
#include "test_support.hpp"

namespace bifctl::testing {

// A problem for `model_text` at its defaults, inputs given as --input
// assignments ("u=-2*x"), events as --event texts.
inline SimulationProblem ProblemFromText(const std::string& model_text,
                                         const std::vector<std::string>& inputs = {},
                                         const std::vector<std::string>& events = {}) {
  ModelPtr model = ModelFromText(model_text);
  const ModelInfo driven_info = DrivenModel::MakeInfo(model->info());
  std::vector<InputSource> sources(model->info().inputs.size());
  OperatingPoint start = OperatingPoint::Defaults(*model);
  for (const auto& text : inputs) {
    auto [index, source] = ParseInputAssignment(driven_info, text, "--input");
    if (source.kind == InputSource::Kind::kConstant) start.u[index] = source.constant;
    sources[index] = std::move(source);
  }
  SimulationProblem problem;
  problem.model = std::make_shared<const DrivenModel>(model, std::move(sources));
  problem.start = start;
  for (const auto& e : events) problem.events.push_back(ParseEvent(e, driven_info));
  return problem;
}

// The Hopf normal form x' = mu x - y - x r^2, y' = x + mu y - y r^2: for
// mu > 0 the limit cycle r = sqrt(mu), period 2 pi, exactly.
inline const char* kHopfNormalForm = R"toml(
[states]
x = 0.1
y = 0.0
[parameters]
mu = 0.04
[equations]
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
)toml";

}  // namespace bifctl::testing
