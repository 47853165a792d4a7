// The options that describe one configuration, shared by `rct run` and `rct tune`.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rct/config/run_config.hpp"

namespace rct::cli {

struct RunOptions {
  std::string config_file;
  std::vector<std::string> sets;
  std::optional<std::string> scheme, signal, gains, robot;
  std::optional<double> kp, kd, sample_time, eta, alpha;
  std::optional<int> cycles, hidden;
  std::optional<long> seed;
};

/// Adds --config, --scheme, --signal, --gains, --robot, --kp, --kd, --T, --cycles, --eta, --alpha,
/// --hidden, --seed and --set to `cmd`.
void add_run_options(CLI::App* cmd, RunOptions& o);

/// Defaults, then the --config file, then the named options, then --set; validated.
RunConfig resolve_config(const RunOptions& o);

}  // namespace rct::cli
