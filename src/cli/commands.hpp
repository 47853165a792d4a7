// Each subcommand of `rct` lives in its own file and registers itself on the app here.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace rct::cli {

void add_model_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_list_command(CLI::App& app);
void add_params_command(CLI::App& app);
void add_formats_command(CLI::App& app);
void add_tune_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);

/// Ends rct with a given status and a one-line message (e.g. 130 after an interrupted sweep).
struct ExitStatus : std::runtime_error {
  ExitStatus(int c, const std::string& message) : std::runtime_error(message), code(c) {}
  int code;
};

}  // namespace rct::cli
