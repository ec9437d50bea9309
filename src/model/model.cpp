#include "bifctl/model/model.hpp"

#include <fmt/format.h>

#include "bifctl/model/errors.hpp"

namespace bifctl {

namespace {
std::optional<int> Find(const std::vector<Symbol>& symbols, const std::string& name) {
  for (size_t i = 0; i < symbols.size(); ++i) {
    if (symbols[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

int Require(const std::vector<Symbol>& symbols, const std::string& name, const char* kind,
            const std::string& model) {
  if (auto index = Find(symbols, name)) return *index;
  std::string known;
  for (const auto& s : symbols) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError(fmt::format("unknown {} '{}' in model '{}' (known: {})", kind, name, model,
                               known.empty() ? "none" : known));
}

std::vector<double> Values(const std::vector<Symbol>& symbols) {
  std::vector<double> v;
  v.reserve(symbols.size());
  for (const auto& s : symbols) v.push_back(s.value);
  return v;
}
}  // namespace

std::optional<int> ModelInfo::FindState(const std::string& n) const { return Find(states, n); }
std::optional<int> ModelInfo::FindParameter(const std::string& n) const {
  return Find(parameters, n);
}
std::optional<int> ModelInfo::FindInput(const std::string& n) const { return Find(inputs, n); }
int ModelInfo::StateIndex(const std::string& n) const { return Require(states, n, "state", name); }
int ModelInfo::ParameterIndex(const std::string& n) const {
  return Require(parameters, n, "parameter", name);
}
int ModelInfo::InputIndex(const std::string& n) const { return Require(inputs, n, "input", name); }
std::vector<double> ModelInfo::DefaultParameters() const { return Values(parameters); }
std::vector<double> ModelInfo::DefaultStates() const { return Values(states); }
std::vector<double> ModelInfo::DefaultInputs() const { return Values(inputs); }

void Model::EvaluateOutputs(const double*, const double*, const double*, double*) const {}

}  // namespace bifctl
