#include "bifctl/cli/app.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <string>

#include "bifctl/cli/command.hpp"
#include "bifctl/model/errors.hpp"

namespace bifctl {

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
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
      err << "error: " << e.what() << "\n";
      if (!chosen.empty())
        err << "run 'bifctl " << chosen.front()->get_name() << " --help' for the options\n";
      return 2;
    }
    for (size_t i = 0; i < commands.size(); ++i) {
      if (*subcommands[i]) return commands[i]->Run(out, err);
    }
    return 2;
  } catch (const InputError& e) {
    err << e.what() << "\n";
    return 2;
  } catch (const NumericalError& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err << "error: internal: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace bifctl
