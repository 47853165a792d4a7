// Each subcommand of `rct` lives in its own file and registers itself on the app here.
#pragma once

#include <CLI/CLI.hpp>

namespace rct::cli {

void add_model_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_list_command(CLI::App& app);
void add_params_command(CLI::App& app);
void add_tune_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);

}  // namespace rct::cli
