// Helpers shared by the tests: models from inline text, paths.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "bifctl/model/derivatives.hpp"
#include "bifctl/model/text_model.hpp"

namespace bifctl::testing {

inline std::shared_ptr<TextModel> ModelFromText(const std::string& text) {
  return TextModel::LoadString(text, "test.toml");
}

// A model that uses every function and operator of the expression language.
inline constexpr const char* kEveryFunctionModel = R"toml(
[states]
x = 0.3
y = -0.4
z = 0.2
[parameters]
a = 0.7
b = 1.3
[inputs]
u = 0.1
[equations]
x = "sin(a*x)*cos(y) + tan(z) - x^3 + u*y + atan2(y, 1 + x^2) + (x*y)/(2 + z)"
y = "asin(0.5*x) + acos(0.3*y) + atan(z*b) + exp(-x*y) + log(2 + z) + y^-2"
z = "sqrt(1 + x^2) + sinh(y)*cosh(z) + tanh(b*x) + abs(y - 2) + min(x, 0.9) + max(y, -2) + x^b"
)toml";

inline std::string SourcePath(const std::string& relative) {
  return std::string(BIFCTL_SOURCE_DIR) + "/" + relative;
}

// An operating point at the model's defaults with one parameter set.
inline OperatingPoint DefaultsWith(const Model& model, const std::string& name, double value) {
  OperatingPoint at = OperatingPoint::Defaults(model);
  at.p[model.info().ParameterIndex(name)] = value;
  return at;
}

// The `bifctl` executable run as a user runs it.
struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

inline CommandResult RunBifctl(const std::string& arguments) {
  const std::string command = std::string(BIFCTL_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace bifctl::testing
