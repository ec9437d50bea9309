#include "bifctl/model/input_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "bifctl/limits/paths.hpp"
#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_files.hpp"
#include "bifctl/model/input_limits.hpp"

namespace bifctl {

std::string ReadInputFile(const std::string& path, const std::string& what) {
  return ReadInputFile(path, what, kMaxInputFileBytes);
}

std::string ReadInputFile(const std::string& path, const std::string& what, size_t max_bytes) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw InputError({path, 0, 0}, fmt::format("is a directory, not a {}", what));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0}, fmt::format("cannot open the {}: {}", what,
                                               DescribeOpenFailure(path, errno ? errno : ENOENT)));
  }
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw InputError({path, 0, 0},
                       fmt::format("the {} is larger than {} MiB, the limit on input files", what,
                                   max_bytes >> 20));
    }
  }
  if (in.bad()) throw InputError({path, 0, 0}, fmt::format("cannot read the {}", what));
  RecordInputFile(path);  // no output of the run may replace it (io/output_files.hpp)
  return text;
}

}  // namespace bifctl
