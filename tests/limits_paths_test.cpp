// Why a file cannot be opened, in words.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "bifctl/limits/paths.hpp"

namespace bifctl {
namespace {

TEST(OpenFailure, NamesTheLimitALongNameExceeds) {
  const std::string part(300, 'a');
  const std::string path = "/tmp/" + part + ".toml";
  errno = 0;
  std::ifstream in(path);
  ASSERT_FALSE(in);
  ASSERT_EQ(errno, ENAMETOOLONG);
  const std::string why = DescribeOpenFailure(path, errno);
  EXPECT_NE(why.find("longer than the system allows"), std::string::npos) << why;
  EXPECT_NE(why.find("a part of the path has 305 bytes, at most 255"), std::string::npos) << why;
}

TEST(OpenFailure, ALongPathOfShortParts) {
  std::string path;
  while (path.size() < 5000) path += "/abcdefgh";
  const std::string why = DescribeOpenFailure(path, ENAMETOOLONG);
  EXPECT_NE(why.find("the path has " + std::to_string(path.size()) + " bytes, at most 4095"),
            std::string::npos)
      << why;
}

TEST(OpenFailure, OtherErrorsAsTheCLibrarySaysThem) {
  EXPECT_EQ(DescribeOpenFailure("x", ENOENT), std::strerror(ENOENT));
  EXPECT_EQ(DescribeOpenFailure("x", EACCES), std::strerror(EACCES));
  EXPECT_EQ(DescribeOpenFailure("x", 0), "cannot open it");
}

}  // namespace
}  // namespace bifctl
