// The named parameters of a run: one table maps every key ("sim.sample_time_s", ...) to the
// RunConfig field it sets, so that experiment files, --set overrides, result columns and sweep
// axes all speak the same names.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "rct/sim/run_config.hpp"

namespace rct {

/// A bad key or value; what() names the key.
struct ConfigError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct ParameterSpec {
  std::string key;
  std::string description;
};

/// Every key, in the order of result columns.
const std::vector<ParameterSpec>& parameter_specs();

/// Sets one parameter from its text form (numbers, true/false, names, and "a,b,c" for
/// three-vectors; a single number sets all three). Throws ConfigError naming the key.
/// Setting gains.kp or gains.kd makes gains.set "custom"; setting gains.set resets both.
void set_parameter(RunConfig& cfg, const std::string& key, const std::string& value);

/// The text form of one parameter (round-trips through set_parameter).
std::string get_parameter(const RunConfig& cfg, const std::string& key);

/// Checks the values together (positive gains and times, a known scheme and signal, ...).
/// Throws ConfigError naming the first offending key.
void validate(const RunConfig& cfg);

}  // namespace rct
