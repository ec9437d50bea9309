// The corpus of malformed inputs (tests/corpus/README.md): every case runs
// the bifctl executable on its inputs, copied to a fresh temporary directory
// that is also the working directory, with a 10 s timeout and a 1 GB limit
// on the address space, and must exit with the expected code (never by a
// signal or the timeout), name the expected words on the first line of
// stderr, and leave the directory as it was (the inputs unchanged, no other
// file).
//
// The cases are the directories under tests/corpus/, found when the test
// runs, and the cases below (GeneratedCases) whose inputs are too big to
// commit (deep nesting, long sums, big files): they are written into the
// temporary directory at run time and run the same way.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace bifctl {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
// Three times as long under the sanitizers, which run the same code about
// as much slower.
constexpr int kTimeoutSeconds = kSanitized ? 30 : 10;
constexpr rlim_t kAddressSpace = rlim_t{1} << 30;

// A generated case: its files (name -> contents), arguments and expectation,
// in the format of a corpus directory.
struct GeneratedCase {
  std::string name;
  std::function<std::map<std::string, std::string>()> files;
  std::vector<std::string> args;
  int exit_code;
  std::string words;
};

struct CorpusCase {
  std::string name;
  fs::path directory;          // a committed case
  const GeneratedCase* built;  // or a generated one
};
void PrintTo(const CorpusCase& c, std::ostream* out) { *out << c.name; }

std::string Repeat(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * n);
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

std::string Model(const std::string& equation, const std::string& extra = "") {
  return "[states]\nx = 0.5\n" + extra + "[equations]\nx = \"" + equation + "\"\n";
}

std::string SumModel(int terms) {
  std::string parameters = "[parameters]\n", sum;
  for (int i = 0; i < terms; ++i) {
    parameters += "a" + std::to_string(i) + " = " + std::to_string(i % 7) + "\n";
    sum += (i ? " + a" : "a") + std::to_string(i) + "*x";
  }
  return Model(sum + " - 1e6*x", parameters);
}

std::string ProductModel(int factors) {
  std::string product;
  for (int i = 0; i < factors; ++i) product += (i ? "*" : "") + std::string("1.0000001");
  return Model(product + "*(1 - x)");
}

std::string ChainModel(int length) {
  std::string definitions = "[definitions]\n";
  for (int i = 0; i < length; ++i) {
    definitions += "d" + std::to_string(i) + " = \"d" + std::to_string(i + 1) + " + 1\"\n";
  }
  definitions += "d" + std::to_string(length) + " = \"x\"\n";
  return "[states]\nx = 0.5\n" + definitions + "[equations]\nx = \"d0 - " + std::to_string(length) +
         " - 2*x\"\n";
}

// The aircraft file of tests/corpus/aircraft_valid with `variables` added.
std::string Aircraft(const std::string& variables) {
  return R"([aircraft]
units = "english"
[initial]
V = "500 ft/s"
[mass]
mass = "600 slug"
Ixx = "9000 slug*ft^2"
Iyy = "50000 slug*ft^2"
Izz = "58000 slug*ft^2"
[geometry]
S = "300 ft^2"
b = "30 ft"
cbar = "11 ft"
[environment]
atmosphere = "stevens_lewis"
gravity = "32.17 ft/s^2"
[controls]
elevator = { unit = "rad" }
[variables]
)" + variables +
         R"([aerodynamics]
CZ = [{ expression = "-4*alpha + big" }]
)";
}

std::string AircraftSum(int terms) {
  std::string sum;
  for (int i = 0; i < terms; ++i) sum += (i ? " + " : "") + std::string("0.000001*alpha");
  return Aircraft("big = \"" + sum + "\"\n");
}

const std::vector<GeneratedCase>& GeneratedCases() {
  using Files = std::map<std::string, std::string>;
  const std::vector<std::string> info = {"info", "{dir}/m.toml"};
  const std::vector<std::string> equilibrium = {"equilibrium", "{dir}/m.toml"};
  auto simulate = [](const std::string& option, const std::string& value) {
    return std::vector<std::string>{"simulate", "hp115", "--t", "1", option, value};
  };
  static const std::vector<GeneratedCase> cases = {
      // Pathological nesting: the depth limit, with the place.
      {"generated_parentheses_20000",
       [] {
         return Files{{"m.toml", Model(Repeat("(", 20000) + "x" + Repeat(")", 20000))}};
       },
       info, 2, "m.toml:4:262: nests deeper than 256 levels"},
      {"generated_unary_minus_1000000",
       [] {
         return Files{{"m.toml", Model(Repeat("-", 1000000) + "x")}};
       },
       info, 2, "m.toml:4:262: nests deeper than 256 levels"},
      {"generated_unary_plus_500000",
       [] {
         return Files{{"m.toml", Model(Repeat("+", 500000) + "x")}};
       },
       equilibrium, 0, ""},
      {"generated_sin_100000",
       [] {
         return Files{{"m.toml", Model(Repeat("sin(", 100000) + "x" + Repeat(")", 100000))}};
       },
       info, 2, "nests deeper than 256 levels"},
      {"generated_power_tower_200000",
       [] {
         std::string tower = "x";
         for (int i = 1; i < 200000; ++i) tower += "^x";
         return Files{{"m.toml", Model(tower)}};
       },
       info, 2, "m.toml:4:519: nests deeper"},
      // Long flat sums and products and long chains of definitions work.
      {"generated_sum_20000_terms",
       [] {
         return Files{{"m.toml", SumModel(20000)}};
       },
       equilibrium, 0, ""},
      {"generated_product_20000_factors",
       [] {
         return Files{{"m.toml", ProductModel(20000)}};
       },
       equilibrium, 0, ""},
      {"generated_definition_chain_5000",
       [] {
         return Files{{"m.toml", ChainModel(5000)}};
       },
       equilibrium, 0, ""},
      {"generated_definition_cycle_5000",
       [] {
         std::string text = ChainModel(5000);
         const std::string last = "d5000 = \"x\"";
         text.replace(text.find(last), last.size(), "d5000 = \"d0\"");
         return Files{{"m.toml", text}};
       },
       info, 2, "definitions form a cycle: d0 -> d1 -> more"},
      // Aircraft files.
      {"generated_aircraft_variable_30000_terms",
       [] {
         return Files{{"a.aircraft.toml", AircraftSum(30000)}};
       },
       {"info", "{dir}/a.aircraft.toml"},
       0,
       ""},
      {"generated_aircraft_variable_nested",
       [] {
         return Files{{"a.aircraft.toml", Aircraft("big = \"" + Repeat("(", 5000) + "alpha" +
                                                   Repeat(")", 5000) + "\"\n")}};
       },
       {"info", "{dir}/a.aircraft.toml"},
       2,
       "a.aircraft.toml:20:264: variables.big: nests deeper"},
      // TOML beyond toml++'s reach.
      {"generated_dotted_key_300000",
       [] {
         return Files{{"m.toml", "a" + Repeat(".a", 300000) + " = 1\n"}};
       },
       info, 2, "m.toml:1:65: dotted key has more than 32 parts"},
      {"generated_nested_arrays_100000",
       [] {
         return Files{{"m.toml", "a = " + Repeat("[", 100000) + Repeat("]", 100000) + "\n"}};
       },
       info, 2, "m.toml:1:37: nest deeper than 32 levels"},
      {"generated_nested_inline_tables_100000",
       [] {
         return Files{{"m.toml", "a = " + Repeat("{b = ", 100000) + "1" + Repeat("}", 100000)}};
       },
       info, 2, "m.toml:1:165: nest deeper than 32 levels"},
      {"generated_aircraft_dotted_key",
       [] {
         return Files{{"a.aircraft.toml", Aircraft("b" + Repeat(".c", 50000) + " = 1\n")}};
       },
       {"info", "{dir}/a.aircraft.toml"},
       2,
       "a.aircraft.toml:20:65: more than 32 parts"},
      // Sizes.
      {"generated_file_of_5_mib",
       [] {
         return Files{{"m.toml", Model("x") + "# " + std::string(5 << 20, 'c') + "\n"}};
       },
       info, 2, "m.toml: larger than 4 MiB"},
      {"generated_line_of_2_mib",
       [] {
         return Files{
             {"m.toml", Model("x") + "[outputs]\ny = \"" + std::string(2 << 20, 'y') + "\"\n"}};
       },
       info, 2, "m.toml:6:1048577: line 6 is 2097158 bytes long"},
      {"generated_expression_in_a_long_line",
       [] {
         // A 900 KB line: the message shows a window of it around the column.
         std::string sum;
         for (int i = 0; i < 150000; ++i) sum += "x + ";
         return Files{{"m.toml", Model(sum + "y")}};
       },
       info, 2, "m.toml:4:600006: unknown symbol 'y'"},
      {"generated_expression_of_1_5_mib_in_a_multiline_string",
       [] {
         std::string lines;
         for (int i = 0; i < 16; ++i) lines += std::string(100000, ' ') + "x +\n";
         return Files{
             {"m.toml", "[states]\nx = 0.5\n[equations]\nx = \"\"\"\n" + lines + "x\"\"\"\n"}};
       },
       info, 2, "m.toml:5:1: longer than the limit of 1 MiB"},
      // The same on the command line (an argument is at most 128 KiB).
      {"generated_event_parentheses_20000", [] { return Files{}; },
       simulate("--event", Repeat("(", 20000) + "beta" + Repeat(")", 20000) + " = 0"), 2,
       "--event: nests deeper than 256 levels"},
      {"generated_event_unary_minus_100000", [] { return Files{}; },
       simulate("--event", Repeat("-", 100000) + "beta = 0"), 2,
       "--event: nests deeper than 256 levels"},
      {"generated_input_sin_10000", [] { return Files{}; },
       simulate("--input", "dCn=" + Repeat("sin(", 10000) + "beta" + Repeat(")", 10000)), 2,
       "--input dCn: nests deeper than 256 levels"},
      {"generated_input_power_tower_30000", [] { return Files{}; },
       [] {
         std::string tower = "beta";
         for (int i = 1; i < 30000; ++i) tower += "^p";
         return std::vector<std::string>{"simulate", "hp115",   "--t",
                                         "1",        "--input", "dCn=" + tower};
       }(),
       2, "--input dCn: nests deeper than 256 levels"},
      {"generated_input_sum_10000_terms", [] { return Files{}; },
       [] {
         std::string sum = "dCn=0";
         for (int i = 0; i < 10000; ++i) sum += "+1e-9*beta";
         return std::vector<std::string>{"simulate", "hp115", "--t", "1", "--input", sum};
       }(),
       0, ""},
  };
  return cases;
}

std::vector<CorpusCase> FindCases() {
  std::vector<CorpusCase> cases;
  const fs::path root = fs::path(BIFCTL_SOURCE_DIR) / "tests" / "corpus";
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(root, error)) {
    if (entry.is_directory()) cases.push_back({entry.path().filename().string(), entry.path()});
  }
  std::sort(cases.begin(), cases.end(),
            [](const CorpusCase& a, const CorpusCase& b) { return a.name < b.name; });
  for (const GeneratedCase& g : GeneratedCases()) cases.push_back({g.name, {}, &g});
  return cases;
}

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Every regular file under `root`, by relative path, with its contents.
std::map<std::string, std::string> Snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(entry.path(), root).string();
    files[name] = entry.is_regular_file() ? Read(entry.path()) : std::string("<not a file>");
  }
  return files;
}

struct Outcome {
  bool timed_out = false;
  int status = 0;
  std::string out, err;
};

// Runs bifctl with `args` in `directory` under the time and memory limits.
Outcome RunBifctl(const std::vector<std::string>& args, const fs::path& directory) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    close(out_pipe[0]), close(err_pipe[0]), close(out_pipe[1]), close(err_pipe[1]);
    const int null = open("/dev/null", O_RDONLY);
    dup2(null, 0);
    if (chdir(directory.c_str()) != 0) _exit(126);
    // Under AddressSanitizer the limit stays off: its shadow memory takes
    // terabytes of address space. The release build's run checks it.
    if (!kSanitized) {
      const rlimit memory{kAddressSpace, kAddressSpace};
      setrlimit(RLIMIT_AS, &memory);
    }
    const rlimit no_core{0, 0};  // a crash must not leave a core file behind
    setrlimit(RLIMIT_CORE, &no_core);
    std::vector<char*> argv = {const_cast<char*>(BIFCTL_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(BIFCTL_BINARY, argv.data());
    _exit(127);
  }
  close(out_pipe[1]), close(err_pipe[1]);
  Outcome run;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kTimeoutSeconds);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&run.out, &run.err};
  int open_pipes = 2;
  while (open_pipes > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      run.timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    if (poll(fds, 2, static_cast<int>(left)) < 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buffer[65536];
      const ssize_t n = read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        // Enough of stdout and stderr for a message.
        if (sinks[k]->size() < (1 << 20)) sinks[k]->append(buffer, n);
      } else {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_pipes;
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) close(p.fd);
  waitpid(pid, &run.status, 0);
  return run;
}

class Corpus : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(Corpus, ExitsCleanlyWithTheExpectedMessage) {
  const CorpusCase& c = GetParam();
  const fs::path directory =
      fs::temp_directory_path() / ("bifctl_corpus_" + std::to_string(getpid()) + "_" + c.name);
  fs::remove_all(directory);
  fs::create_directories(directory);
  std::vector<std::string> args;
  int exit_code = 0;
  std::string words;
  if (c.built) {
    for (const auto& [name, text] : c.built->files()) std::ofstream(directory / name) << text;
    args = c.built->args;
    exit_code = c.built->exit_code;
    words = c.built->words;
  } else {
    for (const auto& entry : fs::directory_iterator(c.directory)) {
      const std::string name = entry.path().filename().string();
      if (name == "args" || name == "expect") continue;
      fs::copy(entry.path(), directory / name, fs::copy_options::recursive);
    }
    args = Lines(Read(c.directory / "args"));
    const std::vector<std::string> expect = Lines(Read(c.directory / "expect"));
    ASSERT_FALSE(expect.empty()) << c.directory << "/expect: no exit code";
    exit_code = std::stoi(expect[0]);
    if (expect.size() > 1) words = expect[1];
  }
  for (std::string& a : args) {
    for (size_t at; (at = a.find("{dir}")) != std::string::npos;) {
      a.replace(at, 5, directory.string());
    }
  }
  const auto before = Snapshot(directory);
  const Outcome run = RunBifctl(args, directory);
  const std::string first_line = run.err.substr(0, run.err.find('\n'));
  const std::string shown = "stderr: " + run.err.substr(0, 2000);
  EXPECT_FALSE(run.timed_out) << "no exit within " << kTimeoutSeconds << " s; " << shown;
  if (!run.timed_out) {
    ASSERT_FALSE(WIFSIGNALED(run.status))
        << "killed by signal " << WTERMSIG(run.status) << "; " << shown;
    EXPECT_EQ(WEXITSTATUS(run.status), exit_code) << shown;
  }
  std::istringstream expected(words);
  for (std::string word; expected >> word;) {
    EXPECT_NE(first_line.find(word), std::string::npos)
        << "'" << word << "' not on the first line of stderr; " << shown;
  }
  const auto after = Snapshot(directory);
  for (const auto& [name, text] : after) {
    const auto it = before.find(name);
    EXPECT_TRUE(it != before.end()) << "left behind: " << name;
    if (it != before.end()) EXPECT_TRUE(it->second == text) << "input changed: " << name;
  }
  for (const auto& [name, text] : before) EXPECT_TRUE(after.count(name)) << "removed: " << name;
  fs::remove_all(directory);
}

INSTANTIATE_TEST_SUITE_P(Cases, Corpus, ::testing::ValuesIn(FindCases()),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) {
                           std::string name;
                           for (char c : info.param.name) {
                             name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           }
                           return name;
                         });

// The corpus holds what the documentation promises.
TEST(CorpusSize, AtLeastEightyCommittedCases) {
  int committed = 0;
  for (const CorpusCase& c : FindCases()) committed += c.built == nullptr;
  EXPECT_GE(committed, 80);
}

}  // namespace
}  // namespace bifctl
