// The bifctl process's heap in transparent huge pages.
#include "bifctl/cli/huge_page_heap.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace bifctl {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// AnonHugePages (kB) of the mappings that contain `address`.
long HugePagesAround(const void* address) {
  std::ifstream maps("/proc/self/smaps");
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::string line;
  bool inside = false;
  long kilobytes = 0;
  while (std::getline(maps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> lo >> dash >> hi && dash == '-' && line.find(':') > 20) {
      inside = lo <= a && a < hi;
    } else if (inside && line.rfind("AnonHugePages:", 0) == 0) {
      kilobytes += std::stol(line.substr(14));
    }
  }
  return kilobytes;
}

TEST(HugePageHeap, LargeBlocksComeFromTheHeapInHugePages) {
#if defined(__linux__) && defined(__GLIBC__)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "a sanitizer's allocator does not grow the heap with sbrk";
#endif
  const HugePageHeapStatus heap = UseHugePagesForTheHeap();
  ASSERT_TRUE(heap.grown);
  // 4 MB: without the set-up, malloc would map it separately, far above
  // the program break; now it lies in the heap, below it.
  std::vector<double> block(std::size_t{1} << 19, 0.0);
  std::iota(block.begin(), block.end(), 0.0);
  EXPECT_EQ(block.back(), static_cast<double>(block.size() - 1));
  EXPECT_LT(reinterpret_cast<std::uintptr_t>(block.data()),
            reinterpret_cast<std::uintptr_t>(sbrk(0)));
  const std::string mode = ReadFile("/sys/kernel/mm/transparent_hugepage/enabled");
  if (mode.empty() || mode.find("[never]") != std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off on this machine";
  EXPECT_TRUE(heap.advised);
  if (!heap.collapsed) GTEST_SKIP() << "no MADV_COLLAPSE (Linux before 6.1)";
  EXPECT_GE(HugePagesAround(block.data()), 2048);
#else
  GTEST_SKIP() << "Linux and glibc only";
#endif
}

}  // namespace
}  // namespace bifctl
