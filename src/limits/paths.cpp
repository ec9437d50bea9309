#include "bifctl/limits/paths.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <climits>
#include <cstring>

#if defined(__unix__)
#include <unistd.h>
#endif

namespace bifctl {

std::string DescribeOpenFailure(const std::string& path, int error) {
  if (error != ENAMETOOLONG) return error != 0 ? std::strerror(error) : "cannot open it";
  long name_max = 255, path_max = PATH_MAX;
#if defined(__unix__)
  // The limits of the file system the path starts in (the current one for a
  // relative path).
  const char* where = !path.empty() && path[0] == '/' ? "/" : ".";
  if (long v = pathconf(where, _PC_NAME_MAX); v > 0) name_max = v;
  if (long v = pathconf(where, _PC_PATH_MAX); v > 0) path_max = v;
#endif
  size_t longest = 0;
  for (size_t begin = 0; begin <= path.size();) {
    size_t end = path.find('/', begin);
    if (end == std::string::npos) end = path.size();
    longest = std::max(longest, end - begin);
    begin = end + 1;
  }
  if (longest > static_cast<size_t>(name_max))
    return fmt::format(
        "the file name is longer than the system allows (a part of the path has {} bytes, at "
        "most {} are allowed)",
        longest, name_max);
  return fmt::format(
      "the file name is longer than the system allows (the path has {} bytes, at most {} are "
      "allowed)",
      path.size(), path_max - 1);
}

}  // namespace bifctl
