// bifctl info MODEL: what a model contains.
#include <ostream>

#include "bifctl/cli/command.hpp"
#include "bifctl/cli/common.hpp"
#include "bifctl/io/json.hpp"
#include "bifctl/io/text.hpp"
#include "bifctl/model/builtin.hpp"

namespace bifctl {
namespace {

class InfoCommand : public Command {
 public:
  CLI::App* Add(CLI::App& app) override {
    auto* cmd = app.add_subcommand("info", "describe a model");
    cmd->add_option("MODEL", args_.model, "model file or built-in name")->required();
    AddOutputOption(cmd, "--json", &args_.json_path,
                    "write the description as JSON (- for stdout)");
    return cmd;
  }
  int Run(std::ostream& standard_output, std::ostream& err) override {
    const ModelPtr model = LoadModel(args_.model);
    OutputFiles outputs(standard_output);
    AddOutputs(args_, &outputs);
    std::ostream& out = SummaryStream(outputs, standard_output, err);
    out << FormatModel(*model);
    StageOutputs(args_, ToJson(model->info()), "", &outputs);
    outputs.Commit();
    return 0;
  }

 private:
  CommonArgs args_;
};

}  // namespace

std::unique_ptr<Command> MakeInfoCommand() { return std::make_unique<InfoCommand>(); }

}  // namespace bifctl
