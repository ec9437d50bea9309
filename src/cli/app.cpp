#include "bifctl/cli/app.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>

#include "bifctl/cli/command.hpp"
#include "bifctl/limits/utf8.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {
namespace {

// Every value the chosen command received is UTF-8 (names, expressions and
// file names reach JSON, CSV and the HTML reports, which are UTF-8);
// InputError naming the option otherwise.
void RequireUtf8Arguments(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& value : option->results()) {
      if (const auto at = FindInvalidUtf8(value)) {
        throw InputError(fmt::format(
            "{} '{}': not valid UTF-8 text (byte {} is 0x{:02X}); names, expressions and file "
            "names must be UTF-8",
            option->get_name(), EscapeInvalidUtf8(value), *at + 1,
            static_cast<unsigned char>(value[*at])));
      }
    }
  }
}

int ParseAndRun(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"bifctl: bifurcation analysis and bifurcation control design"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "bifctl 0.1.0");
  const std::string first = argc > 1 ? argv[1] : "";
  const auto& registry = CommandRegistry();
  const bool named = std::any_of(registry.begin(), registry.end(),
                                 [&](const CommandEntry& e) { return first == e.name; });
  std::vector<std::unique_ptr<Command>> commands;
  std::vector<CLI::App*> subcommands;
  for (const CommandEntry& entry : registry) {
    if (named && first != entry.name) continue;
    commands.push_back(entry.make());
    subcommands.push_back(commands.back()->Add(app));
    if (subcommands.back()->get_name() != entry.name)
      throw std::logic_error("command registered as " + std::string(entry.name) + " adds " +
                             subcommands.back()->get_name());
  }
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      const auto chosen = app.get_subcommands();
      out << (chosen.empty() ? app.help() : chosen.front()->help());
      return 0;
    } catch (const CLI::CallForAllHelp&) {
      out << app.help("", CLI::AppFormatMode::All);
      return 0;
    } catch (const CLI::CallForVersion&) {
      out << "bifctl 0.1.0\n";
      return 0;
    } catch (const CLI::ParseError& e) {
      const auto chosen = app.get_subcommands();
      err << "error: " << EscapeInvalidUtf8(e.what()) << "\n";
      if (!chosen.empty())
        err << "run 'bifctl " << chosen.front()->get_name() << " --help' for the options\n";
      return 2;
    }
    for (size_t i = 0; i < commands.size(); ++i) {
      if (*subcommands[i]) {
        RequireUtf8Arguments(*subcommands[i]);
        return commands[i]->Run(out, err);
      }
    }
    return 2;
  } catch (const InputError& e) {
    err << EscapeInvalidUtf8(e.what()) << "\n";
    return 2;
  } catch (const NumericalError& e) {
    err << "error: " << EscapeInvalidUtf8(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    // The estimates and budgets (--max-memory) should keep a run below
    // this; whatever got past them is still the size of the request.
    err << "error: out of memory: the request needs more memory than this process can get; ask "
           "for less (fewer points or steps, a coarser mesh, a shorter run, fewer samples)\n";
    return 2;
  } catch (const nlohmann::json::type_error& e) {
    // Text is validated where it enters (arguments, files); this is the
    // last line of defence.
    if (e.id == 316) {
      err << "error: text that is not valid UTF-8 would reach the JSON output ("
          << EscapeInvalidUtf8(e.what()) << ")\n";
      return 2;
    }
    err << "error: internal: " << EscapeInvalidUtf8(e.what()) << "\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    err << "error: " << EscapeInvalidUtf8(e.path1().string()) << ": " << e.code().message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "error: internal: " << EscapeInvalidUtf8(e.what()) << "\n";
    return 1;
  }
}

// Flushes `out`; empty when everything written reached its destination,
// the reason otherwise. The process's standard output goes through stdio,
// whose buffer keeps what a failed write left: a last fflush gives the
// error again (a full disk, a closed descriptor).
std::string FlushFailure(std::ostream& out) {
  const bool is_stdout = out.rdbuf() == std::cout.rdbuf();
  errno = 0;
  out.flush();
  bool failed = !out;
  int error = errno;
  if (is_stdout) {
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      failed = true;
      if (errno != 0) error = errno;
    }
  }
  if (!failed) return "";
  return error != 0 ? std::strerror(error) : "the output stream failed";
}

}  // namespace

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  const int code = ParseAndRun(argc, argv, out, err);
  // A summary that never arrived is not a success (`bifctl info hp115 >
  // /dev/full`).
  if (const std::string failure = FlushFailure(out); !failure.empty()) {
    err << "error: cannot write to standard output: " << failure << "\n";
    return 2;
  }
  return code;
}

}  // namespace bifctl
