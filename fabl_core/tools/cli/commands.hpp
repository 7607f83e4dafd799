#pragma once
// The fabl subcommands. Each adds itself to the app and runs from its callback.

#include <CLI/CLI.hpp>

namespace fabl_cli
{

void add_train_command(CLI::App & app);
void add_eval_command(CLI::App & app);
void add_predict_command(CLI::App & app);
void add_synth_command(CLI::App & app);

}  // namespace fabl_cli
