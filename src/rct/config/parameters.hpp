// The named parameters of a run: one table maps every key ("sim.sample_time_s", ...) to the
// RunConfig field it sets, so that experiment files, --set overrides, result columns and sweep
// axes all speak the same names. The run's own rows are in parameters.cpp; each scheme declares
// its block's rows in its own file (params/parameter_blocks.hpp); the table puts the run's rows up
// to sim.*, then every block in its declared order, then the integrator, network, learning and
// metrics rows (the order of result columns).
#pragma once

#include <string>
#include <vector>

#include "rct/config/run_config.hpp"
#include "rct/params/parameter_row.hpp"
#include "rct/schemes/scheme.hpp"

namespace rct {

struct ParameterSpec {
  std::string key;
  std::string description;
  Domain domain;  ///< the interval each value must lie in (validate()), if any
  Scope scope;    ///< the runs it changes
  SeedRole seed = SeedRole::kNone;
};

/// Every key, in the order of result columns.
const std::vector<ParameterSpec>& parameter_specs();

/// The table's rows themselves (for contract tests and generated docs).
const std::vector<ParameterRow<RunConfig>>& parameter_rows();

/// Sets one parameter from its text form (numbers, true/false, names, and "a,b,c" for
/// three-vectors; a single number sets all three). Throws ConfigError naming the key.
/// Setting gains.kp or gains.kd makes gains.set "custom"; setting gains.set resets both.
void set_parameter(RunConfig& cfg, const std::string& key, const std::string& value);

/// The text form of one parameter (round-trips through set_parameter).
std::string get_parameter(const RunConfig& cfg, const std::string& key);

/// Whether `key` can change a run of `scheme`: its row's Scope holds the scheme, or the scheme
/// reads it (Scheme::reads_keys). Throws for an unknown scheme.
bool parameter_applies(const ParameterSpec& p, const std::string& scheme);
/// The same for a key of scope `scope`, with the scheme already made.
bool parameter_applies(const std::string& key, const Scope& scope, const std::string& name,
                       const Scheme& scheme);

/// Checks the values (positive gains and times, a known scheme and signal, ...): every row's
/// check in table order, then every row's rule across fields. Throws ConfigError naming the first
/// offending key.
void validate(const RunConfig& cfg);

/// cfg with every run seed (SeedRole::kRun: a network's initial weights, measurement noise)
/// moved by `offset`: a rerun of the same configuration at another draw.
RunConfig at_seed(RunConfig cfg, int offset);

/// Whether a run of cfg draws from a run seed (its scheme starts at random, or its measurements
/// are noisy): reruns at other seeds differ only then.
bool draws_from_seed(const RunConfig& cfg);

}  // namespace rct
