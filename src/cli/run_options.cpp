#include "cli/run_options.hpp"

#include "rct/experiment/config_file.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct::cli {

void add_run_options(CLI::App* cmd, RunOptions& o) {
  cmd->add_option("--config", o.config_file, "experiment file (TOML) with parameter keys");
  cmd->add_option("--scheme", o.scheme, "A, B, C, feedforward or uncompensated (see rct list)");
  cmd->add_option("--signal", o.signal, "training signal v, vPD or vP (see rct list)");
  cmd->add_option("--gains", o.gains, "paper gain set: high (KD 50, KP 625) or low (KD 10, KP 25)");
  cmd->add_option(
      "--robot", o.robot,
      "the arm: puma560-3 (built in, the default), or a robot file or URDF of 2 to 7 joints "
      "(docs/model.md)");
  cmd->add_option("--kp", o.kp, "K_P on every joint (overrides --gains)");
  cmd->add_option("--kd", o.kd, "K_D on every joint (overrides --gains)");
  cmd->add_option("--T", o.sample_time, "sampling time [s] (default 0.001)");
  cmd->add_option("--cycles", o.cycles, "cycles of the circle (default 2; measured: the 2nd)");
  cmd->add_option("--eta", o.eta, "learning rate eta");
  cmd->add_option("--alpha", o.alpha, "momentum alpha (default 0.9)");
  cmd->add_option("--hidden", o.hidden, "hidden neurons (default 20)");
  cmd->add_option("--seed", o.seed, "seed of the network's initial weights (default 1)");
  cmd->add_option("--set", o.sets,
                  "override any parameter: key=value (repeatable; see rct params)");
}

RunConfig resolve_config(const RunOptions& o) {
  RunConfig cfg;
  if (!o.config_file.empty()) apply_assignments(cfg, read_toml_assignments(o.config_file));
  std::vector<Assignment> named;
  const auto add = [&named](const char* key, const std::string& value, const char* flag) {
    named.push_back({key, value, flag});
  };
  if (o.scheme) add("scheme", *o.scheme, "--scheme");
  if (o.signal) add("signal", *o.signal, "--signal");
  if (o.gains) add("gains.set", *o.gains, "--gains");
  if (o.robot) add("robot", *o.robot, "--robot");
  if (o.kp) add("gains.kp", format_double(*o.kp), "--kp");
  if (o.kd) add("gains.kd", format_double(*o.kd), "--kd");
  if (o.sample_time) add("sim.sample_time_s", format_double(*o.sample_time), "--T");
  if (o.cycles) add("sim.cycles", std::to_string(*o.cycles), "--cycles");
  if (o.eta) add("learning.eta", format_double(*o.eta), "--eta");
  if (o.alpha) add("learning.alpha", format_double(*o.alpha), "--alpha");
  if (o.hidden) add("network.hidden", std::to_string(*o.hidden), "--hidden");
  if (o.seed) {
    if (*o.seed < 0) throw ConfigError("--seed: must be >= 0");
    add("network.seed", std::to_string(*o.seed), "--seed");
  }
  apply_assignments(cfg, named);
  std::vector<Assignment> sets;
  for (const std::string& s : o.sets) sets.push_back(parse_set_option(s));
  apply_assignments(cfg, sets);
  validate(cfg);
  return cfg;
}

}  // namespace rct::cli
