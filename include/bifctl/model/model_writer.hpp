// Writes a model file (docs/model-files.md) from a ModelSource, in its order:
// the inverse of TextModel::LoadString.
#pragma once

#include <string>

#include "bifctl/model/text_model.hpp"

namespace bifctl {

// `comment` becomes leading '#' lines (may be multi-line).
std::string WriteModelToml(const ModelSource& source, const std::string& comment = "");

// A TOML basic string with quotes and escapes.
std::string TomlString(const std::string& text);

}  // namespace bifctl
