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

// Every subcommand, in the order `bifctl --help` lists them.
std::vector<std::unique_ptr<Command>> MakeCommands();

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

}  // namespace bifctl
