// Helpers shared by the tests: models from inline text, paths.
#pragma once

#include <string>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl::testing {

inline std::shared_ptr<TextModel> ModelFromText(const std::string& text) {
  return TextModel::LoadString(text, "test.toml");
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(BIFCTL_SOURCE_DIR) + "/" + relative;
}

// An operating point at the model's defaults with one parameter set.
inline OperatingPoint DefaultsWith(const Model& model, const std::string& name, double value) {
  OperatingPoint at = OperatingPoint::Defaults(model);
  at.p[model.info().ParameterIndex(name)] = value;
  return at;
}

}  // namespace bifctl::testing
