// Each subcommand of `rct` lives in its own file and registers itself on the app here.
#pragma once

#include <CLI/CLI.hpp>

namespace rct::cli {

void add_model_command(CLI::App& app);

}  // namespace rct::cli
