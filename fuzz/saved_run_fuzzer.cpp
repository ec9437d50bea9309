// Saved runs read back by --start FILE:LABEL (ParseSavedPoint): the first
// line of the input is the label, the rest the JSON. Any bytes are either
// a point or an InputError; a point's values are all finite. Anything else
// (another exception, a crash, a sanitizer report, a hang) is a finding.
// The model is HP115's list of names, which the seeds are written for.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "bifctl/io/saved_point.hpp"
#include "bifctl/model/errors.hpp"

namespace {

bifctl::ModelInfo Hp115Names() {
  bifctl::ModelInfo info;
  info.name = "hp115";
  for (const char* s : {"beta", "p", "r", "phi"}) info.states.push_back({s, "", "", 0.0});
  for (const char* s : {"Ix", "Ixz", "Iz", "S", "V", "alpha", "g", "l1", "l3", "m", "n1", "n3",
                        "qbar_factor", "rho", "s", "y1", "y3"})
    info.parameters.push_back({s, "", "", 0.0});
  for (const char* s : {"dCl", "dCn"}) info.inputs.push_back({s, "", "", 0.0});
  return info;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bifctl::ModelInfo info = Hp115Names();
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t newline = input.find('\n');
  const std::string label = input.substr(0, newline);
  const std::string text = newline == std::string::npos ? "" : input.substr(newline + 1);
  try {
    const bifctl::SavedPoint point = bifctl::ParseSavedPoint(text, "fuzz.json", label, info);
    if (!point.at.x.allFinite() || !point.at.p.allFinite() || !point.at.u.allFinite() ||
        !point.orbit.nodes.allFinite() || !point.orbit.mesh.allFinite())
      std::abort();
  } catch (const bifctl::InputError&) {
  }
  return 0;
}
