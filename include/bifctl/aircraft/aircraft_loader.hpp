// Reads an aircraft file (docs/aircraft-files.md) into an AircraftDefinition
// and the model's symbols: every section, with units, suggestions for
// unknown names, and the physical checks (positive mass and reference
// geometry, an inertia tensor some rigid body has, a positive airspeed).
#pragma once

#include <string>

#include "bifctl/aircraft/aircraft_definition.hpp"
#include "bifctl/model/model.hpp"

namespace bifctl {

// Throws InputError "file:line:column: field: message" with the offending
// line for every malformed input.
void LoadAircraftDefinition(const std::string& text, const std::string& file,
                            const std::string& base_directory, const AircraftFileOptions& options,
                            AircraftDefinition* definition, ModelInfo* info);

}  // namespace bifctl
