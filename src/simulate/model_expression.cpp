#include "bifctl/simulate/model_expression.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/source_text.hpp"

namespace bifctl {

namespace {

void ShiftOffsets(Expression* e, int shift) {
  std::vector<Expression*> pending = {e};
  while (!pending.empty()) {
    Expression* x = pending.back();
    pending.pop_back();
    x->offset += shift;
    for (auto& a : x->args) pending.push_back(a.get());
  }
}

}  // namespace

void ThrowAtText(const std::string& what, const std::string& message, const std::string& text,
                 size_t offset, size_t length) {
  offset = std::min(offset, text.size());
  const int column = ColumnOfByte(text, offset);
  const int end = ColumnOfByte(text, offset + std::max<size_t>(length, 1));
  throw InputError(fmt::format("{}: {}\n    {}", what, message,
                               Excerpt(text, column, std::max(end - column, 1))));
}

std::unique_ptr<Expression> ParseExpressionPart(const std::string& full_text, size_t begin,
                                                size_t end, const std::string& what) {
  try {
    auto e = ParseExpression(std::string_view(full_text).substr(begin, end - begin));
    ShiftOffsets(e.get(), static_cast<int>(begin));
    return e;
  } catch (const ExpressionError& error) {
    ThrowAtText(what, error.what(), full_text, begin + error.offset, std::max(error.length, 1));
  }
}

ModelExpression ModelExpression::Build(const std::string& full_text, std::unique_ptr<Expression> e,
                                       const ModelInfo& info, const ExpressionSymbols& allowed,
                                       const std::string& what) {
  ModelExpression result;
  result.text_ = full_text;
  auto resolve = [&](const Expression& s) -> SymbolRef {
    const std::string& name = s.name;
    if (std::find(result.symbols_.begin(), result.symbols_.end(), name) == result.symbols_.end())
      result.symbols_.push_back(name);
    auto refuse = [&](const char* kind) {
      ThrowAtText(what,
                  fmt::format("'{}' is {} of the model, which this "
                              "expression may not use",
                              name, kind),
                  full_text, s.offset, name.size());
    };
    if (auto i = info.FindState(name)) {
      if (!allowed.states) refuse("a state");
      result.depends_on_states_ = true;
      return {SymbolRef::Kind::kState, *i};
    }
    if (auto i = info.FindParameter(name)) {
      if (!allowed.parameters) refuse("a parameter");
      return {SymbolRef::Kind::kParameter, *i};
    }
    if (auto i = info.FindInput(name)) {
      if (!allowed.inputs) refuse("an input");
      return {SymbolRef::Kind::kInput, *i};
    }
    std::string best;
    int best_distance = 3;
    auto consider = [&](const std::vector<Symbol>& symbols, bool ok) {
      if (!ok) return;
      for (const auto& c : symbols) {
        const int d = EditDistance(name, c.name, best_distance);
        if (d < best_distance) best_distance = d, best = c.name;
      }
    };
    consider(info.states, allowed.states);
    consider(info.parameters, allowed.parameters);
    consider(info.inputs, allowed.inputs);
    std::string states;
    for (const auto& c : info.states) states += (states.empty() ? "" : ", ") + c.name;
    ThrowAtText(what,
                fmt::format("unknown symbol '{}'{} (states: {}{})", Abbreviate(name),
                            best.empty() ? "" : fmt::format(", did you mean '{}'?", best), states,
                            allowed.parameters ? "; or a parameter" : ""),
                full_text, s.offset, name.size());
  };
  TapeBuilder builder;
  builder.AddResult(builder.Compile(*e, resolve));
  result.tape_ = std::make_shared<const Tape>(builder.Finish());
  return result;
}

ModelExpression ModelExpression::Compile(const std::string& text, const ModelInfo& info,
                                         const ExpressionSymbols& allowed,
                                         const std::string& what) {
  return Build(text, ParseExpressionPart(text, 0, text.size(), what), info, allowed, what);
}

ModelExpression ModelExpression::CompileDifference(const std::string& full_text, size_t lhs_begin,
                                                   size_t lhs_end, size_t rhs_begin, size_t rhs_end,
                                                   const ModelInfo& info,
                                                   const ExpressionSymbols& allowed,
                                                   const std::string& what) {
  auto lhs = ParseExpressionPart(full_text, lhs_begin, lhs_end, what);
  auto rhs = ParseExpressionPart(full_text, rhs_begin, rhs_end, what);
  auto difference = std::make_unique<Expression>();
  difference->kind = Expression::Kind::kSum;
  difference->ops = "+-";
  difference->offset = lhs->offset;
  difference->length = rhs->offset + rhs->length - lhs->offset;
  difference->args.push_back(std::move(lhs));
  difference->args.push_back(std::move(rhs));
  return Build(full_text, std::move(difference), info, allowed, what);
}

template <class T>
T ModelExpression::Evaluate(const T* x, const T* p, const T* u) const {
  T* s = TapeScratch<T, ModelExpression>(tape_->code().size());
  tape_->Run(x, p, u, s);
  return s[tape_->results()[0]];
}

template double ModelExpression::Evaluate(const double*, const double*, const double*) const;
template Dual ModelExpression::Evaluate(const Dual*, const Dual*, const Dual*) const;
template Jet2 ModelExpression::Evaluate(const Jet2*, const Jet2*, const Jet2*) const;
template ComplexJet3 ModelExpression::Evaluate(const ComplexJet3*, const ComplexJet3*,
                                               const ComplexJet3*) const;
template ComplexJet5 ModelExpression::Evaluate(const ComplexJet5*, const ComplexJet5*,
                                               const ComplexJet5*) const;

}  // namespace bifctl
