// `rct list` and `rct params`: what is registered, and every parameter key.
#include <iomanip>
#include <iostream>

#include "cli/commands.hpp"
#include "rct/experiment/parameters.hpp"
#include "rct/signals/training_signal.hpp"

namespace rct::cli {

void add_list_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("list", "List the registered schemes and training signals");
  cmd->callback([] {
    for (const auto* e : schemes().entries())
      std::cout << "scheme  " << std::left << std::setw(14) << e->name << e->description << "\n";
    for (const auto* e : training_signals().entries())
      std::cout << "signal  " << std::left << std::setw(14) << e->name << e->description << "\n";
  });
}

void add_params_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "params", "List every parameter key (for experiment files and --set) with its default");
  cmd->callback([] {
    const RunConfig defaults;
    for (const ParameterSpec& p : parameter_specs())
      std::cout << std::left << std::setw(34) << p.key << std::setw(22)
                << get_parameter(defaults, p.key) << p.description << "\n";
  });
}

}  // namespace rct::cli
