// The registry of the files a run has read.
#include "bifctl/model/input_files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "bifctl/model/builtin.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

int CountRecorded(const std::string& path) {
  const auto files = RecordedInputFiles();
  return static_cast<int>(std::count_if(files.begin(), files.end(),
                                        [&](const InputFile& f) { return f.path == path; }));
}

TEST(InputFilesTest, RecordsTheResolvedPathAndIdentityOnce) {
  const fs::path dir =
      fs::temp_directory_path() / ("bifctl_input_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "table.csv";
  std::ofstream(file) << "t,x\n";
  fs::create_symlink(file, dir / "link.csv");
  const std::string canonical = fs::canonical(file).string();
  RecordInputFile((dir / "." / "table.csv").string());
  RecordInputFile((dir / "link.csv").string());  // the same file
  EXPECT_EQ(CountRecorded(canonical), 1);
  struct stat st;
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  for (const InputFile& f : RecordedInputFiles()) {
    if (f.path != canonical) continue;
    EXPECT_TRUE(f.has_identity);
    EXPECT_EQ(f.device, static_cast<uint64_t>(st.st_dev));
    EXPECT_EQ(f.inode, static_cast<uint64_t>(st.st_ino));
  }
  RecordInputFile((dir / "not-yet.csv").string());  // recorded before it is read
  EXPECT_EQ(CountRecorded((fs::canonical(dir) / "not-yet.csv").string()), 1);
  RecordInputFile("");  // nothing
  fs::remove_all(dir);
}

TEST(InputFilesTest, LoadingAModelFileRecordsIt) {
  const std::string model = testing::SourcePath("models/lorenz.toml");
  LoadModel(model);
  EXPECT_EQ(CountRecorded(fs::canonical(model).string()), 1);
  LoadModel("hp115");  // built-in: no file
}

}  // namespace
}  // namespace bifctl
