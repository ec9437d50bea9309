// Built-in models written in C++ (see cpp_model.hpp), and the one place that
// turns a MODEL argument (built-in name or file path) into a model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bifctl/model/model.hpp"

namespace bifctl {

// HP115 lateral wing-rock model: the same equations as models/hp115.toml.
// States beta, p, r, phi; inputs dCl, dCn.
struct Hp115Model {
  static ModelInfo Info();
  static std::vector<std::string> EquationText();
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const;
};

// Lorenz system: Hopf points at rho = sigma (sigma + beta + 3)/(sigma -
// beta - 1), pitchfork at rho = 1.
struct LorenzModel {
  static ModelInfo Info();
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const;
};

// Brusselator: equilibrium (a, b/a), Hopf point at b = 1 + a^2.
struct BrusselatorModel {
  static ModelInfo Info();
  template <class T>
  void Rhs(const T* x, const T* p, const T* u, T* f) const;
};

std::vector<std::string> BuiltinModelNames();

// The model file of a built-in model (models/NAME.toml, compiled in), or
// nullopt. Closed-loop models derived from a built-in model start from it.
std::optional<std::string> BuiltinModelText(const std::string& name);

// A built-in name ("hp115", "lorenz", "brusselator", the F-16 forms), a model file
// path or an aircraft file path (aircraft/aircraft_file.hpp).
// InputError when neither.
ModelPtr LoadModel(const std::string& name_or_path);

}  // namespace bifctl
