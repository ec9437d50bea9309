// Expressions: parse (an Expression or an ExpressionError), then the
// walkers (CollectSymbols, ToString), the tape compiler and one evaluation
// with double and dual numbers. Symbols x, y, z are states, p, q
// parameters, u an input, d a definition (compiled in place: "x*y + 1");
// any other name is an ExpressionError from the resolver, as in the model
// loaders.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bifctl/model/expression.hpp"
#include "bifctl/model/jet.hpp"
#include "bifctl/model/tape.hpp"

namespace {

const bifctl::Expression& Definition() {
  static const auto e = bifctl::ParseExpression("x*y + 1");
  return *e;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using bifctl::SymbolRef;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::unique_ptr<bifctl::Expression> e;
  try {
    e = bifctl::ParseExpression(text);
  } catch (const bifctl::ExpressionError& error) {
    if (error.offset < 0 || static_cast<size_t>(error.offset) > text.size()) __builtin_trap();
    return 0;
  }
  std::vector<const bifctl::Expression*> symbols;
  bifctl::CollectSymbols(*e, &symbols);
  (void)bifctl::ToString(*e);
  bifctl::TapeBuilder builder;
  int32_t definition = -1;
  bifctl::SymbolResolver inner = [](const bifctl::Expression& s) -> SymbolRef {
    return {SymbolRef::Kind::kState, s.name == "x" ? 0 : 1};
  };
  bifctl::SymbolResolver resolve = [&](const bifctl::Expression& s) -> SymbolRef {
    const std::string& n = s.name;
    if (n == "x" || n == "y" || n == "z") return {SymbolRef::Kind::kState, n[0] - 'x'};
    if (n == "p" || n == "q") return {SymbolRef::Kind::kParameter, n[0] - 'p'};
    if (n == "u") return {SymbolRef::Kind::kInput, 0};
    if (n == "d") {
      if (definition >= 0) return {SymbolRef::Kind::kSlot, definition};
      return {SymbolRef::Kind::kExpression, 0, &Definition(), &inner,
              [&](int32_t slot) { definition = slot; }};
    }
    throw bifctl::ExpressionError(s.offset, s.length, "unknown symbol");
  };
  int32_t slot;
  try {
    slot = builder.Compile(*e, resolve);
  } catch (const bifctl::ExpressionError&) {
    return 0;
  }
  builder.AddResult(slot);
  const bifctl::Tape tape = builder.Finish();
  const double x[3] = {0.5, -1.25, 2.0}, p[2] = {0.75, -3.0}, u[1] = {0.1};
  std::vector<double> scratch(tape.code().size());
  tape.Run<double>(x, p, u, scratch.data());
  double result;
  tape.RunCached(x, p, u, 2, &result);
  bifctl::Dual xd[3] = {x[0], x[1], x[2]}, pd[2] = {p[0], p[1]}, ud[1] = {u[0]};
  xd[0][1] = 1.0;
  std::vector<bifctl::Dual> dual(tape.code().size());
  tape.Run<bifctl::Dual>(xd, pd, ud, dual.data());
  return 0;
}
