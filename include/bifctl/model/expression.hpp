// Parser for the expression language of model files:
//   + - * / ^ (also **), unary minus, parentheses, numbers in C notation,
//   pi, and sin cos tan asin acos atan atan2 sinh cosh tanh exp log sqrt abs
//   min max.
// ^ binds tighter than unary minus (-x^2 = -(x^2)) and is right-associative.
// Sums and products are n-ary nodes (a 20,000-term sum is one node with
// 20,000 operands, evaluated left to right), and nesting is limited to
// kMaxExpressionDepth levels (input_limits.hpp), so that no walker of the tree
// recurses deeper than that.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bifctl {

// A syntax error inside one expression; offset/length index the expression
// text so the caller can point at the file line and column.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(int offset, int length, const std::string& message)
      : std::runtime_error(message), offset(offset), length(length) {}
  int offset;
  int length;
};

struct Expression {
  enum class Kind {
    kNumber,
    kSymbol,
    kNegate,   // -args[0]
    kPower,    // args[0] ^ args[1]
    kSum,      // args[0] ops[1] args[1] ops[2] ... with ops '+' or '-', left to right
    kProduct,  // the same with '*' or '/'
    kCall,     // name(args...)
  };
  Kind kind = Kind::kNumber;
  double number = 0.0;
  std::string name;  // symbol or function name
  std::string ops;   // kSum, kProduct: the operator before each operand (ops[0] is '+' or '*')
  std::vector<std::unique_ptr<Expression>> args;
  int offset = 0;  // position of this node's text in the source
  int length = 0;

  Expression() = default;
  Expression(Expression&&) = default;
  Expression& operator=(Expression&&) = default;
  // Frees the tree without recursion (a tree built by hand may be deep).
  ~Expression();
};

// Throws ExpressionError for a syntax error, an expression longer than
// kMaxExpressionBytes or nested deeper than kMaxExpressionDepth.
std::unique_ptr<Expression> ParseExpression(std::string_view text);

// Every symbol (not function) name the expression refers to, with offsets,
// left to right.
void CollectSymbols(const Expression& e, std::vector<const Expression*>* symbols);

// The function table: arity of a known function, or -1.
int FunctionArity(std::string_view name);
// Names that model symbols may not use (functions and constants).
bool IsReservedName(std::string_view name);
// A valid identifier: letter or '_' then letters, digits, '_'.
bool IsIdentifier(std::string_view name);

// Levenshtein distance, for "did you mean" suggestions; `limit` when it is at
// least `limit` (found without the quadratic work when the lengths differ by
// that much, so that a long unknown name costs nothing).
int EditDistance(std::string_view a, std::string_view b, int limit = 1 << 30);

// Back to text (fully parenthesised where needed), for messages and `info`.
std::string ToString(const Expression& e);

}  // namespace bifctl
