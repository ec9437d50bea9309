#include "bifctl/cli/command.hpp"

namespace bifctl {

const std::vector<CommandEntry>& CommandRegistry() {
  static const std::vector<CommandEntry> registry = {
      {"info", MakeInfoCommand},         {"equilibrium", MakeEquilibriumCommand},
      {"continue", MakeContinueCommand}, {"hopf", MakeHopfCommand},
      {"curve", MakeCurveCommand},       {"map", MakeMapCommand},
      {"cycles", MakeCyclesCommand},     {"simulate", MakeSimulateCommand},
      {"basin", MakeBasinCommand},       {"design", MakeDesignCommand},
      {"trim", MakeTrimCommand},         {"report", MakeReportCommand},
  };
  return registry;
}

}  // namespace bifctl
