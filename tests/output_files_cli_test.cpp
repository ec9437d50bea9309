// Output files as the `bifctl` executable writes them: devices, FIFOs,
// symbolic links and standard output written through, regular files
// replaced atomically, bad output paths refused before anything runs, all
// outputs of a run or none, and faults (signals, a full disk, concurrent
// runs) at controlled moments.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace bifctl {
namespace {

namespace fs = std::filesystem;

// The main job's branch: 20 kB of JSON, 3 kB of CSV, in about 25 ms.
const std::vector<std::string> kBranch = {"continue", "hp115", "--param", "alpha",
                                          "--from",   "0.05",  "--to",    "0.6"};

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

struct ChildOptions {
  std::string stdout_path;  // "" : a pipe the parent reads
  std::string stderr_path;  // required
  mode_t umask = 022;
  rlim_t file_size_limit = RLIM_INFINITY;
};

// bifctl started directly (no shell), with the termination signals at their
// default disposition whatever the test runner set.
pid_t Spawn(const std::vector<std::string>& args, const ChildOptions& options, int* stdout_pipe) {
  std::vector<std::string> storage = args;
  storage.insert(storage.begin(), BIFCTL_BINARY);
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2] = {-1, -1};
  if (options.stdout_path.empty() && ::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = options.stdout_path.empty()
                        ? fds[1]
                        : ::open(options.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(options.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || in < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (fds[0] >= 0) ::close(fds[0]);
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGHUP}) ::signal(s, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::umask(options.umask);
    const rlimit no_core{0, 0};  // SIGQUIT must not leave core files
    ::setrlimit(RLIMIT_CORE, &no_core);
    if (options.file_size_limit != RLIM_INFINITY) {
      const rlimit limit{options.file_size_limit, options.file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (fds[1] >= 0) ::close(fds[1]);
  *stdout_pipe = fds[0];
  return pid;
}

struct Outcome {
  int status = 0;  // as waitpid gives it
  std::string out, err;
  int exit_code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
};

class OutputFilesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("bifctl_outputs_cli_" + std::to_string(::getpid()) + "_" +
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

  Outcome Run(const std::vector<std::string>& args, ChildOptions options = {}) const {
    options.stderr_path = Path("stderr.txt");
    int pipe = -1;
    const pid_t pid = Spawn(args, options, &pipe);
    Outcome o;
    if (pid < 0) return o;
    if (pipe >= 0) {
      char buffer[65536];
      for (ssize_t n; (n = ::read(pipe, buffer, sizeof buffer)) > 0;) o.out.append(buffer, n);
      ::close(pipe);
    }
    ::waitpid(pid, &o.status, 0);
    if (!options.stdout_path.empty()) o.out = Read(options.stdout_path);
    o.err = Read(Path("stderr.txt"));
    fs::remove(Path("stderr.txt"));
    return o;
  }

  // Names in `dir` (default: the test's) that are bifctl temporaries.
  int Temporaries(const fs::path& dir = {}) const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir.empty() ? dir_ : dir))
      n += e.path().filename().string().rfind(".bifctl-tmp.", 0) == 0;
    return n;
  }
  // Waits up to 10 s for a temporary to appear in the test's directory.
  bool WaitForTemporary() const {
    for (int i = 0; i < 1000; ++i) {
      if (Temporaries() > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  fs::path dir_;
};

bool IsJson(const std::string& text) { return nlohmann::json::accept(text); }

TEST_F(OutputFilesCli, DevStdoutStaysASymlinkAndTheJsonArrivesOnStdout) {
  if (::geteuid() != 0)
    GTEST_SKIP() << "not root: /dev/stdout could not be replaced by this user anyway";
  const Outcome r = Run(With(kBranch, {"--json", "/dev/stdout"}));
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(IsJson(r.out)) << r.out.substr(0, 200);
  EXPECT_NE(r.err.find("Special points"), std::string::npos) << r.err;  // the summary
  struct stat st;
  ASSERT_EQ(::lstat("/dev/stdout", &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
}

TEST_F(OutputFilesCli, ProcSelfFdOneAndTheRedirectedFileAreStdoutNeitherTruncated) {
  // stdout redirected to a file that already holds text: the JSON is
  // written at stdout's position, nothing truncated or replaced.
  const std::string file = Path("stdout.txt");
  std::ofstream(file) << "";
  struct stat before;
  ASSERT_EQ(::stat(file.c_str(), &before), 0);
  ChildOptions to_file;
  to_file.stdout_path = file;
  Outcome r = Run({"info", "hp115", "--json", file}, to_file);
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(IsJson(r.out)) << r.out.substr(0, 200);
  EXPECT_NE(r.err.find("Model hp115"), std::string::npos) << r.err;
  struct stat after;
  ASSERT_EQ(::stat(file.c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);
  r = Run({"info", "hp115", "--json", "/proc/self/fd/1"});
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(IsJson(r.out));
}

TEST_F(OutputFilesCli, DashWritesValidJsonOnStdoutAndTheSummaryOnStderr) {
  const Outcome r = Run(With(kBranch, {"--json", "-", "--csv", Path("o.csv")}));
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["branches"][0]["normal_forms"][0]["mu_c"].get<double>(), 0.2753014971813611, 1e-12);
  EXPECT_NE(r.err.find("HB1   alpha = 0.275301497181"), std::string::npos) << r.err;
  EXPECT_EQ(Read(Path("o.csv")).rfind("index,type,alpha", 0), 0u);
  // Only one output on stdout, however it is named.
  const Outcome two = Run(With(kBranch, {"--json", "-", "--csv", "/dev/stdout"}));
  EXPECT_EQ(two.exit_code(), 2);
  EXPECT_NE(two.err.find("both go to standard output"), std::string::npos) << two.err;
  EXPECT_EQ(two.out, "");
}

TEST_F(OutputFilesCli, DevNullStaysACharacterDevice) {
  const Outcome r = Run(With(kBranch, {"--json", "/dev/null", "--csv", "/dev/null"}));
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_NE(r.out.find("HB1   alpha = 0.275301497181"),
            std::string::npos);  // not stdout: summary stays
  struct stat st;
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
}

TEST_F(OutputFilesCli, DevFullExitsTwoAndWritesNoOtherOutput) {
  const Outcome r = Run(With(kBranch, {"--csv", Path("o.csv"), "--json", "/dev/full"}));
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.err.find("--json /dev/full: cannot write: No space left on device; no output was "
                       "written"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("o.csv")));
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(OutputFilesCli, FifoIsWrittenThroughToItsReaderAndStaysAFifo) {
  const std::string fifo = Path("pipe.json");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = testing::ReadFifo(fifo); });
  const Outcome r = Run(With(kBranch, {"--json", fifo}));
  reader.join();
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(IsJson(received)) << received.substr(0, 200);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

TEST_F(OutputFilesCli, SymlinkStaysASymlinkAndItsTargetGetsTheContent) {
  const std::string target = Write("target.csv", "old");
  fs::create_symlink(target, Path("link.csv"));
  const Outcome r = Run(With(kBranch, {"--csv", Path("link.csv")}));
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(Path("link.csv")));
  EXPECT_EQ(Read(target).rfind("index,type,alpha", 0), 0u);
}

TEST_F(OutputFilesCli, TheModelFileAsAnOutputIsBadInputAndStaysUnchanged) {
  const std::string model = Path("m.toml");
  fs::copy_file(testing::SourcePath("models/hp115.toml"), model);
  const std::string text = Read(model);
  for (const std::string& spelled : {model, (dir_ / "." / "m.toml").string()}) {
    const Outcome r = Run({"continue", model, "--param", "alpha", "--from", "0.05", "--to", "0.6",
                           "--json", Path("o.json"), "--csv", spelled});
    EXPECT_EQ(r.exit_code(), 2) << r.err;
    EXPECT_NE(r.err.find("is an input of this run"), std::string::npos) << r.err;
    EXPECT_EQ(Read(model), text);
    EXPECT_FALSE(fs::exists(Path("o.json")));
  }
}

TEST_F(OutputFilesCli, OneFileForTwoOutputsIsBadInput) {
  const Outcome r = Run(With(kBranch, {"--json", Path("x"), "--csv", Path("x")}));
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.err.find("the same file as --json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("x")));
}

TEST_F(OutputFilesCli, EmptyPathIsBadInput) {
  for (const char* option : {"--json", "--csv", "--report"}) {
    const Outcome r = Run(With(kBranch, {option, ""}));
    EXPECT_EQ(r.exit_code(), 2) << option;
    EXPECT_NE(r.err.find(std::string(option) + ": the path is empty"), std::string::npos) << r.err;
  }
}

TEST_F(OutputFilesCli, NewFileFollowsTheUmaskAndAnExistingFileKeepsItsMode) {
  ChildOptions strict;
  strict.umask = 077;
  Outcome r = Run(With(kBranch, {"--json", Path("new.json")}), strict);
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  struct stat st;
  ASSERT_EQ(::stat(Path("new.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  const std::string existing = Write("existing.json", "old");
  ASSERT_EQ(::chmod(existing.c_str(), 0600), 0);
  r = Run(With(kBranch, {"--json", existing}));  // umask 022
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  ASSERT_EQ(::stat(existing.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_TRUE(IsJson(Read(existing)));
}

TEST_F(OutputFilesCli, A255ByteFileNameWorks) {
  const std::string name(NAME_MAX, 'n');
  const Outcome r = Run(With(kBranch, {"--json", Path(name)}));
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  EXPECT_TRUE(IsJson(Read(Path(name))));
  const Outcome longer = Run(With(kBranch, {"--json", Path(name + "x")}));
  EXPECT_EQ(longer.exit_code(), 2);
  EXPECT_NE(longer.err.find("the file name is 256 bytes long; the limit is 255 (NAME_MAX)"),
            std::string::npos)
      << longer.err;
}

TEST_F(OutputFilesCli, AMissingDirectoryFailsFastAndWritesNothing) {
  const Outcome r = Run(With(kBranch, {"--json", Path("o.json"), "--csv", Path("nodir/o.csv")}));
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.err.find("--csv " + Path("nodir/o.csv") + ": the directory '" + Path("nodir") +
                       "' does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("o.json")));
  EXPECT_EQ(r.out, "");  // refused before computing: no summary
}

TEST_F(OutputFilesCli, DesignOutWithOneNameTakenWritesNoneOfTheSix) {
  const std::string out = Path("design");
  fs::create_directories(out + "/law.c");  // a directory where law.c goes
  const Outcome r =
      Run({"design", "hp115", "--param", "alpha", "--near", "0.275", "--input", "dCn", "--measure",
           "beta", "--terms", "cubic", "--target-beta2", "-10.22", "--out", out});
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.err.find("--out " + out + "/law.c: is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  for (const char* name : {"closed_loop.toml", "law.txt", "law.tex", "law.json", "design.json"})
    EXPECT_FALSE(fs::exists(out + "/" + name)) << name;
  // Into a directory that does not exist yet: made, with all six.
  const std::string fresh = Path("new/design");
  const Outcome ok =
      Run({"design", "hp115", "--param", "alpha", "--near", "0.275", "--input", "dCn", "--measure",
           "beta", "--terms", "cubic", "--target-beta2", "-10.22", "--out", fresh});
  ASSERT_EQ(ok.exit_code(), 0) << ok.err;
  for (const char* name :
       {"closed_loop.toml", "law.txt", "law.tex", "law.c", "law.json", "design.json"})
    EXPECT_TRUE(fs::is_regular_file(fresh + "/" + name)) << name;
}

// A file-size limit (RLIMIT_FSIZE, set in the child) makes the report's
// temporary fail with EFBIG, as a full disk fails with ENOSPC: no output,
// no temporary.
TEST_F(OutputFilesCli, FileSizeLimitOnTheReportLeavesNoOutputAndNoTemporary) {
  ChildOptions limited;
  limited.file_size_limit = 100000;  // the JSON fits, the 2 MB report does not
  const Outcome r = Run(
      With(kBranch, {"--json", Path("o.json"), "--report", Path("r.html"), "--csv", Path("o.csv")}),
      limited);
  EXPECT_EQ(r.exit_code(), 2) << r.err;
  EXPECT_NE(r.err.find("--report " + Path("r.html") + ": cannot write: File too large"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(Path("o.json")));
  EXPECT_FALSE(fs::exists(Path("o.csv")));
  EXPECT_FALSE(fs::exists(Path("r.html")));
  EXPECT_EQ(Temporaries(), 0);
}

// ENOSPC itself, on a 256 kB tmpfs the test mounts (root only).
TEST_F(OutputFilesCli, FullDiskOnTheReportLeavesNoOutputAndNoTemporary) {
  const std::string small = Path("small");
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=256k") != 0) {
    GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno)
                 << "); FileSizeLimitOnTheReportLeavesNoOutputAndNoTemporary covers the path";
  }
  const std::string existing = small + "/o.json";
  std::ofstream(existing) << "previous";
  const Outcome r = Run(With(kBranch, {"--json", existing, "--report", small + "/r.html"}));
  EXPECT_EQ(r.exit_code(), 2) << r.err;
  EXPECT_NE(r.err.find("cannot write: No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(Read(existing), "previous");
  EXPECT_FALSE(fs::exists(small + "/r.html"));
  EXPECT_EQ(Temporaries(small), 0);
  ::umount(small.c_str());
}

// A run that ends with exit code 1 and a partial result writes all of its
// outputs: an ensemble with one failing run.
TEST_F(OutputFilesCli, PartialResultWithExitOneWritesEveryOutput) {
  const std::string model =
      Write("nan.toml", "[states]\nx = 1\ny = 0\n[equations]\nx = \"-1\"\ny = \"sqrt(x)\"\n");
  const std::string runs = Write("runs.csv", "x\n5\n1\n");
  const Outcome r = Run({"simulate", model, "--t", "3", "--ensemble", runs, "--json",
                         Path("o.json"), "--csv", Path("o.csv")});
  EXPECT_EQ(r.exit_code(), 1) << r.err;
  EXPECT_NE(r.err.find("1 of 2 runs failed"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(Read(Path("o.json")));
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_NE(j["runs"][1]["termination"], j["runs"][0]["termination"]);
  EXPECT_NE(Read(Path("o.csv")).find("\n1,1,"), std::string::npos);
}

// A branch that stops early (the corrector fails where sqrt(mu) ends at
// mu = 0): exit code 1, and every output written with the points computed.
TEST_F(OutputFilesCli, BranchStoppedEarlyExitsOneAndWritesEveryOutput) {
  const std::string model = Write(
      "sqrt.toml", "[states]\nx = 1\n[parameters]\nmu = 1\n[equations]\nx = \"x - sqrt(mu)\"\n");
  const Outcome r = Run({"continue", model, "--param", "mu", "--from", "1", "--to", "-1", "--json",
                         Path("o.json"), "--csv", Path("o.csv"), "--report", Path("r.html")});
  EXPECT_EQ(r.exit_code(), 1) << r.err;
  EXPECT_NE(r.err.find("the branch stopped early"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(Read(Path("o.json")));
  EXPECT_EQ(j["branches"][0]["termination"], "step_too_small");
  EXPECT_EQ(Read(Path("o.csv")).rfind("index,type,mu,x", 0), 0u);
  EXPECT_TRUE(fs::is_regular_file(Path("r.html")));
}

// No result (Newton does not converge): nothing written, the existing
// output left as it was.
TEST_F(OutputFilesCli, FailureWithoutAResultLeavesTheOutputsAsTheyWere) {
  const std::string model =
      Write("noroot.toml", "[states]\nx = 0.5\n[equations]\nx = \"x^2 + 1\"\n");
  const std::string existing = Write("o.json", "previous");
  const Outcome r = Run({"equilibrium", model, "--json", existing});
  EXPECT_EQ(r.exit_code(), 1) << r.err;
  EXPECT_EQ(Read(existing), "previous");
  EXPECT_EQ(Temporaries(), 0);
}

// Files read after the outputs are registered are recorded up front (or
// when read, before the outputs are): none of them can be an output.
TEST_F(OutputFilesCli, EveryInputFileOfTheRunIsRefusedAsAnOutput) {
  const std::string orbit = Write("orbit.csv", "t,beta,p,r,phi\n");
  const std::string runs = Write("runs.csv", "alpha\n0.2\n");
  const std::string gust = Write("gust.csv", "t,dCn\n0,0\n1,0.001\n");
  const std::vector<std::vector<std::string>> cases = {
      {"cycles", "hp115", "--param", "alpha", "--to", "0.5", "--orbit", orbit, "--csv", orbit},
      {"simulate", "hp115", "--t", "1", "--ensemble", runs, "--json", runs},
      {"simulate", "hp115", "--t", "1", "--input", "dCn=csv:" + gust, "--csv", gust},
  };
  const std::vector<std::string> originals = {Read(orbit), Read(runs), Read(gust)};
  for (const auto& args : cases) {
    const Outcome r = Run(args);
    EXPECT_EQ(r.exit_code(), 2) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("is an input of this run"), std::string::npos) << r.err;
  }
  EXPECT_EQ(Read(orbit), originals[0]);
  EXPECT_EQ(Read(runs), originals[1]);
  EXPECT_EQ(Read(gust), originals[2]);
}

// Output options a run could not fill are refused before it computes,
// instead of being ignored.
TEST_F(OutputFilesCli, OutputsARunCannotWriteAreRefused) {
  const std::string model = Write("pitchfork.toml",
                                  "[states]\nx = 0.0\n[parameters]\nmu = 0.0\n[inputs]\nu = 0\n"
                                  "[equations]\nx = \"mu*x - x^3 + u\"\n");
  const std::string runs = Write("runs.csv", "alpha\n0.2\n");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {With(kBranch, {"--cycles-csv", Path("out")}), "--cycles-csv needs --cycles"},
      {{"hopf", "hp115", "--param", "alpha", "--at", "0.275", "--report", Path("out")},
       "--report needs a branch"},
      {{"simulate", "hp115", "--t", "1", "--ensemble", runs, "--events-csv", Path("out")},
       "--events-csv is for one run"},
      {{"design", "hp115", "--param", "alpha", "--near", "0.275", "--input", "dCn", "--measure",
        "beta", "--terms", "cubic", "--target-beta2", "-10.22", "--out", "-"},
       "--out names a directory"},
  };
  for (const Case& c : cases) {
    const Outcome r = Run(c.args);
    EXPECT_EQ(r.exit_code(), 2) << c.args[0] << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(Path("out")));
  }
  // A branch-point design writes its JSON (it was silently dropped).
  const Outcome r =
      Run({"design", model, "--param", "mu", "--point", "BP1", "--input", "u", "--measure", "x",
           "--terms", "cubic", "--target-beta2", "-4", "--json", Path("bp.json")});
  ASSERT_EQ(r.exit_code(), 0) << r.err;
  const auto j = nlohmann::json::parse(Read(Path("bp.json")));
  EXPECT_EQ(j["branch_point"]["kind"], "pitchfork");
  EXPECT_NEAR(j["branch_point"]["open_loop"].get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(j["branch_point"]["gains"]["K_u_x3"].get<double>(), -1.0, 1e-12);  // 2 K = -2
  EXPECT_NEAR(j["branch_point"]["closed_loop"].get<double>(), -4.0, 1e-12);
  // Verified on its closed-loop model file, analysed from scratch.
  EXPECT_TRUE(j["verification"]["passed"].get<bool>());
  EXPECT_TRUE(j["verification"]["point_kept"].get<bool>());
  EXPECT_NEAR(j["verification"]["closed_loop_from_file"].get<double>(), -4.0, 1e-10);

  // And --out writes its six files, like a Hopf design; the closed loop is
  // a model file other commands analyse (the pitchfork stays at mu = 0).
  const Outcome out =
      Run({"design", model, "--param", "mu", "--point", "BP1", "--input", "u", "--measure", "x",
           "--terms", "cubic", "--target-beta2", "-4", "--out", Path("bp")});
  ASSERT_EQ(out.exit_code(), 0) << out.err;
  for (const char* f :
       {"closed_loop.toml", "law.txt", "law.tex", "law.c", "law.json", "design.json"})
    EXPECT_TRUE(fs::exists(Path("bp") + "/" + f)) << f;
  EXPECT_EQ(Read(Path("bp") + "/law.txt"), "u = -1*x^3\n");
  const auto law = nlohmann::json::parse(Read(Path("bp") + "/law.json"));
  EXPECT_NEAR(law["beta2_closed_loop"].get<double>(), -4.0, 1e-10);
  EXPECT_EQ(law["operating_point"]["point"], "pitchfork point");
  const Outcome again = Run({"continue", Path("bp") + "/closed_loop.toml", "--param", "mu",
                             "--from", "-0.5", "--to", "0.5", "--json", Path("again.json")});
  ASSERT_EQ(again.exit_code(), 0) << again.err;
  const auto branch = nlohmann::json::parse(Read(Path("again.json")))["branches"][0];
  ASSERT_EQ(branch["normal_forms"].size(), 1u);
  EXPECT_NEAR(branch["normal_forms"][0]["mu_c"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(branch["normal_forms"][0]["beta2"].get<double>(), -4.0, 1e-9);
}

// The run blocks opening a FIFO that has no reader: every regular output's
// temporary is complete, nothing is renamed yet. A signal then must leave
// no temporary and no output.
class SignalDuringCommit : public OutputFilesCli, public ::testing::WithParamInterface<int> {};

TEST_P(SignalDuringCommit, RemovesTheTemporariesAndEndsByTheSignal) {
  const int signal = GetParam();
  ASSERT_EQ(::mkfifo(Path("pipe.csv").c_str(), 0600), 0);
  ChildOptions options;
  options.stdout_path = Path("stdout.txt");
  options.stderr_path = Path("stderr.txt");
  int pipe = -1;
  const pid_t pid =
      Spawn(With(kBranch, {"--json", Path("o.json"), "--csv", Path("pipe.csv")}), options, &pipe);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForTemporary()) << "the run never reached its commit";
  ASSERT_EQ(::kill(pid, signal), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << status;
  EXPECT_EQ(WTERMSIG(status), signal);
  EXPECT_EQ(Temporaries(), 0);
  EXPECT_FALSE(fs::exists(Path("o.json")));
  EXPECT_TRUE(fs::is_fifo(Path("pipe.csv")));
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalDuringCommit,
                         ::testing::Values(SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(sigabbrev_np(info.param));
                         });

TEST_F(OutputFilesCli, TemporaryLeftBySigkillIsRemovedByTheNextRun) {
  ASSERT_EQ(::mkfifo(Path("pipe.csv").c_str(), 0600), 0);
  ChildOptions options;
  options.stdout_path = Path("stdout.txt");
  options.stderr_path = Path("stderr.txt");
  int pipe = -1;
  const pid_t pid =
      Spawn(With(kBranch, {"--json", Path("o.json"), "--csv", Path("pipe.csv")}), options, &pipe);
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForTemporary());
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(Temporaries(), 1);  // nothing can clean up after SIGKILL
  EXPECT_FALSE(fs::exists(Path("o.json")));
  const Outcome next = Run({"info", "hp115", "--json", Path("info.json")});
  ASSERT_EQ(next.exit_code(), 0) << next.err;
  EXPECT_EQ(Temporaries(), 0);
  EXPECT_TRUE(IsJson(Read(Path("info.json"))));
}

// Two runs with different results writing the same two files at once: the
// JSON and the CSV always come from the same run.
TEST_F(OutputFilesCli, ConcurrentRunsNeverMixTheirOutputs) {
  const std::vector<std::string> a = With(kBranch, {}),
                                 b = {"continue", "hp115", "--param", "alpha",
                                      "--from",   "0.05",  "--to",    "0.5"};
  ASSERT_EQ(Run(With(a, {"--json", Path("a.json"), "--csv", Path("a.csv")})).exit_code(), 0);
  ASSERT_EQ(Run(With(b, {"--json", Path("b.json"), "--csv", Path("b.csv")})).exit_code(), 0);
  const std::string a_json = Read(Path("a.json")), a_csv = Read(Path("a.csv"));
  const std::string b_json = Read(Path("b.json")), b_csv = Read(Path("b.csv"));
  ASSERT_NE(a_json, b_json);
  ASSERT_NE(a_csv, b_csv);
  const std::vector<std::string> outputs = {"--json", Path("o.json"), "--csv", Path("o.csv")};
  int from_a = 0, from_b = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ChildOptions first, second;
    first.stdout_path = "/dev/null";
    first.stderr_path = Path("a.err");
    second.stdout_path = "/dev/null";
    second.stderr_path = Path("b.err");
    int pipe = -1;
    const pid_t pa = Spawn(With(a, outputs), first, &pipe);
    const pid_t pb = Spawn(With(b, outputs), second, &pipe);
    int sa = 0, sb = 0;
    ASSERT_EQ(::waitpid(pa, &sa, 0), pa);
    ASSERT_EQ(::waitpid(pb, &sb, 0), pb);
    ASSERT_TRUE(WIFEXITED(sa) && WEXITSTATUS(sa) == 0) << Read(Path("a.err"));
    ASSERT_TRUE(WIFEXITED(sb) && WEXITSTATUS(sb) == 0) << Read(Path("b.err"));
    const std::string json = Read(Path("o.json")), csv = Read(Path("o.csv"));
    const bool is_a = json == a_json && csv == a_csv, is_b = json == b_json && csv == b_csv;
    ASSERT_TRUE(is_a || is_b) << "trial " << trial << ": the JSON of one run, the CSV of the other";
    from_a += is_a;
    from_b += is_b;
  }
  EXPECT_EQ(from_a + from_b, 60);
  EXPECT_EQ(Temporaries(), 0);
}

}  // namespace
}  // namespace bifctl
