// Experiment files (TOML): tables of parameter keys, e.g. [sim] sample_time_s = 1e-3.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rct/config/parameters.hpp"
#include "rct/params/toml_format.hpp"
#include "rct/tune/gain_tuner.hpp"

namespace rct {

/// A parameter assignment read from a file, with where it came from.
struct Assignment {
  std::string key, value, origin;  ///< origin: "file:line" or "--set"
};

/// A number, boolean or string node as parameter text (numbers in their shortest exact form);
/// nothing for any other node.
std::optional<std::string> toml_scalar_text(const toml::node& n);

/// Flattens the TOML table `text` (read from `origin_name`) into dotted-key assignments. Arrays
/// of numbers become "a,b,c". Throws ConfigError with file, line and key on a syntax error or a
/// value that is neither a number, a boolean, a string nor an array of numbers.
std::vector<Assignment> parse_toml_assignments(const std::string& text,
                                               const std::string& origin_name);
std::vector<Assignment> read_toml_assignments(const std::filesystem::path& file);

/// Flattens one parsed table (keys prefixed with `prefix.` when non-empty).
std::vector<Assignment> table_assignments(const toml::table& t, const std::string& prefix,
                                          const std::string& origin_name);

/// Applies assignments in order, gains.set first (so explicit gains.kp/kd win over the set).
/// Unknown keys and bad values throw ConfigError prefixed with the assignment's origin.
void apply_assignments(RunConfig& cfg, const std::vector<Assignment>& assignments);

/// A [tuner] table (log10_lo, log10_hi, global_evals, local_evals, global_algorithm,
/// local_algorithm, objective) over `start`, validated. Throws ConfigError with file, line
/// and key.
TunerParams tuner_from_toml(const toml::node& table, const std::string& origin_name,
                            TunerParams start = {});
/// The same at a site of its own (a [quick] table's [tuner]).
TunerParams tuner_from_toml(const toml::node& table, const TomlSite& site, TunerParams start);

/// The [tuner] table's keys, declared once (tuner_settings and [tuner.bounds]).
const TomlFormat<TunerParams>& tuner_format();

/// A parameter's text form (as get_parameter gives it) as a TOML value that reads back to the same
/// text: true/false and numbers bare, "a,b,c" as an array [a, b, c], anything else a quoted string.
std::string toml_value(const std::string& parameter_text);

/// A dotted parameter key as one quoted TOML key ("sim.sample_time_s").
std::string toml_quoted_key(const std::string& key);

/// "key=value" from the command line.
Assignment parse_set_option(const std::string& text);

}  // namespace rct
