// A compiled expression program: straight-line code in static single
// assignment form, shared subexpressions computed once, constants folded.
// Instructions that depend on parameters only come first, so plain double
// evaluation can reuse them while the parameters stay the same.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "bifctl/model/expression.hpp"
#include "bifctl/model/jet.hpp"

namespace bifctl {

enum class OpCode : uint8_t {
  kConst,
  kState,
  kParam,
  kInput,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kNeg,
  kPowInt,    // a ^ (integer in `integer`)
  kPowConst,  // a ^ value
  kPow,       // a ^ b
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLog,
  kSqrt,
  kAbs,
  kAtan2,
  kMin,
  kMax,
  // Fused forms made by TapeBuilder::Finish from a product used only once:
  kMulAdd,  // a * b + c
  kMulSub,  // a * b - c
  kSubMul,  // c - a * b
};

struct Instruction {
  OpCode op = OpCode::kConst;
  int32_t a = -1;  // operand slot (or symbol index for kState/kParam/kInput)
  int32_t b = -1;
  int32_t integer = 0;
  double value = 0.0;
  int32_t c = -1;  // third operand of the fused forms
};

// Per-thread work space of `size` values for running tapes, one buffer per
// `Owner` (a tag: the text model, simulation expressions, aircraft files), so
// that one owner's tape may run while another's scratch is in use.
template <class T, class Owner>
T* TapeScratch(size_t size) {
  thread_local std::vector<T> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

class Tape {
 public:
  // Slot of each requested result, in the order they were added.
  const std::vector<int32_t>& results() const { return results_; }
  const std::vector<Instruction>& code() const { return code_; }
  int parameter_prefix() const { return parameter_prefix_; }

  // Runs the program; scratch must hold code().size() values.
  template <class T>
  void Run(const T* x, const T* p, const T* u, T* scratch, int begin = 0) const;

  // Plain double evaluation that reuses the parameter-only part while p is
  // unchanged (per thread).
  void RunCached(const double* x, const double* p, const double* u, int parameter_count,
                 double* results) const;

 private:
  friend class TapeBuilder;
  std::vector<Instruction> code_;
  std::vector<int32_t> results_;
  int parameter_prefix_ = 0;
  uint64_t id_ = 0;
};

// Resolves a symbol name to an instruction (state, parameter, input), to a
// previously compiled slot, or to an expression compiled in its place (a
// definition on its first use). Throws ExpressionError (or InputError) to
// reject.
struct SymbolRef;
using SymbolResolver = std::function<SymbolRef(const Expression& symbol)>;
struct SymbolRef {
  enum class Kind { kState, kParameter, kInput, kSlot, kExpression } kind;
  int index = 0;
  // kExpression: `expression` is compiled where the symbol stands, its own
  // symbols resolved by `*resolve` (which must outlive the compilation), and
  // `compiled` is told its slot (so that later uses are kSlot). Chains of
  // definitions of any length compile without recursion.
  const Expression* expression = nullptr;
  const SymbolResolver* resolve = nullptr;
  std::function<void(int32_t)> compiled = nullptr;
};

class TapeBuilder {
 public:
  // Compiles an expression and returns its slot. The walk is iterative (an
  // explicit stack), in the order a recursive walk takes: operands left to
  // right, a definition's code where its first use is.
  int32_t Compile(const Expression& e, const SymbolResolver& resolve);
  void AddResult(int32_t slot) { tape_.results_.push_back(slot); }
  // Reorders parameter-only instructions first and returns the program.
  Tape Finish();

 private:
  struct Frame;
  int32_t Emit(const Instruction& in);
  // Starts compiling frame.e: returns its slot when it needs no operand
  // compiled first, -1 after pushing the first operand's frame.
  int32_t Start(std::vector<Frame>* stack);
  // Takes the slot of the operand just compiled; the same protocol.
  int32_t Resume(std::vector<Frame>* stack, int32_t operand);
  // Products and quotients are regrouped so that factors depending on
  // parameters only are combined once (and cached), e.g. (c*p*s)/V becomes
  // (c*s/V)*p: a few ulps of difference, one division less per call.
  int32_t CombineProduct(const Frame& frame);
  bool Varying(int32_t slot) const { return varying_[slot] != 0; }
  bool IsConst(int32_t slot) const { return tape_.code_[slot].op == OpCode::kConst; }
  double ConstValue(int32_t slot) const { return tape_.code_[slot].value; }
  struct Key {
    OpCode op;
    int32_t a, b, integer;
    uint64_t value_bits;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  Tape tape_;
  std::unordered_map<Key, int32_t, KeyHash> memo_;
  std::vector<char> varying_;  // slot depends on a state or an input
};

template <class T>
void Tape::Run(const T* x, const T* p, const T* u, T* s, int begin) const {
  using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp,
      std::log, std::pow, std::sin, std::sinh, std::sqrt, std::tan, std::tanh;
  const int n = static_cast<int>(code_.size());
  for (int i = begin; i < n; ++i) {
    const Instruction& in = code_[i];
    switch (in.op) {
      case OpCode::kConst:
        s[i] = T(in.value);
        break;
      case OpCode::kState:
        s[i] = x[in.a];
        break;
      case OpCode::kParam:
        s[i] = p[in.a];
        break;
      case OpCode::kInput:
        s[i] = u[in.a];
        break;
      case OpCode::kAdd:
        s[i] = s[in.a] + s[in.b];
        break;
      case OpCode::kSub:
        s[i] = s[in.a] - s[in.b];
        break;
      case OpCode::kMul:
        s[i] = s[in.a] * s[in.b];
        break;
      case OpCode::kDiv:
        s[i] = s[in.a] / s[in.b];
        break;
      case OpCode::kNeg:
        s[i] = -s[in.a];
        break;
      case OpCode::kPowInt:
        s[i] = ipow(s[in.a], in.integer);
        break;
      case OpCode::kPowConst:
        s[i] = pow(s[in.a], in.value);
        break;
      case OpCode::kPow:
        s[i] = pow(s[in.a], s[in.b]);
        break;
      case OpCode::kSin:
        s[i] = sin(s[in.a]);
        break;
      case OpCode::kCos:
        s[i] = cos(s[in.a]);
        break;
      case OpCode::kTan:
        s[i] = tan(s[in.a]);
        break;
      case OpCode::kAsin:
        s[i] = asin(s[in.a]);
        break;
      case OpCode::kAcos:
        s[i] = acos(s[in.a]);
        break;
      case OpCode::kAtan:
        s[i] = atan(s[in.a]);
        break;
      case OpCode::kSinh:
        s[i] = sinh(s[in.a]);
        break;
      case OpCode::kCosh:
        s[i] = cosh(s[in.a]);
        break;
      case OpCode::kTanh:
        s[i] = tanh(s[in.a]);
        break;
      case OpCode::kExp:
        s[i] = exp(s[in.a]);
        break;
      case OpCode::kLog:
        s[i] = log(s[in.a]);
        break;
      case OpCode::kSqrt:
        s[i] = sqrt(s[in.a]);
        break;
      case OpCode::kAbs:
        s[i] = abs(s[in.a]);
        break;
      case OpCode::kAtan2:
        s[i] = atan2(s[in.a], s[in.b]);
        break;
      case OpCode::kMin:
        if constexpr (std::is_same_v<T, double>) {
          s[i] = s[in.b] < s[in.a] ? s[in.b] : s[in.a];
        } else {
          s[i] = min(s[in.a], s[in.b]);
        }
        break;
      case OpCode::kMax:
        if constexpr (std::is_same_v<T, double>) {
          s[i] = s[in.b] > s[in.a] ? s[in.b] : s[in.a];
        } else {
          s[i] = max(s[in.a], s[in.b]);
        }
        break;
      case OpCode::kMulAdd:
        s[i] = s[in.a] * s[in.b] + s[in.c];
        break;
      case OpCode::kMulSub:
        s[i] = s[in.a] * s[in.b] - s[in.c];
        break;
      case OpCode::kSubMul:
        s[i] = s[in.c] - s[in.a] * s[in.b];
        break;
    }
  }
}

}  // namespace bifctl
