// `rct list` and `rct params`: what is registered, and every parameter key.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <optional>

#include "cli/commands.hpp"
#include "rct/config/parameters.hpp"
#include "rct/experiment/config_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/schemes/scheme.hpp"
#include "rct/signals/training_signal.hpp"
#include "rct/sim/integrator_method.hpp"

namespace rct::cli {

void add_list_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "list",
      "List the registered schemes (with the learning gain eta = \"tuned\" tunes), training "
      "signals and integration methods (integrator.method)");
  cmd->callback([] {
    for (const auto* e : schemes().entries()) {
      const std::optional<LearningGain> g = schemes().make(e->name)->learning_gain();
      std::cout << "scheme  " << std::left << std::setw(14) << e->name << e->description
                << (g ? "; tunes " + g->key : std::string()) << "\n";
    }
    for (const auto* e : training_signals().entries())
      std::cout << "signal  " << std::left << std::setw(14) << e->name << e->description << "\n";
    for (const auto* e : integrator_methods().entries())
      std::cout << "integrator  " << std::left << std::setw(10) << e->name << e->description
                << "\n";
  });
}

void add_params_command(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  CLI::App* cmd = app.add_subcommand(
      "params", "List every parameter key (for experiment files and --set) with its default");
  cmd->add_option("--format", *format,
                  "text (aligned columns), csv (key,default,description) or toml (an experiment "
                  "file of the defaults that `rct run --config` accepts)")
      ->check(CLI::IsMember({"text", "csv", "toml"}))
      ->capture_default_str();
  cmd->callback([format] {
    const RunConfig defaults;
    std::size_t key_w = 0, value_w = 0;
    for (const ParameterSpec& p : parameter_specs()) {
      key_w = std::max(key_w, p.key.size());
      value_w = std::max(value_w, get_parameter(defaults, p.key).size());
    }
    if (*format == "csv") std::cout << "key,default,description\n";
    if (*format == "toml")
      std::cout << "# Every parameter at its default (`rct params --format toml`): an experiment "
                   "file for `rct run --config`.\n";
    for (const ParameterSpec& p : parameter_specs()) {
      const std::string value = get_parameter(defaults, p.key);
      if (*format == "csv") {
        std::cout << csv_cell(p.key) << "," << csv_cell(value) << "," << csv_cell(p.description)
                  << "\n";
      } else if (*format == "toml") {
        // gains.set already gives K_P and K_D; written out, they would make the set "custom".
        const bool implied = p.key == "gains.kp" || p.key == "gains.kd";
        std::cout << (implied ? "# " : "") << toml_quoted_key(p.key) << " = " << toml_value(value)
                  << "  # " << p.description << (implied ? " (given by gains.set)" : "") << "\n";
      } else {
        std::cout << std::left << std::setw(int(key_w + 2)) << p.key << std::setw(int(value_w + 2))
                  << value << p.description << "\n";
      }
    }
  });
}

}  // namespace rct::cli
