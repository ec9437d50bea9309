// A subcommand of `bifctl`: it declares its options on the CLI11 app and runs
// when chosen. RunCli maps exceptions to exit codes (InputError 2,
// NumericalError 1), so commands just throw.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <memory>
#include <vector>

namespace bifctl {

class Command {
 public:
  virtual ~Command() = default;
  // Adds the subcommand and its options to `app`; returns it.
  virtual CLI::App* Add(CLI::App& app) = 0;
  // Exit code: 0 success, 1 numerical failure, 2 bad input.
  virtual int Run(std::ostream& out, std::ostream& err) = 0;
};

// Every subcommand by the name it adds, in the order `bifctl --help` lists
// them. A run makes and declares only the command it names (declaring the
// options of all of them costs more than a short run), all of them for
// top-level help and errors.
struct CommandEntry {
  const char* name;
  std::unique_ptr<Command> (*make)();
};
const std::vector<CommandEntry>& CommandRegistry();

// One factory per command file.
std::unique_ptr<Command> MakeInfoCommand();
std::unique_ptr<Command> MakeEquilibriumCommand();
std::unique_ptr<Command> MakeContinueCommand();
std::unique_ptr<Command> MakeHopfCommand();
std::unique_ptr<Command> MakeCyclesCommand();
std::unique_ptr<Command> MakeSimulateCommand();
std::unique_ptr<Command> MakeBasinCommand();
std::unique_ptr<Command> MakeDesignCommand();
std::unique_ptr<Command> MakeTrimCommand();
std::unique_ptr<Command> MakeReportCommand();
std::unique_ptr<Command> MakeCurveCommand();
std::unique_ptr<Command> MakeMapCommand();

}  // namespace bifctl
