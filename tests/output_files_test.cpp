// The output set: what each kind of path becomes, what is refused before
// anything is computed, and that a commit writes every output or none.
#include "bifctl/io/output_files.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_files.hpp"
#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

class OutputFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bifctl_output_files_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    const std::string repaired = testing::RepairStandardDevices();
    EXPECT_EQ(repaired, "") << "put back";
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  static std::string Read(const std::string& path) { return testing::ReadFile(path); }
  // Names in the directory that are bifctl temporaries.
  int Temporaries() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_))
      n += e.path().filename().string().rfind(".bifctl-tmp.", 0) == 0;
    return n;
  }
  // The message of the InputError that `f` throws ("" when none).
  template <class F>
  static std::string InputErrorOf(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  std::ostringstream stdout_;
};

TEST_F(OutputFilesTest, NewFileIsWrittenWithTheUmaskAndNoTemporaryRemains) {
  const mode_t previous = ::umask(077);
  OutputFiles outputs(stdout_);
  outputs.Add(Path("new.json"), "--json");
  EXPECT_EQ(outputs.TargetOf(Path("new.json")), OutputTarget::kReplace);
  outputs.Stage(Path("new.json"), "{}\n");
  outputs.Commit();
  ::umask(previous);
  EXPECT_EQ(Read(Path("new.json")), "{}\n");
  struct stat st;
  ASSERT_EQ(::stat(Path("new.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(Temporaries(), 0);
  EXPECT_FALSE(outputs.WritesToStandardOutput());
}

TEST_F(OutputFilesTest, ExistingFileIsReplacedKeepingItsModeAndOwner) {
  const std::string path = Write("old.csv", "old contents\n");
  ASSERT_EQ(::chmod(path.c_str(), 0604), 0);
  if (::geteuid() == 0) ASSERT_EQ(::chown(path.c_str(), 65534, 65534), 0);
  struct stat before;
  ASSERT_EQ(::stat(path.c_str(), &before), 0);
  OutputFiles outputs(stdout_);
  outputs.Add(path, "--csv");
  outputs.Stage(path, "new contents\n");
  outputs.Commit();
  struct stat after;
  ASSERT_EQ(::stat(path.c_str(), &after), 0);
  EXPECT_EQ(Read(path), "new contents\n");
  EXPECT_NE(after.st_ino, before.st_ino);  // replaced (renamed over), not rewritten in place
  EXPECT_EQ(after.st_mode & 07777, 0604u);
  EXPECT_EQ(after.st_uid, before.st_uid);
  EXPECT_EQ(after.st_gid, before.st_gid);
}

TEST_F(OutputFilesTest, SymbolicLinkStaysALinkAndItsTargetGetsTheContent) {
  const std::string target = Write("target.json", "old");
  fs::create_symlink(target, Path("link.json"));
  OutputFiles outputs(stdout_);
  outputs.Add(Path("link.json"), "--json");
  EXPECT_EQ(outputs.TargetOf(Path("link.json")), OutputTarget::kWriteThrough);
  outputs.Stage(Path("link.json"), "through the link\n");
  outputs.Commit();
  EXPECT_TRUE(fs::is_symlink(Path("link.json")));
  EXPECT_EQ(fs::read_symlink(Path("link.json")).string(), target);
  EXPECT_EQ(Read(target), "through the link\n");
}

TEST_F(OutputFilesTest, DanglingSymbolicLinkIsRefused) {
  fs::create_symlink(Path("nowhere.json"), Path("dangling.json"));
  OutputFiles outputs(stdout_);
  const std::string why = InputErrorOf([&] { outputs.Add(Path("dangling.json"), "--json"); });
  EXPECT_NE(why.find("which does not exist"), std::string::npos) << why;
  EXPECT_FALSE(fs::exists(Path("nowhere.json")));
}

TEST_F(OutputFilesTest, FifoIsWrittenThroughAndStaysAFifo) {
  const std::string fifo = Path("pipe.csv");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = testing::ReadFifo(fifo); });
  OutputFiles outputs(stdout_);
  outputs.Add(fifo, "--csv");
  EXPECT_EQ(outputs.TargetOf(fifo), OutputTarget::kWriteThrough);
  outputs.Stage(fifo, "a,b\n1,2\n");
  outputs.Commit();
  reader.join();
  EXPECT_EQ(received, "a,b\n1,2\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST_F(OutputFilesTest, DevNullStaysADeviceAndTakesAnyNumberOfOutputs) {
  OutputFiles outputs(stdout_);
  outputs.Add("/dev/null", "--json");
  outputs.Add("/dev/null", "--csv");
  outputs.Stage("/dev/null", "discarded");
  outputs.Stage("/dev/null", "also discarded");
  EXPECT_THROW(outputs.Stage("/dev/null", "a third time"), std::logic_error);
  outputs.Commit();
  struct stat st;
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST_F(OutputFilesTest, DashGoesToTheStandardOutputStreamAndOnlyOnce) {
  OutputFiles outputs(stdout_);
  outputs.Add("-", "--json");
  EXPECT_TRUE(outputs.WritesToStandardOutput());
  EXPECT_EQ(outputs.TargetOf("-"), OutputTarget::kStandardOutput);
  const std::string why = InputErrorOf([&] { outputs.Add("-", "--csv"); });
  EXPECT_NE(why.find("both go to standard output"), std::string::npos) << why;
  outputs.Stage("-", "{\"a\": 1}\n");
  outputs.Commit();
  EXPECT_EQ(stdout_.str(), "{\"a\": 1}\n");
}

TEST_F(OutputFilesTest, FullDeviceFailsAndNoRegularOutputChanges) {
  const std::string existing = Write("existing.json", "previous");
  OutputFiles outputs(stdout_);
  outputs.Add(existing, "--json");
  outputs.Add(Path("new.csv"), "--csv");
  outputs.Add("/dev/full", "--report");
  outputs.Stage(existing, "replacement");
  outputs.Stage(Path("new.csv"), "x\n");
  outputs.Stage("/dev/full", "<html>");
  const std::string why = InputErrorOf([&] { outputs.Commit(); });
  EXPECT_NE(why.find("--report /dev/full: cannot write: No space left on device"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("no output was written"), std::string::npos) << why;
  EXPECT_EQ(Read(existing), "previous");
  EXPECT_FALSE(fs::exists(Path("new.csv")));
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputFilesTest, BadPathsAreRefusedWhenAdded) {
  fs::create_directories(Path("sub"));
  Write("file", "x");
  struct Case {
    std::string path;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"", "--json: the path is empty"},
      {Path("sub"), "is a directory"},
      {Path("sub") + "/", "names a directory"},
      {Path("nodir/out.json"), "the directory '" + Path("nodir") + "' does not exist"},
      {Path("file/out.json"), "is not a directory"},
      {Path(std::string(256, 'n')), "the file name is 256 bytes long; the limit is 255"},
      {Path(std::string(200, 'd') + "/" + std::string(200, 'd') + "/" +
            [] {
              std::string deep;
              for (int i = 0; i < 20; ++i) deep += std::string(200, 'e') + "/";
              return deep;
            }() +
            "x"),
       "(PATH_MAX)"},
  };
  for (const Case& c : cases) {
    OutputFiles outputs(stdout_);
    const std::string why = InputErrorOf([&] { outputs.Add(c.path, "--json"); });
    EXPECT_NE(why.find(c.message), std::string::npos) << c.path << ": " << why;
    EXPECT_TRUE(outputs.empty());
  }
}

TEST_F(OutputFilesTest, LongestValidNameWorks) {
  const std::string path = Path(std::string(NAME_MAX, 'n'));
  OutputFiles outputs(stdout_);
  outputs.Add(path, "--json");
  outputs.Stage(path, "255 bytes\n");
  outputs.Commit();
  EXPECT_EQ(Read(path), "255 bytes\n");
}

TEST_F(OutputFilesTest, BlockDeviceIsRefused) {
  std::string device;
  for (const auto& e : fs::directory_iterator("/dev")) {
    if (e.is_block_file()) {
      device = e.path().string();
      break;
    }
  }
  if (device.empty()) GTEST_SKIP() << "no block device under /dev";
  OutputFiles outputs(stdout_);
  EXPECT_NE(InputErrorOf([&] { outputs.Add(device, "--json"); }).find("is a block device"),
            std::string::npos);
}

TEST_F(OutputFilesTest, TheSameFileTwiceIsRefusedHoweverItIsSpelled) {
  const std::string a = Write("a.json", "");
  ASSERT_EQ(::link(a.c_str(), Path("hard.json").c_str()), 0);
  fs::create_symlink(a, Path("soft.json"));
  for (const std::string& other :
       {a, (dir_ / "." / "a.json").string(), Path("hard.json"), Path("soft.json")}) {
    OutputFiles outputs(stdout_);
    outputs.Add(a, "--json");
    const std::string why = InputErrorOf([&] { outputs.Add(other, "--csv"); });
    EXPECT_NE(why.find("the same file as --json"), std::string::npos) << other << ": " << why;
  }
  // Two names that do not exist yet, one of them through "..".
  OutputFiles outputs(stdout_);
  outputs.Add(Path("new.json"), "--json");
  EXPECT_NE(InputErrorOf([&] {
              outputs.Add((dir_ / ".." / dir_.filename() / "new.json").string(), "--csv");
            }).find("the same file"),
            std::string::npos);
}

TEST_F(OutputFilesTest, AnInputOfTheRunIsNeverAnOutput) {
  const std::string model = Write("model.toml", "[states]\nx = 0\n");
  RecordInputFile(model);
  ASSERT_EQ(::link(model.c_str(), Path("alias.toml").c_str()), 0);
  for (const std::string& path :
       {model, (dir_ / "." / "model.toml").string(), Path("alias.toml")}) {
    OutputFiles outputs(stdout_);
    const std::string why = InputErrorOf([&] { outputs.Add(path, "--json"); });
    EXPECT_NE(why.find("is an input of this run"), std::string::npos) << path << ": " << why;
  }
  // Recorded after the output was added (read while computing): Commit
  // checks again, and nothing is written.
  static int repeat = 0;  // the registry lives as long as the process: a fresh name each time
  const std::string later = Write("later" + std::to_string(repeat++) + ".csv", "t,x\n");
  OutputFiles outputs(stdout_);
  outputs.Add(later, "--csv");
  RecordInputFile(later);
  outputs.Stage(later, "replaced");
  EXPECT_NE(InputErrorOf([&] { outputs.Commit(); }).find("is an input"), std::string::npos);
  EXPECT_EQ(Read(later), "t,x\n");
  EXPECT_EQ(Read(model), "[states]\nx = 0\n");
}

TEST_F(OutputFilesTest, MissingDirectoriesAreCreatedOnlyByACommitThatSucceeds) {
  const std::string deep = Path("made/deeper/law.txt");
  {
    OutputFiles outputs(stdout_);
    outputs.Add(deep, "--out", true);
    outputs.Add("/dev/full", "--json");
    EXPECT_FALSE(fs::exists(Path("made")));  // validated, not created
    outputs.Stage(deep, "law");
    outputs.Stage("/dev/full", "{}");
    EXPECT_NE(InputErrorOf([&] { outputs.Commit(); }), "");
    EXPECT_FALSE(fs::exists(Path("made")));  // removed again
  }
  OutputFiles outputs(stdout_);
  outputs.Add(deep, "--out", true);
  outputs.Stage(deep, "law");
  outputs.Commit();
  EXPECT_EQ(Read(deep), "law");
}

TEST_F(OutputFilesTest, CommitValidatesAgainWhatChangedMeanwhile) {
  const std::string a = Path("a.json"), b = Path("b.json");
  OutputFiles outputs(stdout_);
  outputs.Add(a, "--json");
  outputs.Add(b, "--csv");
  fs::create_directories(b);  // appeared while the run computed
  outputs.Stage(a, "a");
  outputs.Stage(b, "b");
  EXPECT_NE(InputErrorOf([&] { outputs.Commit(); }).find("--csv " + b + ": is a directory"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(a));
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputFilesTest, EveryOutputMustBeStagedAndCommittedOnce) {
  OutputFiles outputs(stdout_);
  outputs.Add(Path("a.json"), "--json");
  EXPECT_THROW(outputs.Stage(Path("other.json"), "x"), std::logic_error);
  EXPECT_THROW(outputs.Commit(), std::logic_error);
  EXPECT_FALSE(fs::exists(Path("a.json")));
  OutputFiles twice(stdout_);
  twice.Add(Path("b.json"), "--json");
  twice.Stage(Path("b.json"), "b");
  twice.Commit();
  EXPECT_THROW(twice.Commit(), std::logic_error);
}

// A temporary of a process that no longer exists is removed by the next
// commit into its directory; one of a live process is left alone.
TEST_F(OutputFilesTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const std::string dead = Write(".bifctl-tmp." + std::to_string(child) + ".0", "stale");
  const std::string alive = Write(".bifctl-tmp." + std::to_string(::getppid()) + ".0", "live");
  OutputFiles outputs(stdout_);
  outputs.Add(Path("out.json"), "--json");
  outputs.Stage(Path("out.json"), "{}");
  outputs.Commit();
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive));
}

TEST_F(OutputFilesTest, StaleTemporaryOfAnotherUserIsLeftAlone) {
  if (::geteuid() != 0) GTEST_SKIP() << "not root: cannot make a file of another user";
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);
  const std::string theirs = Write(".bifctl-tmp." + std::to_string(child) + ".0", "theirs");
  ASSERT_EQ(::chown(theirs.c_str(), 65534, 65534), 0);
  OutputFiles outputs(stdout_);
  outputs.Add(Path("out.json"), "--json");
  outputs.Stage(Path("out.json"), "{}");
  outputs.Commit();
  EXPECT_TRUE(fs::exists(theirs));
}

TEST_F(OutputFilesTest, SocketIsRefused) {
  const std::string path = Path("socket");
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address = {};
  address.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof address.sun_path);
  std::strcpy(address.sun_path, path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  OutputFiles outputs(stdout_);
  EXPECT_NE(InputErrorOf([&] { outputs.Add(path, "--json"); }).find("is a socket"),
            std::string::npos);
  ::close(fd);
}

// As root every permission check passes except on a read-only file system
// (a tmpfs mounted read-only here); as another user, a directory without
// write permission.
TEST_F(OutputFilesTest, UnwritableDirectoryOrFileIsRefused) {
  const std::string locked = Path("locked");
  fs::create_directories(locked);
  std::ofstream(locked + "/old.json") << "old";
  bool mounted = false;
  if (::geteuid() == 0) {
    if (::mount("tmpfs", locked.c_str(), "tmpfs", 0, "size=64k") != 0)
      GTEST_SKIP() << "root, and cannot mount a tmpfs to make read-only: " << std::strerror(errno);
    mounted = true;
    std::ofstream(locked + "/old.json") << "old";
    ASSERT_EQ(::mount("tmpfs", locked.c_str(), nullptr, MS_REMOUNT | MS_RDONLY, "size=64k"), 0)
        << std::strerror(errno);
  } else {
    ASSERT_EQ(::chmod(locked.c_str(), 0555), 0);
  }
  OutputFiles outputs(stdout_);
  const std::string new_file = InputErrorOf([&] { outputs.Add(locked + "/new.json", "--json"); });
  const std::string old_file = InputErrorOf([&] { outputs.Add(locked + "/old.json", "--csv"); });
  EXPECT_NE(new_file.find("cannot create a file in '" + locked + "'"), std::string::npos)
      << new_file;
  EXPECT_NE(old_file.find("cannot replace it"), std::string::npos) << old_file;
  if (mounted) {
    ::umount(locked.c_str());
  } else {
    ::chmod(locked.c_str(), 0755);
  }
}

// Streams written before a failure cannot be taken back; the message says
// which, and no regular output changes.
TEST_F(OutputFilesTest, FailureAfterAStreamNamesTheStreamAlreadyWritten) {
  const std::string existing = Write("existing.csv", "previous");
  OutputFiles outputs(stdout_);
  outputs.Add(existing, "--csv");
  outputs.Add("-", "--json");
  outputs.Add("/dev/full", "--report");
  outputs.Stage(existing, "replacement");
  outputs.Stage("-", "{}\n");
  outputs.Stage("/dev/full", "<html>");
  const std::string why = InputErrorOf([&] { outputs.Commit(); });
  EXPECT_NE(why.find("no regular output file was changed (already written through: --json -)"),
            std::string::npos)
      << why;
  EXPECT_EQ(stdout_.str(), "{}\n");
  EXPECT_EQ(Read(existing), "previous");
  EXPECT_EQ(Temporaries(), 0);
}

TEST(OutputTargetTest, ToString) {
  EXPECT_EQ(ToString(OutputTarget::kReplace), "replace");
  EXPECT_EQ(ToString(OutputTarget::kWriteThrough), "write-through");
  EXPECT_EQ(ToString(OutputTarget::kStandardOutput), "standard-output");
}

}  // namespace
}  // namespace bifctl
