// Aircraft files (AircraftModel::LoadString): any bytes are either a model
// or an InputError; a model is evaluated once at its defaults. Table files
// (csv = ...) resolve in a directory that does not exist.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bifctl/aircraft/aircraft_file.hpp"
#include "bifctl/model/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<bifctl::AircraftModel> model;
  try {
    model = bifctl::AircraftModel::LoadString(text, "fuzz.aircraft.toml", "/nonexistent");
  } catch (const bifctl::InputError&) {
    return 0;
  }
  const bifctl::ModelInfo& info = model->info();
  std::vector<double> x, p, u, f(info.state_count());
  for (const auto& s : info.states) x.push_back(s.value);
  for (const auto& s : info.parameters) p.push_back(s.value);
  for (const auto& s : info.inputs) u.push_back(s.value);
  model->Evaluate(x.data(), p.data(), u.data(), f.data());
  return 0;
}
