// The two kinds of failure a user sees: bad input (exit code 2) and a
// numerical failure with its reason (exit code 1).
#pragma once

#include <stdexcept>
#include <string>

namespace bifctl {

// Where in a source file something is; line and column are 1-based, 0 when
// unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string ToString() const;
};

// Bad input: a malformed model file, an unknown name, a value out of range.
// what() is the complete message, "file:line:column: message" followed by the
// offending text when a location is known.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  InputError(const SourceLocation& where, const std::string& message,
             const std::string& offending_text = "");
  const SourceLocation& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  SourceLocation where_;
  std::string reason_;
};

// A computation that did not succeed: Newton divergence, a singular matrix,
// NaN in the model.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bifctl
