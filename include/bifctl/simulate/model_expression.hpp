// An expression in the symbols of a model (states, parameters and, where
// allowed, inputs), compiled once to a Tape (model/tape.hpp) and evaluated
// on any of the model's scalar types, so feedback laws and event functions
// have exact derivatives too. Used for --input feedback laws and --event
// functions; time is available as the parameter that DrivenModel adds.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bifctl/model/expression.hpp"
#include "bifctl/model/model.hpp"
#include "bifctl/model/tape.hpp"

namespace bifctl {

// Which kinds of model symbol an expression may refer to.
struct ExpressionSymbols {
  bool states = true;
  bool parameters = true;
  bool inputs = true;
};

class ModelExpression {
 public:
  // Parses and compiles `text`. `what` names the expression in messages
  // ("--input dCn", "--event"). Throws InputError with the text and a caret
  // under the offending part.
  static ModelExpression Compile(const std::string& text, const ModelInfo& info,
                                 const ExpressionSymbols& allowed, const std::string& what);
  // The difference lhs - rhs of two parts of `full_text` ([begin, end)
  // each); errors point into `full_text`.
  static ModelExpression CompileDifference(const std::string& full_text, size_t lhs_begin,
                                           size_t lhs_end, size_t rhs_begin, size_t rhs_end,
                                           const ModelInfo& info, const ExpressionSymbols& allowed,
                                           const std::string& what);

  // x, p, u have the sizes of the model info it was compiled against.
  template <class T>
  T Evaluate(const T* x, const T* p, const T* u) const;
  // True when the value depends on a state (a feedback law, not a signal).
  bool depends_on_states() const { return depends_on_states_; }
  // Names of the symbols used, in order of first use.
  const std::vector<std::string>& symbols() const { return symbols_; }
  const std::string& text() const { return text_; }

 private:
  static ModelExpression Build(const std::string& full_text, std::unique_ptr<Expression> e,
                               const ModelInfo& info, const ExpressionSymbols& allowed,
                               const std::string& what);
  std::shared_ptr<const Tape> tape_;
  std::string text_;
  std::vector<std::string> symbols_;
  bool depends_on_states_ = false;
};

// Parses full_text[begin, end); syntax errors
// become InputError naming `what` with a caret under the offending part.
std::unique_ptr<Expression> ParseExpressionPart(const std::string& full_text, size_t begin,
                                                size_t end, const std::string& what);

// "what: message" followed by the text and a caret line under
// [offset, offset + length).
[[noreturn]] void ThrowAtText(const std::string& what, const std::string& message,
                              const std::string& text, size_t offset, size_t length);

}  // namespace bifctl
