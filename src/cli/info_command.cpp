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
    cmd->add_option("--json", args_.json_path, "write the description as JSON");
    return cmd;
  }
  int Run(std::ostream& out, std::ostream&) override {
    const ModelPtr model = LoadModel(args_.model);
    out << FormatModel(*model);
    WriteOutputs(args_, ToJson(model->info()), "");
    return 0;
  }

 private:
  CommonArgs args_;
};

}  // namespace

std::unique_ptr<Command> MakeInfoCommand() { return std::make_unique<InfoCommand>(); }

}  // namespace bifctl
