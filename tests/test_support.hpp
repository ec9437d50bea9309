// Helpers shared by the tests: models from inline text, paths.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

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

// Tests that write to /dev/null, /dev/full and /dev/stdout call this after
// each test: a regression that replaced one of them (as root) would break
// every other program on the machine, so it is put back (as root) and named.
// Returns what was wrong ("" when nothing).
inline std::string RepairStandardDevices() {
  std::string repaired;
  for (const auto& [path, minor] : {std::pair{"/dev/null", 3}, std::pair{"/dev/full", 7}}) {
    struct stat st;
    if (::lstat(path, &st) == 0 && S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, minor)) continue;
    repaired += std::string(path) + " was replaced; ";
    if (::geteuid() == 0 && ::unlink(path) == 0) {
      ::mknod(path, S_IFCHR | 0666, makedev(1, minor));
      ::chmod(path, 0666);
    }
  }
  char target[64] = {};
  if (::readlink("/dev/stdout", target, sizeof target - 1) < 0 ||
      std::string(target) != "/proc/self/fd/1") {
    repaired += "/dev/stdout was replaced; ";
    if (::geteuid() == 0) {
      ::unlink("/dev/stdout");
      ::symlink("/proc/self/fd/1", "/dev/stdout");
    }
  }
  return repaired;
}

// Everything written into the FIFO at `path` by its first writer, read from
// a thread while the writer runs: opened without blocking and polled, so that
// a writer that never comes (or replaced the FIFO) ends the wait after
// `timeout_ms` with what arrived instead of hanging the test.
inline std::string ReadFifo(const std::string& path, int timeout_ms = 10000) {
  std::string data;
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd < 0) return data;
  bool writer_seen = false;
  for (int waited = 0; waited < timeout_ms;) {
    char buffer[65536];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      data.append(buffer, static_cast<size_t>(n));
      writer_seen = true;
    } else if (n == 0 && writer_seen) {
      break;  // the writer closed it
    } else {
      ::usleep(2000);  // no writer yet (0) or nothing to read now (EAGAIN)
      waited += 2;
    }
  }
  ::close(fd);
  return data;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace bifctl::testing
