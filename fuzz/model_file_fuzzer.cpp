// Model files (TextModel::LoadString): any bytes are either a model or an
// InputError; a model is evaluated once at its defaults (double and dual
// numbers). Anything else (another exception, a crash, a sanitizer report,
// a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/text_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::shared_ptr<bifctl::TextModel> model;
  try {
    model = bifctl::TextModel::LoadString(text, "fuzz.toml");
  } catch (const bifctl::InputError&) {
    return 0;
  }
  const bifctl::ModelInfo& info = model->info();
  std::vector<double> x, p, u, f(info.state_count()), y(info.outputs.size());
  for (const auto& s : info.states) x.push_back(s.value);
  for (const auto& s : info.parameters) p.push_back(s.value);
  for (const auto& s : info.inputs) u.push_back(s.value);
  model->Evaluate(x.data(), p.data(), u.data(), f.data());
  if (model->has_outputs()) model->EvaluateOutputs(x.data(), p.data(), u.data(), y.data());
  std::vector<bifctl::Dual> xd(x.begin(), x.end()), pd(p.begin(), p.end()), ud(u.begin(), u.end());
  std::vector<bifctl::Dual> fd(f.size());
  if (!xd.empty()) xd[0][1] = 1.0;
  model->Evaluate(xd.data(), pd.data(), ud.data(), fd.data());
  return 0;
}
