// Models from TOML text files; the format is documented in docs/model-files.md.
#pragma once

#include <string>
#include <vector>

#include "bifctl/model/model.hpp"
#include "bifctl/model/tape.hpp"

namespace bifctl {

class TextModel final : public Model {
 public:
  // Throws InputError naming file, line, column and the offending text.
  static std::shared_ptr<TextModel> LoadFile(const std::string& path);
  // `source_name` is used in messages in place of a file name.
  static std::shared_ptr<TextModel> LoadString(const std::string& text,
                                               const std::string& source_name);

  const ModelInfo& info() const override { return info_; }
  void Evaluate(const double* x, const double* p, const double* u,
                double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u,
                Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u,
                Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p,
                const ComplexJet3* u, ComplexJet3* f) const override;
  bool has_outputs() const override { return !info_.outputs.empty(); }
  void EvaluateOutputs(const double* x, const double* p, const double* u,
                       double* y) const override;
  std::vector<std::string> EquationText() const override { return equations_; }

  // The model file text it was loaded from.
  const std::string& text() const { return text_; }
  const Tape& tape() const { return equation_tape_; }

 private:
  template <class T>
  void EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const;

  ModelInfo info_;
  Tape equation_tape_;
  Tape output_tape_;
  std::vector<std::string> equations_;
  std::string text_;
};

}  // namespace bifctl
