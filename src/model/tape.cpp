#include "bifctl/model/tape.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstring>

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

int32_t TapeBuilder::CompileProduct(const Expression& e, const SymbolResolver& resolve) {
  // Flatten the chain of * and / into numerator and denominator factors.
  std::vector<std::pair<const Expression*, bool>> factors;  // (factor, divide)
  std::function<void(const Expression&, bool)> collect = [&](const Expression& x, bool divide) {
    if (x.kind == Expression::Kind::kBinary && (x.op == '*' || x.op == '/')) {
      collect(*x.args[0], divide);
      collect(*x.args[1], x.op == '/' ? !divide : divide);
    } else {
      factors.emplace_back(&x, divide);
    }
  };
  collect(e, false);
  // slots[varying][divide]
  std::vector<int32_t> groups[2][2];
  for (const auto& [factor, divide] : factors) {
    const int32_t slot = Compile(*factor, resolve);
    groups[Varying(slot)][divide].push_back(slot);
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

int32_t TapeBuilder::Compile(const Expression& e, const SymbolResolver& resolve) {
  using Kind = Expression::Kind;
  switch (e.kind) {
    case Kind::kNumber:
      return Emit({OpCode::kConst, -1, -1, 0, e.number});
    case Kind::kSymbol: {
      const SymbolRef ref = resolve(e);
      switch (ref.kind) {
        case SymbolRef::Kind::kState:
          return Emit({OpCode::kState, ref.index});
        case SymbolRef::Kind::kParameter:
          return Emit({OpCode::kParam, ref.index});
        case SymbolRef::Kind::kInput:
          return Emit({OpCode::kInput, ref.index});
        case SymbolRef::Kind::kSlot:
          return ref.index;
      }
      break;
    }
    case Kind::kUnary:
      return Emit({OpCode::kNeg, Compile(*e.args[0], resolve)});
    case Kind::kBinary: {
      if (e.op == '*' || e.op == '/') return CompileProduct(e, resolve);
      const int32_t a = Compile(*e.args[0], resolve);
      if (e.op == '^') {
        // Integer exponents use repeated multiplication: exact at a = 0
        // and for negative a, including their derivatives.
        const Expression& exponent = *e.args[1];
        double k = 0.0;
        bool constant = false;
        if (exponent.kind == Kind::kNumber) {
          k = exponent.number;
          constant = true;
        } else if (exponent.kind == Kind::kUnary && exponent.args[0]->kind == Kind::kNumber) {
          k = -exponent.args[0]->number;
          constant = true;
        }
        if (constant && k == std::round(k) && std::abs(k) <= 64) {
          if (k == 1) return a;
          return Emit({OpCode::kPowInt, a, -1, static_cast<int32_t>(k)});
        }
        const int32_t b = Compile(exponent, resolve);
        if (IsConst(b)) return Emit({OpCode::kPowConst, a, -1, 0, ConstValue(b)});
        return Emit({OpCode::kPow, a, b});
      }
      const int32_t b = Compile(*e.args[1], resolve);
      switch (e.op) {
        case '+':
          return Emit({OpCode::kAdd, a, b});
        case '-':
          return Emit({OpCode::kSub, a, b});
      }
      break;
    }
    case Kind::kCall: {
      const OpCode op = FunctionOp(e.name);
      const int32_t a = Compile(*e.args[0], resolve);
      const int32_t b = e.args.size() > 1 ? Compile(*e.args[1], resolve) : -1;
      return Emit({op, a, b});
    }
  }
  throw ExpressionError(e.offset, e.length, "internal: cannot compile");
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
