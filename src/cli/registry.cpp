#include "bifctl/cli/command.hpp"

namespace bifctl {

std::vector<std::unique_ptr<Command>> MakeCommands() {
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(MakeInfoCommand());
  commands.push_back(MakeEquilibriumCommand());
  commands.push_back(MakeContinueCommand());
  commands.push_back(MakeHopfCommand());
  commands.push_back(MakeCyclesCommand());
  commands.push_back(MakeSimulateCommand());
  commands.push_back(MakeBasinCommand());
  commands.push_back(MakeDesignCommand());
  commands.push_back(MakeTrimCommand());
  commands.push_back(MakeReportCommand());
  return commands;
}

}  // namespace bifctl
