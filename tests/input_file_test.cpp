// Reading an input file: its text, or an InputError naming the path.
#include "bifctl/model/input_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

std::string ErrorOf(const std::string& path) {
  try {
    ReadInputFile(path, "model file");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, ReadsTheWholeFile) {
  const std::string path = ::testing::TempDir() + "/input_file_test.toml";
  std::ofstream(path) << std::string(100000, 'a') << "\nb";
  EXPECT_EQ(ReadInputFile(path, "model file"), std::string(100000, 'a') + "\nb");
  std::filesystem::remove(path);
}

TEST(InputFile, NamesWhatIsWrong) {
  const std::string dir = ::testing::TempDir();
  EXPECT_EQ(ErrorOf(dir), dir + ": error: is a directory, not a model file");
  EXPECT_NE(ErrorOf(dir + "/no/such/file.toml")
                .find("file.toml: error: cannot open the model "
                      "file: No such file or directory"),
            std::string::npos);
  // A device without end is refused at the limit, not read forever.
  EXPECT_EQ(ErrorOf("/dev/zero"),
            "/dev/zero: error: the model file is larger than 4 MiB, the limit on input files");
}

}  // namespace
}  // namespace bifctl
