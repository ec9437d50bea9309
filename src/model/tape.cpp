#include "bifctl/model/tape.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <optional>

namespace bifctl {

namespace {

OpCode FunctionOp(const std::string& name) {
  static const std::unordered_map<std::string, OpCode> table = {
      {"sin", OpCode::kSin},   {"cos", OpCode::kCos},     {"tan", OpCode::kTan},
      {"asin", OpCode::kAsin}, {"acos", OpCode::kAcos},   {"atan", OpCode::kAtan},
      {"sinh", OpCode::kSinh}, {"cosh", OpCode::kCosh},   {"tanh", OpCode::kTanh},
      {"exp", OpCode::kExp},   {"log", OpCode::kLog},     {"sqrt", OpCode::kSqrt},
      {"abs", OpCode::kAbs},   {"atan2", OpCode::kAtan2}, {"min", OpCode::kMin},
      {"max", OpCode::kMax},
  };
  return table.at(name);
}

bool IsCommutative(OpCode op) {
  return op == OpCode::kAdd || op == OpCode::kMul || op == OpCode::kMin || op == OpCode::kMax;
}

std::atomic<uint64_t> next_tape_id{1};

}  // namespace

size_t TapeBuilder::KeyHash::operator()(const Key& k) const {
  size_t h = static_cast<size_t>(k.op);
  for (uint64_t v : {static_cast<uint64_t>(static_cast<uint32_t>(k.a)),
                     static_cast<uint64_t>(static_cast<uint32_t>(k.b)),
                     static_cast<uint64_t>(static_cast<uint32_t>(k.integer)), k.value_bits}) {
    h ^= std::hash<uint64_t>()(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  }
  return h;
}

int32_t TapeBuilder::Emit(const Instruction& raw) {
  Instruction in = raw;
  if (IsCommutative(in.op) && in.a > in.b) std::swap(in.a, in.b);
  // Fold operations on constants, with the same arithmetic as evaluation.
  if (in.op > OpCode::kInput && IsConst(in.a) && (in.b < 0 || IsConst(in.b))) {
    Tape scratch;
    scratch.code_ = {Instruction{OpCode::kConst, -1, -1, 0, ConstValue(in.a)},
                     Instruction{OpCode::kConst, -1, -1, 0, in.b >= 0 ? ConstValue(in.b) : 0}};
    Instruction probe = in;
    probe.a = 0;
    probe.b = in.b >= 0 ? 1 : -1;
    scratch.code_.push_back(probe);
    double s[3];
    scratch.Run<double>(nullptr, nullptr, nullptr, s);
    in = Instruction{OpCode::kConst, -1, -1, 0, s[2]};
  }
  uint64_t bits;
  std::memcpy(&bits, &in.value, sizeof bits);
  const Key key{in.op, in.a, in.b, in.integer, bits};
  if (auto it = memo_.find(key); it != memo_.end()) return it->second;
  const int32_t slot = static_cast<int32_t>(tape_.code_.size());
  tape_.code_.push_back(in);
  memo_.emplace(key, slot);
  const bool varying =
      in.op == OpCode::kState || in.op == OpCode::kInput ||
      (in.op > OpCode::kInput && (varying_[in.a] || (in.b >= 0 && varying_[in.b])));
  varying_.push_back(varying);
  return slot;
}

struct TapeBuilder::Frame {
  Frame(const Expression* e, const SymbolResolver* resolve) : e(e), resolve(resolve) {}
  const Expression* e;
  const SymbolResolver* resolve;
  size_t next = 0;                                          // operands compiled so far
  int32_t accumulated = -1;                                 // a sum's value so far; a power's base
  std::vector<int32_t> slots;                               // the operands of a call or a product
  std::vector<std::pair<const Expression*, bool>> factors;  // a product's (factor, divides)
  std::function<void(int32_t)> compiled;  // a definition compiled in place of a symbol
};

int32_t TapeBuilder::Compile(const Expression& e, const SymbolResolver& resolve) {
  std::vector<Frame> stack;
  stack.emplace_back(&e, &resolve);
  int32_t slot = Start(&stack);
  for (;;) {
    if (slot < 0) {
      slot = Start(&stack);  // an operand's frame was pushed
    } else if (stack.empty()) {
      return slot;
    } else {
      slot = Resume(&stack, slot);
    }
  }
}

int32_t TapeBuilder::Start(std::vector<Frame>* stack) {
  using Kind = Expression::Kind;
  Frame& f = stack->back();
  const Expression& e = *f.e;
  auto finish = [&](int32_t slot) {
    stack->pop_back();
    return slot;
  };
  auto operand = [&](const Expression* x, const SymbolResolver* resolve) {
    stack->emplace_back(x, resolve);
    return -1;
  };
  switch (e.kind) {
    case Kind::kNumber:
      return finish(Emit({OpCode::kConst, -1, -1, 0, e.number}));
    case Kind::kSymbol: {
      SymbolRef ref = (*f.resolve)(e);
      switch (ref.kind) {
        case SymbolRef::Kind::kState:
          return finish(Emit({OpCode::kState, ref.index}));
        case SymbolRef::Kind::kParameter:
          return finish(Emit({OpCode::kParam, ref.index}));
        case SymbolRef::Kind::kInput:
          return finish(Emit({OpCode::kInput, ref.index}));
        case SymbolRef::Kind::kSlot:
          return finish(ref.index);
        case SymbolRef::Kind::kExpression:
          f.compiled = std::move(ref.compiled);
          return operand(ref.expression, ref.resolve);
      }
      break;
    }
    case Kind::kProduct: {
      // Flatten the nested * and / into numerator and denominator factors.
      std::vector<std::pair<const Expression*, bool>> pending = {{&e, false}};
      while (!pending.empty()) {
        const auto [x, divide] = pending.back();
        pending.pop_back();
        if (x->kind == Kind::kProduct) {
          for (size_t i = x->args.size(); i-- > 0;) {
            pending.emplace_back(x->args[i].get(), x->ops[i] == '/' ? !divide : divide);
          }
        } else {
          f.factors.emplace_back(x, divide);
        }
      }
      return operand(f.factors[0].first, f.resolve);
    }
    case Kind::kNegate:
    case Kind::kPower:
    case Kind::kSum:
    case Kind::kCall:
      if (!e.args.empty()) return operand(e.args[0].get(), f.resolve);
      break;
  }
  throw ExpressionError(e.offset, e.length, "internal: cannot compile");
}

int32_t TapeBuilder::Resume(std::vector<Frame>* stack, int32_t slot) {
  using Kind = Expression::Kind;
  Frame& f = stack->back();
  const Expression& e = *f.e;
  auto finish = [&](int32_t result) {
    stack->pop_back();
    return result;
  };
  auto operand = [&](const Expression* x) {
    const SymbolResolver* resolve = f.resolve;  // f moves when the stack grows
    stack->emplace_back(x, resolve);
    return -1;
  };
  // Integer exponents use repeated multiplication: exact at a = 0 and for
  // negative a, including their derivatives.
  auto integer_power = [&](int32_t base, double k) -> std::optional<int32_t> {
    if (k != std::round(k) || std::abs(k) > 64) return std::nullopt;
    if (k == 1) return base;
    return Emit({OpCode::kPowInt, base, -1, static_cast<int32_t>(k)});
  };
  ++f.next;
  switch (e.kind) {
    case Kind::kSymbol:
      if (f.compiled) f.compiled(slot);
      return finish(slot);
    case Kind::kNegate:
      return finish(Emit({OpCode::kNeg, slot}));
    case Kind::kSum:
      f.accumulated =
          f.next == 1
              ? slot
              : Emit({e.ops[f.next - 1] == '-' ? OpCode::kSub : OpCode::kAdd, f.accumulated, slot});
      if (f.next < e.args.size()) return operand(e.args[f.next].get());
      return finish(f.accumulated);
    case Kind::kPower: {
      if (f.next == 1) {
        f.accumulated = slot;
        // A literal exponent (2, -3) is not compiled at all.
        const Expression& exponent = *e.args[1];
        std::optional<double> literal;
        if (exponent.kind == Kind::kNumber) {
          literal = exponent.number;
        } else if (exponent.kind == Kind::kNegate && exponent.args[0]->kind == Kind::kNumber) {
          literal = -exponent.args[0]->number;
        }
        if (literal) {
          if (auto power = integer_power(slot, *literal)) return finish(*power);
        }
        return operand(&exponent);
      }
      const int32_t base = f.accumulated;
      // An exponent folded to a constant: x^(1+1) is x^2.
      if (IsConst(slot)) {
        if (auto power = integer_power(base, ConstValue(slot))) return finish(*power);
        return finish(Emit({OpCode::kPowConst, base, -1, 0, ConstValue(slot)}));
      }
      return finish(Emit({OpCode::kPow, base, slot}));
    }
    case Kind::kCall:
      f.slots.push_back(slot);
      if (f.next < e.args.size()) return operand(e.args[f.next].get());
      return finish(Emit({FunctionOp(e.name), f.slots[0], f.slots.size() > 1 ? f.slots[1] : -1}));
    case Kind::kProduct:
      f.slots.push_back(slot);
      if (f.next < f.factors.size()) return operand(f.factors[f.next].first);
      return finish(CombineProduct(f));
    case Kind::kNumber:
      break;
  }
  throw ExpressionError(e.offset, e.length, "internal: cannot compile");
}

int32_t TapeBuilder::CombineProduct(const Frame& frame) {
  // slots[varying][divide]
  std::vector<int32_t> groups[2][2];
  for (size_t i = 0; i < frame.factors.size(); ++i) {
    const int32_t slot = frame.slots[i];
    groups[Varying(slot)][frame.factors[i].second].push_back(slot);
  }
  auto product = [&](const std::vector<int32_t>& slots) -> int32_t {
    if (slots.empty()) return -1;
    int32_t acc = slots[0];
    for (size_t i = 1; i < slots.size(); ++i) acc = Emit({OpCode::kMul, acc, slots[i]});
    return acc;
  };
  auto quotient = [&](int32_t num, int32_t den) -> int32_t {
    if (den < 0) return num;
    if (num < 0) num = Emit({OpCode::kConst, -1, -1, 0, 1.0});
    return Emit({OpCode::kDiv, num, den});
  };
  const int32_t fixed = quotient(product(groups[0][0]), product(groups[0][1]));
  const int32_t varying_num = product(groups[1][0]);
  const int32_t varying_den = product(groups[1][1]);
  int32_t result = varying_num;
  if (fixed >= 0) result = result < 0 ? fixed : Emit({OpCode::kMul, fixed, result});
  return quotient(result, varying_den);
}

namespace {

// Calls f(slot) for each operand slot of an instruction.
template <class F>
void ForEachOperand(const Instruction& in, F&& f) {
  if (in.op <= OpCode::kInput) return;
  f(in.a);
  if (in.b >= 0) f(in.b);
  if (in.c >= 0) f(in.c);
}

// A sum or difference with a product used nowhere else becomes one fused
// instruction (one dispatch instead of two; the product is then dead). The
// arithmetic is the same: a rounded product, then a rounded sum.
void FuseMultiplyAdd(std::vector<Instruction>& code, const std::vector<int32_t>& results) {
  std::vector<int> uses(code.size(), 0);
  for (int32_t r : results) ++uses[r];
  for (const Instruction& in : code) ForEachOperand(in, [&](int32_t s) { ++uses[s]; });
  auto single_product = [&](int32_t s) { return code[s].op == OpCode::kMul && uses[s] == 1; };
  for (Instruction& in : code) {
    if (in.op != OpCode::kAdd && in.op != OpCode::kSub) continue;
    const bool add = in.op == OpCode::kAdd;
    if (single_product(in.a)) {
      const Instruction product = code[in.a];
      --uses[in.a];
      in = {add ? OpCode::kMulAdd : OpCode::kMulSub, product.a, product.b, 0, 0.0, in.b};
    } else if (single_product(in.b)) {
      const Instruction product = code[in.b];
      --uses[in.b];
      in = {add ? OpCode::kMulAdd : OpCode::kSubMul, product.a, product.b, 0, 0.0, in.a};
    }
  }
}

}  // namespace

Tape TapeBuilder::Finish() {
  FuseMultiplyAdd(tape_.code_, tape_.results_);
  // Stable partition: instructions that depend on no state or input first.
  const auto& code = tape_.code_;
  const int n = static_cast<int>(code.size());
  // Only instructions that a result depends on are kept (folding leaves
  // unused constants behind, fusion unused products).
  std::vector<char> live(n, 0);
  for (int32_t r : tape_.results_) live[r] = 1;
  for (int i = n - 1; i >= 0; --i) {
    if (live[i]) ForEachOperand(code[i], [&](int32_t s) { live[s] = 1; });
  }
  std::vector<char> varying(n, 0);
  for (int i = 0; i < n; ++i) {
    const Instruction& in = code[i];
    if (in.op == OpCode::kState || in.op == OpCode::kInput) {
      varying[i] = 1;
    } else {
      ForEachOperand(in, [&](int32_t s) { varying[i] = varying[i] || varying[s]; });
    }
  }
  std::vector<int32_t> new_index(n);
  std::vector<Instruction> reordered;
  reordered.reserve(n);
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < n; ++i) {
      if (!live[i] || varying[i] != pass) continue;
      new_index[i] = static_cast<int32_t>(reordered.size());
      reordered.push_back(code[i]);
    }
    if (pass == 0) tape_.parameter_prefix_ = static_cast<int>(reordered.size());
  }
  for (auto& in : reordered) {
    if (in.op > OpCode::kInput) {
      in.a = new_index[in.a];
      if (in.b >= 0) in.b = new_index[in.b];
      if (in.c >= 0) in.c = new_index[in.c];
    }
  }
  for (auto& r : tape_.results_) r = new_index[r];
  tape_.code_ = std::move(reordered);
  tape_.id_ = next_tape_id.fetch_add(1);
  memo_.clear();
  varying_.clear();
  return std::move(tape_);
}

void Tape::RunCached(const double* x, const double* p, const double* u, int parameter_count,
                     double* results) const {
  struct Cache {
    uint64_t id = 0;
    std::vector<double> parameters;
    std::vector<double> slots;
  };
  thread_local Cache cache;
  const size_t bytes = sizeof(double) * parameter_count;
  if (cache.id != id_ || cache.slots.size() != code_.size() ||
      (bytes && std::memcmp(cache.parameters.data(), p, bytes) != 0)) {
    cache.id = id_;
    cache.parameters.assign(p, p + parameter_count);
    cache.slots.resize(code_.size());
    Run<double>(x, p, u, cache.slots.data(), 0);
  } else {
    Run<double>(x, p, u, cache.slots.data(), parameter_prefix_);
  }
  for (size_t i = 0; i < results_.size(); ++i) {
    results[i] = cache.slots[results_[i]];
  }
}

}  // namespace bifctl
