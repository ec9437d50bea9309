#include "bifctl/limits/memory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#if defined(__unix__)
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace bifctl {
namespace {

constexpr double kUnlimited = std::numeric_limits<double>::infinity();

// "MemTotal:       24683536 kB" -> bytes, for the line starting with `key`.
double MeminfoValue(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos) return 0.0;
  return std::strtod(text.c_str() + at + key.size(), nullptr) * 1024.0;
}

// A small file of /proc or /sys (a few KB at most), read with one system
// call: a fraction of what an ifstream's first use costs (10 against 150
// us here), and every run that continues or simulates reads three of them.
std::string ReadText(const std::string& path) {
  std::string text;
#if defined(__unix__)
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return text;
  char buffer[16384];
  const ssize_t n = read(fd, buffer, sizeof buffer);
  close(fd);
  if (n > 0) text.assign(buffer, static_cast<size_t>(n));
#endif
  return text;
}

// A cgroup limit file: a number of bytes, or "max" (v2); v1 writes a huge
// number for no limit.
double LimitFile(const std::string& path) {
  const std::string text = ReadText(path);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0]))) return kUnlimited;
  const double v = std::strtod(text.c_str(), nullptr);
  return v > 0 && v < 1e18 ? v : kUnlimited;
}

// The memory limit of the process's control group: /proc/self/cgroup gives
// its path (v2: "0::/path"; v1: "N:memory:/path"). Inside a container the
// path may not exist under /sys/fs/cgroup: then the root's file.
double ControlGroupLimit() {
  const std::string lines = ReadText("/proc/self/cgroup");
  double limit = kUnlimited;
  for (size_t begin = 0; begin < lines.size();) {
    size_t end = lines.find('\n', begin);
    if (end == std::string::npos) end = lines.size();
    const std::string line = lines.substr(begin, end - begin);
    begin = end + 1;
    const size_t first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    if (controllers.empty()) {
      double v = LimitFile("/sys/fs/cgroup" + path + "/memory.max");
      if (!std::isfinite(v)) v = LimitFile("/sys/fs/cgroup/memory.max");
      limit = std::min(limit, v);
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      double v = LimitFile("/sys/fs/cgroup/memory" + path + "/memory.limit_in_bytes");
      if (!std::isfinite(v)) v = LimitFile("/sys/fs/cgroup/memory/memory.limit_in_bytes");
      limit = std::min(limit, v);
    }
  }
  return limit;
}

MachineMemory Query() {
  MachineMemory m;
  const std::string meminfo = ReadText("/proc/meminfo");
  m.physical = MeminfoValue(meminfo, "MemTotal:");
  m.available = MeminfoValue(meminfo, "MemAvailable:");
#if defined(__unix__)
  if (!(m.physical > 0)) {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages > 0 && page > 0) m.physical = static_cast<double>(pages) * page;
  }
  rlimit limit{};
  m.address_space = getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY
                        ? static_cast<double>(limit.rlim_cur)
                        : kUnlimited;
#else
  m.address_space = kUnlimited;
#endif
  // Unknown: assume a small machine rather than none.
  if (!(m.physical > 0)) m.physical = 4e9;
  if (!(m.available > 0)) m.available = m.physical;
  m.control_group = ControlGroupLimit();
  return m;
}

}  // namespace

double MachineMemory::Usable() const { return std::min({available, address_space, control_group}); }

const MachineMemory& QueryMachineMemory() {
  static const MachineMemory memory = Query();
  return memory;
}

double DefaultMemoryBudget() {
  const MachineMemory& m = QueryMachineMemory();
  return std::floor(std::min(0.5 * m.physical, 0.9 * m.Usable()));
}

MemoryBudget MemoryBudget::Bytes(double bytes) {
  MemoryBudget b;
  // Not positive stays invalid (IsValid), rather than the default.
  b.total_ = bytes > 0 ? bytes : -1.0;
  return b;
}

MemoryBudget MemoryBudget::Share(double fraction) const {
  MemoryBudget b = *this;
  b.fraction_ *= fraction;
  b.spent_ *= fraction;
  return b;
}

MemoryBudget MemoryBudget::Less(double bytes) const {
  MemoryBudget b = *this;
  b.spent_ += bytes;
  return b;
}

bool MemoryBudget::Fits(double bytes) const {
  const double needed = bytes + spent_;
  // The default is at least kAlwaysAvailable on any machine bifctl runs on.
  if (is_default() && needed <= kAlwaysAvailable * fraction_) return true;
  return needed <= (is_default() ? DefaultMemoryBudget() : total_) * fraction_;
}

double MemoryBudget::bytes() const {
  return (is_default() ? DefaultMemoryBudget() : total_) * fraction_ - spent_;
}

bool MemoryBudget::IsValid() const {
  return total_ >= 0 && fraction_ > 0 && std::isfinite(total_) && std::isfinite(fraction_);
}

std::string FormatBytes(double bytes) {
  if (!std::isfinite(bytes)) return "unlimited";
  if (bytes < 1e3) return fmt::format("{:.0f} bytes", bytes);
  static const char* const kUnits[] = {"KB", "MB", "GB", "TB", "PB", "EB"};
  int unit = 0;
  double value = bytes / 1e3;
  while (value >= 999.95 && unit < 5) {
    value /= 1e3;
    ++unit;
  }
  return fmt::format("{:.{}f} {}", value, value < 9.995 ? 2 : value < 99.95 ? 1 : 0, kUnits[unit]);
}

std::optional<double> ParseByteSize(const std::string& raw) {
  size_t first = 0, last = raw.size();
  while (first < last && std::isspace(static_cast<unsigned char>(raw[first]))) ++first;
  while (last > first && std::isspace(static_cast<unsigned char>(raw[last - 1]))) --last;
  const std::string text = raw.substr(first, last - first);
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text[0])) || text[0] == '.'))
    return std::nullopt;
  char* end = nullptr;
  const double number = std::strtod(text.c_str(), &end);
  while (std::isspace(static_cast<unsigned char>(*end))) ++end;  // "3 M"
  std::string unit(end);
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (unit.size() > 1 && unit.back() == 'b' && unit != "b") unit.pop_back();  // "GB" -> "g"
  double scale = 0.0;
  if (unit.empty() || unit == "b") {
    scale = 1.0;
  } else {
    const std::string prefixes = "kmgtp";
    const size_t p = prefixes.find(unit[0]);
    if (p == std::string::npos) return std::nullopt;
    if (unit.size() == 1) {
      scale = std::pow(1e3, static_cast<double>(p + 1));
    } else if (unit.size() == 2 && unit[1] == 'i') {
      scale = std::pow(1024.0, static_cast<double>(p + 1));
    } else {
      return std::nullopt;
    }
  }
  const double bytes = number * scale;
  if (!std::isfinite(bytes) || !(bytes >= 1)) return std::nullopt;
  return std::floor(bytes);
}

double HeapBlockBytes(double bytes) {
  // glibc: an 8-byte header, 16-byte granules, 32 bytes at least; Eigen
  // over-allocates by the alignment (32 with AVX) to align by hand.
  const double request = bytes + 32.0 + 8.0;
  return std::max(32.0, 16.0 * std::ceil(request / 16.0));
}

}  // namespace bifctl
