// A model whose name, description, units and descriptions are markup and
// script, for the escaping tests of the HTML report (report_test.cpp,
// report_browser_test.cpp). Its equations are the Hopf normal form
// x' = mu x - y - x r^2, y' = x + mu y - y r^2: a supercritical Hopf point
// at mu = 0 with orbits of radius sqrt(mu).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace bifctl::testing {

inline constexpr const char* kHostileModel = R"toml(
[model]
name = "<script>alert(1)</script>"
description = "</script><script>alert(2)</script> & <img src=x onerror=alert(3)> \u2028 end"

[states]
x = { initial = 0.0, unit = "<b>m</b>", description = "<script>alert(4)</script>" }
y = { initial = 0.0, unit = "1", description = "\"quoted\" & 'single'" }

[parameters]
mu = { value = -0.5, unit = "1/s", description = "<!-- <script>alert(5)</script>" }

[equations]
x = "mu*x - y - x*(x^2 + y^2)"
y = "x + mu*y - y*(x^2 + y^2)"
)toml";

// Writes the model into `directory` (created) and returns its path.
inline std::string WriteHostileModel(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  const auto path = directory / "hostile.toml";
  std::ofstream(path) << kHostileModel;
  return path.string();
}

}  // namespace bifctl::testing
