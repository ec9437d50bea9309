#include "bifctl/model/expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>

#include "bifctl/model/input_limits.hpp"
#include "bifctl/model/source_text.hpp"

namespace bifctl {

namespace {

struct FunctionEntry {
  std::string_view name;
  int arity;
};
constexpr FunctionEntry kFunctions[] = {
    {"sin", 1},  {"cos", 1},   {"tan", 1},  {"asin", 1}, {"acos", 1}, {"atan", 1},
    {"sinh", 1}, {"cosh", 1},  {"tanh", 1}, {"exp", 1},  {"log", 1},  {"sqrt", 1},
    {"abs", 1},  {"atan2", 2}, {"min", 2},  {"max", 2},
};

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The character at text[i] as a message shows it, and its length in bytes:
// 'c', or 'ι' (U+03B9), or U+0007 for a control, or byte 0xFF.
std::pair<std::string, int> Describe(std::string_view text, size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  if (c >= 0x20 && c < 0x7F) return {fmt::format("'{}'", text[i]), 1};
  if (c < 0x80) return {fmt::format("U+{:04X}", c), 1};
  const size_t n = Utf8SequenceLength(text, i);
  if (n == 0) return {fmt::format("byte 0x{:02X}", c), 1};
  return {fmt::format("'{}'", text.substr(i, n)), static_cast<int>(n)};
}

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  std::unique_ptr<Expression> Parse() {
    if (text_.size() > kMaxExpressionBytes) {
      throw ExpressionError(0, 1,
                            fmt::format("the expression is {} bytes long, longer than the limit "
                                        "of {} MiB",
                                        text_.size(), kMaxExpressionBytes >> 20));
    }
    SkipSpace();
    if (pos_ >= text_.size()) throw ExpressionError(0, 0, "empty expression");
    auto e = ParseAdditive();
    SkipSpace();
    if (pos_ < text_.size()) {
      const auto [shown, length] = Describe(text_, pos_);
      throw ExpressionError(static_cast<int>(pos_), length,
                            fmt::format("unexpected {} after a complete expression", shown));
    }
    return e;
  }

 private:
  // One level of nesting (a parenthesis, a call, the exponent of ^) for as
  // long as it lives; `at` is where it opens.
  class Level {
   public:
    Level(Parser* parser, size_t at, int levels = 1) : parser_(parser), levels_(levels) {
      parser_->depth_ += levels;
      if (parser_->depth_ > kMaxExpressionDepth) TooDeep(at);
    }
    ~Level() { parser_->depth_ -= levels_; }
    Level(const Level&) = delete;
    Level& operator=(const Level&) = delete;

   private:
    Parser* parser_;
    int levels_;
  };

  [[noreturn]] static void TooDeep(size_t at) {
    throw ExpressionError(static_cast<int>(at), 1,
                          fmt::format("the expression nests deeper than {} levels (parentheses, "
                                      "function calls, unary minus signs and the exponents of ^ "
                                      "each open one)",
                                      kMaxExpressionDepth));
  }

  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool Accept(char c) {
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool AtPower() {
    SkipSpace();
    return pos_ < text_.size() &&
           (text_[pos_] == '^' ||
            (text_[pos_] == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*'));
  }

  static void Span(Expression* e) {
    e->offset = e->args.front()->offset;
    e->length = e->args.back()->offset + e->args.back()->length - e->offset;
  }

  // operand (op operand)*, as one n-ary node when there is an operator.
  template <class Operand>
  std::unique_ptr<Expression> Chain(Expression::Kind kind, char first_op, const char* ops,
                                    Operand operand) {
    auto first = operand();
    std::unique_ptr<Expression> chain;
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || AtPower()) break;
      const char c = text_[pos_];
      if (c != ops[0] && c != ops[1]) break;
      ++pos_;
      if (!chain) {
        chain = std::make_unique<Expression>();
        chain->kind = kind;
        chain->ops.push_back(first_op);
        chain->args.push_back(std::move(first));
      }
      chain->args.push_back(operand());
      chain->ops.push_back(c);
    }
    if (!chain) return first;
    Span(chain.get());
    return chain;
  }

  std::unique_ptr<Expression> ParseAdditive() {
    return Chain(Expression::Kind::kSum, '+', "+-", [this] { return ParseMultiplicative(); });
  }
  std::unique_ptr<Expression> ParseMultiplicative() {
    return Chain(Expression::Kind::kProduct, '*', "*/", [this] { return ParseUnary(); });
  }

  // Signs, then a power: a run of signs is read in a loop; each minus is a
  // node (and a level), a plus changes nothing.
  std::unique_ptr<Expression> ParseUnary() {
    std::vector<size_t> minus;
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '-' && text_[pos_] != '+')) break;
      if (text_[pos_] == '-') {
        minus.push_back(pos_);
        if (depth_ + static_cast<int>(minus.size()) > kMaxExpressionDepth) TooDeep(pos_);
      }
      ++pos_;
    }
    std::unique_ptr<Expression> e;
    {
      const Level level(this, 0, static_cast<int>(minus.size()));
      e = ParsePower();
    }
    for (auto it = minus.rbegin(); it != minus.rend(); ++it) {
      auto negate = std::make_unique<Expression>();
      negate->kind = Expression::Kind::kNegate;
      negate->offset = static_cast<int>(*it);
      negate->length = e->offset + e->length - negate->offset;
      negate->args.push_back(std::move(e));
      e = std::move(negate);
    }
    return e;
  }

  std::unique_ptr<Expression> ParsePower() {
    auto base = ParsePrimary();
    if (!AtPower()) return base;
    const size_t at = pos_;
    pos_ += text_[pos_] == '^' ? 1 : 2;
    const Level level(this, at);
    auto e = std::make_unique<Expression>();
    e->kind = Expression::Kind::kPower;
    e->args.push_back(std::move(base));
    e->args.push_back(ParseUnary());
    Span(e.get());
    return e;
  }

  std::unique_ptr<Expression> ParsePrimary() {
    SkipSpace();
    if (pos_ >= text_.size()) {
      throw ExpressionError(static_cast<int>(pos_), 0,
                            "expression ends where an operand was expected");
    }
    const size_t start = pos_;
    const char c = text_[pos_];
    if (c == '(') {
      const Level level(this, start);
      ++pos_;
      auto inner = ParseAdditive();
      if (!Accept(')')) {
        throw ExpressionError(static_cast<int>(start), 1, "'(' is never closed");
      }
      inner->offset = static_cast<int>(start);
      inner->length = static_cast<int>(pos_ - start);
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      return ParseNumber();
    }
    if (IsIdentStart(c)) {
      while (pos_ < text_.size() && IsIdentChar(text_[pos_])) ++pos_;
      auto e = std::make_unique<Expression>();
      e->name = std::string(text_.substr(start, pos_ - start));
      e->offset = static_cast<int>(start);
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == '(') {
        e->kind = Expression::Kind::kCall;
        const int arity = FunctionArity(e->name);
        if (arity < 0) {
          throw ExpressionError(e->offset, static_cast<int>(e->name.size()),
                                fmt::format("unknown function '{}'", Abbreviate(e->name)));
        }
        const Level level(this, start);
        ++pos_;
        if (!Accept(')')) {
          do {
            e->args.push_back(ParseAdditive());
          } while (Accept(','));
          if (!Accept(')')) {
            throw ExpressionError(static_cast<int>(start), static_cast<int>(pos_ - start),
                                  fmt::format("call of '{}' is not closed "
                                              "with ')'",
                                              e->name));
          }
        }
        e->length = static_cast<int>(pos_ - start);
        if (static_cast<int>(e->args.size()) != arity) {
          throw ExpressionError(e->offset, e->length,
                                fmt::format("function '{}' takes {} argument{}, given {}", e->name,
                                            arity, arity == 1 ? "" : "s", e->args.size()));
        }
        return e;
      }
      e->length = static_cast<int>(e->name.size());
      if (e->name == "pi") {
        e->kind = Expression::Kind::kNumber;
        e->number = 3.14159265358979323846;
      } else {
        e->kind = Expression::Kind::kSymbol;
      }
      return e;
    }
    const auto [shown, length] = Describe(text_, pos_);
    throw ExpressionError(static_cast<int>(pos_), length,
                          fmt::format("unexpected {} where an operand was expected", shown));
  }

  std::unique_ptr<Expression> ParseNumber() {
    const size_t start = pos_;
    // strtod accepts every C floating literal: decimal, exponent, hex
    // (0x1.8p3); integer literals are a subset. It is given the longest
    // run of characters a literal can have (not the rest of the text: a
    // 20,000-term sum would copy it 20,000 times).
    size_t stop = start;
    while (stop < text_.size()) {
      const char s = text_[stop];
      const char before = stop > start ? text_[stop - 1] : 0;
      const bool sign = (s == '+' || s == '-') &&
                        (before == 'e' || before == 'E' || before == 'p' || before == 'P');
      if (!IsIdentChar(s) && s != '.' && !sign) break;
      ++stop;
    }
    const std::string literal(text_.substr(start, stop - start));
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(literal.c_str(), &end);
    size_t used = static_cast<size_t>(end - literal.c_str());
    if (used == 0) {
      throw ExpressionError(static_cast<int>(start), 1, "malformed number");
    }
    pos_ += used;
    // C suffixes (f, F, l, L, u, U) change nothing here.
    while (pos_ < text_.size() &&
           std::string_view("fFlLuU").find(text_[pos_]) != std::string_view::npos)
      ++pos_;
    if (pos_ < text_.size() && IsIdentChar(text_[pos_])) {
      size_t bad = pos_;
      while (bad < text_.size() && IsIdentChar(text_[bad])) ++bad;
      throw ExpressionError(static_cast<int>(start), static_cast<int>(bad - start),
                            fmt::format("malformed number '{}'",
                                        text_.substr(start, std::min<size_t>(bad - start, 80))));
    }
    if (errno == ERANGE && std::abs(value) > 1.0) {
      throw ExpressionError(static_cast<int>(start), static_cast<int>(pos_ - start),
                            "number out of range of double precision");
    }
    auto e = std::make_unique<Expression>();
    e->kind = Expression::Kind::kNumber;
    e->number = value;
    e->offset = static_cast<int>(start);
    e->length = static_cast<int>(pos_ - start);
    return e;
  }

  std::string_view text_;
  size_t pos_ = 0;
  int depth_ = 0;
};

int Precedence(const Expression& e) {
  switch (e.kind) {
    case Expression::Kind::kSum:
      return 1;
    case Expression::Kind::kProduct:
      return 2;
    case Expression::Kind::kNegate:
      return 3;
    case Expression::Kind::kPower:
      return 4;
    default:
      return 5;
  }
}

// Writes e, in parentheses when `parenthesise`. The recursion is as deep as
// the tree, which the parser bounds.
void Write(const Expression& e, bool parenthesise, std::string* out) {
  if (parenthesise) *out += '(';
  switch (e.kind) {
    case Expression::Kind::kNumber:
      *out += fmt::format("{}", e.number);
      break;
    case Expression::Kind::kSymbol:
      *out += e.name;
      break;
    case Expression::Kind::kNegate:
      *out += '-';
      Write(*e.args[0], Precedence(*e.args[0]) < 3, out);
      break;
    case Expression::Kind::kPower:
      // ^ is right-associative: an equal-precedence left operand needs
      // parentheses.
      Write(*e.args[0], Precedence(*e.args[0]) <= 4, out);
      *out += '^';
      Write(*e.args[1], Precedence(*e.args[1]) < 4, out);
      break;
    case Expression::Kind::kSum:
    case Expression::Kind::kProduct: {
      // Left-associative: an equal-precedence operand after - or / needs
      // parentheses.
      const bool sum = e.kind == Expression::Kind::kSum;
      const int p = sum ? 1 : 2;
      for (size_t i = 0; i < e.args.size(); ++i) {
        if (i > 0) {
          if (sum) {
            *out += ' ', *out += e.ops[i], *out += ' ';
          } else {
            *out += e.ops[i];
          }
        }
        const int q = Precedence(*e.args[i]);
        Write(*e.args[i], q < p || (i > 0 && q == p && (e.ops[i] == '-' || e.ops[i] == '/')), out);
      }
      break;
    }
    case Expression::Kind::kCall:
      *out += e.name;
      *out += '(';
      for (size_t i = 0; i < e.args.size(); ++i) {
        if (i) *out += ", ";
        Write(*e.args[i], false, out);
      }
      *out += ')';
      break;
  }
  if (parenthesise) *out += ')';
}

}  // namespace

std::unique_ptr<Expression> ParseExpression(std::string_view text) { return Parser(text).Parse(); }

Expression::~Expression() {
  std::vector<std::unique_ptr<Expression>> pending = std::move(args);
  while (!pending.empty()) {
    std::unique_ptr<Expression> e = std::move(pending.back());
    pending.pop_back();
    for (auto& a : e->args) pending.push_back(std::move(a));
    e->args.clear();
  }
}

void CollectSymbols(const Expression& e, std::vector<const Expression*>* symbols) {
  std::vector<const Expression*> pending = {&e};
  while (!pending.empty()) {
    const Expression* x = pending.back();
    pending.pop_back();
    if (x->kind == Expression::Kind::kSymbol) symbols->push_back(x);
    for (auto a = x->args.rbegin(); a != x->args.rend(); ++a) pending.push_back(a->get());
  }
}

int FunctionArity(std::string_view name) {
  for (const auto& f : kFunctions) {
    if (f.name == name) return f.arity;
  }
  return -1;
}

bool IsReservedName(std::string_view name) { return name == "pi" || FunctionArity(name) >= 0; }

bool IsIdentifier(std::string_view name) {
  if (name.empty() || !IsIdentStart(name[0])) return false;
  for (char c : name) {
    if (!IsIdentChar(c)) return false;
  }
  return true;
}

int EditDistance(std::string_view a, std::string_view b, int limit) {
  const size_t difference = a.size() > b.size() ? a.size() - b.size() : b.size() - a.size();
  if (difference >= static_cast<size_t>(limit)) return limit;
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return std::min(row[b.size()], limit);
}

std::string ToString(const Expression& e) {
  std::string out;
  Write(e, false, &out);
  return out;
}

}  // namespace bifctl
