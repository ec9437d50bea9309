// Reading an input file (a model file, an aircraft file, a CSV table) whole,
// with the checks every reader needs: the path names a readable file, not a
// directory, and the file is no larger than kMaxInputFileBytes
// (input_limits.hpp); a device that never ends (/dev/zero) is refused at
// the limit instead of filling the memory.
#pragma once

#include <cstddef>
#include <string>

namespace bifctl {

// The contents of `path`. `what` names the file in messages ("model file",
// "aircraft file", "table file"). Throws InputError naming the path. At
// most `max_bytes` (kMaxInputFileBytes unless said).
std::string ReadInputFile(const std::string& path, const std::string& what);
std::string ReadInputFile(const std::string& path, const std::string& what, size_t max_bytes);

}  // namespace bifctl
