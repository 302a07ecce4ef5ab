// `segtransfer options`: prints the options a transfer would use (defaults, or a preset with
// --set overrides applied) as JSON; `--presets` lists the known presets.

#include "commands.h"
#include "common.h"

#include <iostream>
#include <memory>

namespace segtransfer::cli {

void add_options_command(CLI::App& app) {
    auto args = std::make_shared<OptionArgs>();
    auto list = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "options", "Print the resolved transfer options as JSON (the defaults without arguments)");
    args->add_to(*cmd);
    cmd->add_flag("--presets", *list, "List the preset names instead");
    cmd->callback([args, list] {
        if (*list) {
            for (const auto& name : preset_names()) std::cout << name << "\n";
            return;
        }
        std::cout << options_to_json(args->resolve()).dump(2) << "\n";
    });
}

}  // namespace segtransfer::cli
