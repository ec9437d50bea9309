// Models from TOML text files; the format is documented in docs/model-files.md.
#pragma once

#include <string>
#include <vector>

#include "bifctl/model/model.hpp"
#include "bifctl/model/tape.hpp"

namespace bifctl {

// A named expression of a model file (a definition or an output).
struct NamedExpression {
  std::string name;
  std::string expression;
  std::string unit;
  std::string description;
};

// Everything a model file says, in file order: enough to write it back
// (model_writer.hpp) and to derive new models from it (closed loops).
struct ModelSource {
  ModelInfo info;
  std::vector<NamedExpression> definitions;
  std::vector<std::string> equations;  // one per state, same order
  std::vector<NamedExpression> outputs;
};

class TextModel final : public Model {
 public:
  // Throws InputError naming file, line, column and the offending text.
  static std::shared_ptr<TextModel> LoadFile(const std::string& path);
  // `source_name` is used in messages in place of a file name.
  static std::shared_ptr<TextModel> LoadString(const std::string& text,
                                               const std::string& source_name);

  const ModelInfo& info() const override { return source_.info; }
  void Evaluate(const double* x, const double* p, const double* u, double* f) const override;
  void Evaluate(const Dual* x, const Dual* p, const Dual* u, Dual* f) const override;
  void Evaluate(const Jet2* x, const Jet2* p, const Jet2* u, Jet2* f) const override;
  void Evaluate(const ComplexJet3* x, const ComplexJet3* p, const ComplexJet3* u,
                ComplexJet3* f) const override;
  void Evaluate(const ComplexJet5* x, const ComplexJet5* p, const ComplexJet5* u,
                ComplexJet5* f) const override;
  bool has_outputs() const override { return !source_.info.outputs.empty(); }
  bool EvaluateJacobian(const double* x, const double* p, const double* u, int parameter, double* f,
                        double* jacobian) const override;
  void EvaluateOutputs(const double* x, const double* p, const double* u, double* y) const override;
  std::vector<std::string> EquationText() const override;

  // The model file text it was loaded from, and what it says.
  const std::string& text() const { return text_; }
  const ModelSource& source() const { return source_; }
  const Tape& tape() const { return equation_tape_; }

 private:
  template <class T>
  void EvaluateGeneric(const T* x, const T* p, const T* u, T* f) const;

  ModelSource source_;
  Tape equation_tape_;
  Tape output_tape_;
  std::string text_;
};

}  // namespace bifctl
