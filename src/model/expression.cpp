#include "bifctl/model/expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>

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

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  std::unique_ptr<Expression> Parse() {
    SkipSpace();
    if (pos_ >= text_.size()) throw ExpressionError(0, 0, "empty expression");
    auto e = ParseAdditive();
    SkipSpace();
    if (pos_ < text_.size()) {
      throw ExpressionError(static_cast<int>(pos_), 1,
                            fmt::format("unexpected '{}' after a complete "
                                        "expression",
                                        text_[pos_]));
    }
    return e;
  }

 private:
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

  std::unique_ptr<Expression> Binary(char op, std::unique_ptr<Expression> lhs,
                                     std::unique_ptr<Expression> rhs) {
    auto e = std::make_unique<Expression>();
    e->kind = Expression::Kind::kBinary;
    e->op = op;
    e->offset = lhs->offset;
    e->length = rhs->offset + rhs->length - lhs->offset;
    e->args.push_back(std::move(lhs));
    e->args.push_back(std::move(rhs));
    return e;
  }

  std::unique_ptr<Expression> ParseAdditive() {
    auto lhs = ParseMultiplicative();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size()) return lhs;
      const char c = text_[pos_];
      if (c != '+' && c != '-') return lhs;
      ++pos_;
      lhs = Binary(c, std::move(lhs), ParseMultiplicative());
    }
  }

  std::unique_ptr<Expression> ParseMultiplicative() {
    auto lhs = ParseUnary();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || AtPower()) return lhs;
      const char c = text_[pos_];
      if (c != '*' && c != '/') return lhs;
      ++pos_;
      lhs = Binary(c, std::move(lhs), ParseUnary());
    }
  }

  std::unique_ptr<Expression> ParseUnary() {
    SkipSpace();
    const size_t start = pos_;
    if (Accept('-')) {
      auto operand = ParseUnary();
      auto e = std::make_unique<Expression>();
      e->kind = Expression::Kind::kUnary;
      e->op = '-';
      e->offset = static_cast<int>(start);
      e->length = operand->offset + operand->length - e->offset;
      e->args.push_back(std::move(operand));
      return e;
    }
    if (Accept('+')) return ParseUnary();
    return ParsePower();
  }

  std::unique_ptr<Expression> ParsePower() {
    auto base = ParsePrimary();
    if (AtPower()) {
      pos_ += text_[pos_] == '^' ? 1 : 2;
      return Binary('^', std::move(base), ParseUnary());
    }
    return base;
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
                                fmt::format("unknown function '{}'", e->name));
        }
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
    throw ExpressionError(static_cast<int>(pos_), 1,
                          fmt::format("unexpected '{}' where an operand was "
                                      "expected",
                                      c));
  }

  std::unique_ptr<Expression> ParseNumber() {
    const size_t start = pos_;
    // strtod accepts every C floating literal: decimal, exponent, hex
    // (0x1.8p3); integer literals are a subset.
    const std::string rest(text_.substr(start));
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(rest.c_str(), &end);
    size_t used = static_cast<size_t>(end - rest.c_str());
    if (used == 0) {
      throw ExpressionError(static_cast<int>(start), 1, "malformed number");
    }
    pos_ += used;
    // C suffixes (f, F, l, L, u, U) change nothing here.
    while (pos_ < text_.size() &&
           std::string_view("fFlLuU").find(text_[pos_]) != std::string_view::npos)
      ++pos_;
    if (pos_ < text_.size() && IsIdentChar(text_[pos_])) {
      size_t stop = pos_;
      while (stop < text_.size() && IsIdentChar(text_[stop])) ++stop;
      throw ExpressionError(
          static_cast<int>(start), static_cast<int>(stop - start),
          fmt::format("malformed number '{}'", text_.substr(start, stop - start)));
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
};

int Precedence(const Expression& e) {
  switch (e.kind) {
    case Expression::Kind::kBinary:
      return (e.op == '+' || e.op == '-') ? 1 : (e.op == '^' ? 4 : 2);
    case Expression::Kind::kUnary:
      return 3;
    default:
      return 5;
  }
}

}  // namespace

std::unique_ptr<Expression> ParseExpression(std::string_view text) { return Parser(text).Parse(); }

void CollectSymbols(const Expression& e, std::vector<const Expression*>* symbols) {
  if (e.kind == Expression::Kind::kSymbol) symbols->push_back(&e);
  for (const auto& a : e.args) CollectSymbols(*a, symbols);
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

int EditDistance(std::string_view a, std::string_view b) {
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
  return row[b.size()];
}

std::string ToString(const Expression& e) {
  switch (e.kind) {
    case Expression::Kind::kNumber:
      return fmt::format("{}", e.number);
    case Expression::Kind::kSymbol:
      return e.name;
    case Expression::Kind::kUnary: {
      std::string inner = ToString(*e.args[0]);
      if (Precedence(*e.args[0]) < 3) inner = "(" + inner + ")";
      return "-" + inner;
    }
    case Expression::Kind::kBinary: {
      const int p = Precedence(e);
      std::string lhs = ToString(*e.args[0]);
      std::string rhs = ToString(*e.args[1]);
      // Left-associative operators need parentheses on an equal-precedence
      // right operand; ^ needs them on an equal-precedence left operand.
      const int lp = Precedence(*e.args[0]), rp = Precedence(*e.args[1]);
      if (lp < p || (e.op == '^' && lp == p)) lhs = "(" + lhs + ")";
      if (rp < p || (e.op != '^' && rp == p && e.op != '+' && e.op != '*')) rhs = "(" + rhs + ")";
      const bool spaced = e.op == '+' || e.op == '-';
      return spaced ? fmt::format("{} {} {}", lhs, e.op, rhs)
                    : fmt::format("{}{}{}", lhs, e.op, rhs);
    }
    case Expression::Kind::kCall: {
      std::string s = e.name + "(";
      for (size_t i = 0; i < e.args.size(); ++i) {
        if (i) s += ", ";
        s += ToString(*e.args[i]);
      }
      return s + ")";
    }
  }
  return "";
}

}  // namespace bifctl
