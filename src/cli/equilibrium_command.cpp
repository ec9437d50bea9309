// bifctl equilibrium MODEL: one equilibrium by damped Newton, with its
// eigenvalues and stability.
#include <ostream>

#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/continuation/equilibrium.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"

namespace bifctl {
namespace {

class EquilibriumCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand("equilibrium", "solve for an equilibrium by damped Newton");
    AddCommonOptions(cmd, &args_, false);
    return cmd;
  }
  int Run(std::ostream& standard_output, std::ostream& err) override {
    const Setup s = PrepareModel(args_);
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    const ModelInfo& info = s.model->info();
    const EquilibriumResult e = SolveEquilibrium(*s.model, s.at);
    out << FormatEquilibrium(info, e);
    if (!e.converged()) {
      // No equilibrium, nothing to write: the outputs stay as they were.
      err << "error: " << e.message << "\n";
      return 1;
    }
    StageOutputs(args_, {{"model", ToJson(info)}, {"equilibrium", ToJson(info, e)}}, "", &outputs);
    outputs.Commit();
    return 0;
  }

 private:
  CommonArgs args_;
};

}  // namespace

std::unique_ptr<Command> MakeEquilibriumCommand() { return std::make_unique<EquilibriumCommand>(); }

}  // namespace bifctl
