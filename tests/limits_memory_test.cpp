// What the machine can hold, byte sizes as people write them.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "bifctl/limits/memory.hpp"

namespace bifctl {
namespace {

double MeminfoKilobytes(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  return 0.0;
}

TEST(MachineMemory, ReadsTheKernelsFigures) {
  const MachineMemory& m = QueryMachineMemory();
  EXPECT_EQ(m.physical, MeminfoKilobytes("MemTotal:") * 1024);
  EXPECT_GT(m.available, 0.0);
  EXPECT_LE(m.available, m.physical);
  rlimit limit{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &limit), 0);
  if (limit.rlim_cur == RLIM_INFINITY) {
    EXPECT_TRUE(std::isinf(m.address_space));
  } else {
    EXPECT_EQ(m.address_space, static_cast<double>(limit.rlim_cur));
  }
  EXPECT_GT(m.control_group, 0.0);
  EXPECT_EQ(m.Usable(), std::min({m.available, m.address_space, m.control_group}));
  // Read once: the same object every time.
  EXPECT_EQ(&QueryMachineMemory(), &m);
}

TEST(MachineMemory, DefaultBudgetIsHalfThePhysicalMemoryAtMostNinetyPercentOfTheUsable) {
  const MachineMemory& m = QueryMachineMemory();
  const double budget = DefaultMemoryBudget();
  EXPECT_EQ(budget, std::floor(std::min(0.5 * m.physical, 0.9 * m.Usable())));
  EXPECT_GT(budget, 0.0);
}

TEST(MemoryBudget, SharesAndWhatIsSpentCompose) {
  const MemoryBudget b = MemoryBudget::Bytes(1000);
  EXPECT_TRUE(b.IsValid());
  EXPECT_FALSE(b.is_default());
  EXPECT_EQ(b.bytes(), 1000.0);
  EXPECT_TRUE(b.Fits(1000));
  EXPECT_FALSE(b.Fits(1001));
  // A quarter of what is left after 200: (1000 - 200) / 4.
  const MemoryBudget c = b.Less(200).Share(0.25);
  EXPECT_EQ(c.bytes(), 200.0);
  EXPECT_TRUE(c.Fits(200));
  EXPECT_FALSE(c.Fits(201));
  // A quarter, then 50 of it spent.
  EXPECT_EQ(b.Share(0.25).Less(50).bytes(), 200.0);
  EXPECT_FALSE(b.Less(1500).Fits(0));
  EXPECT_FALSE(MemoryBudget::Bytes(0).IsValid());
  EXPECT_FALSE(MemoryBudget::Bytes(-1).IsValid());
  EXPECT_FALSE(MemoryBudget::Bytes(NAN).IsValid());
  EXPECT_FALSE(b.Share(0).IsValid());
}

TEST(MemoryBudget, TheDefaultIsTheMachinesAndSmallRequestsAlwaysFit) {
  const MemoryBudget d;
  EXPECT_TRUE(d.is_default());
  EXPECT_TRUE(d.IsValid());
  EXPECT_EQ(d.bytes(), DefaultMemoryBudget());
  EXPECT_GE(DefaultMemoryBudget(), kAlwaysAvailable);
  EXPECT_TRUE(d.Fits(kAlwaysAvailable));
  EXPECT_TRUE(d.Fits(DefaultMemoryBudget()));
  EXPECT_FALSE(d.Fits(DefaultMemoryBudget() + 1e6));
  EXPECT_EQ(d.Share(0.5).Less(1e6).bytes(), 0.5 * DefaultMemoryBudget() - 1e6);
}

TEST(ByteSize, ParsesDecimalAndBinaryUnits) {
  EXPECT_EQ(ParseByteSize("1048576"), 1048576.0);
  EXPECT_EQ(ParseByteSize("2G"), 2e9);
  EXPECT_EQ(ParseByteSize("1.5GB"), 1.5e9);
  EXPECT_EQ(ParseByteSize("500M"), 5e8);
  EXPECT_EQ(ParseByteSize("500mb"), 5e8);
  EXPECT_EQ(ParseByteSize("64K"), 64e3);
  EXPECT_EQ(ParseByteSize("64KiB"), 65536.0);
  EXPECT_EQ(ParseByteSize("4GiB"), 4.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(ParseByteSize("4Gi"), 4.0 * 1024 * 1024 * 1024);
  EXPECT_EQ(ParseByteSize("1T"), 1e12);
  EXPECT_EQ(ParseByteSize(" 3 M "), 3e6);
  EXPECT_EQ(ParseByteSize("100b"), 100.0);
}

TEST(ByteSize, RefusesWhatIsNotASize) {
  for (const char* text : {"", "G", "-1G", "0", "0.5", "1X", "1GG", "1Gx", "nan", "inf", "1e400",
                           "1 2", "abc", "1KiBB"})
    EXPECT_FALSE(ParseByteSize(text).has_value()) << text;
}

TEST(ByteSize, FormatsWithThreeSignificantDigits) {
  EXPECT_EQ(FormatBytes(900), "900 bytes");
  EXPECT_EQ(FormatBytes(12345), "12.3 KB");
  EXPECT_EQ(FormatBytes(320e6), "320 MB");
  EXPECT_EQ(FormatBytes(1.5e9), "1.50 GB");
  EXPECT_EQ(FormatBytes(999.96e6), "1.00 GB");
  EXPECT_EQ(FormatBytes(2.6e12), "2.60 TB");
  EXPECT_EQ(FormatBytes(INFINITY), "unlimited");
}

TEST(HeapBlock, GlibcHeaderRoundingAndEigenAlignment) {
  EXPECT_EQ(HeapBlockBytes(0), 48.0);   // 0 + 32 + 8 -> 48
  EXPECT_EQ(HeapBlockBytes(32), 80.0);  // four doubles
  EXPECT_EQ(HeapBlockBytes(8000), 8048.0);
  for (double b : {1.0, 17.0, 100.0, 1e6}) {
    EXPECT_GE(HeapBlockBytes(b), b + 40);
    EXPECT_EQ(std::fmod(HeapBlockBytes(b), 16.0), 0.0);
  }
}

}  // namespace
}  // namespace bifctl
